#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/commands.hpp"
#include "common/atomic_file.hpp"
#include "fuzzy/engine.hpp"
#include "spec/spec_loader.hpp"

namespace flcgen {
namespace {

std::string header_line(const Spec& spec) {
  std::string out;
  for (const InputVariable& input : spec.inputs) out += input.name + ",";
  return out + spec.output.name + "\n";
}

void append_row(std::string& out, const std::vector<double>& x, double y) {
  char cell[40];
  for (double v : x) {
    std::snprintf(cell, sizeof cell, "%.17g,", v);
    out += cell;
  }
  std::snprintf(cell, sizeof cell, "%.17g\n", y);
  out += cell;
}

}  // namespace

// Reads a CSV whose header names the spec's inputs (in any order); extra columns are an error.
std::vector<std::vector<double>> read_points_text(const std::string& text, const std::string& path, const Spec& spec) {
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<int> column_to_input;
  std::vector<std::vector<double>> points;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::vector<int> columns;  // 1-based column of each cell
    size_t start = 0;
    for (;;) {
      const size_t comma = line.find(',', start);
      cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      columns.push_back(static_cast<int>(start) + 1);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (column_to_input.empty()) {
      for (size_t c = 0; c < cells.size(); ++c) {
        int found = -1;
        for (size_t i = 0; i < spec.inputs.size(); ++i)
          if (spec.inputs[i].name == cells[c]) found = static_cast<int>(i);
        if (found < 0)
          throw SpecError({path, line_number, columns[c]}, "column '" + cells[c] + "' is not an input of the spec");
        for (int seen : column_to_input)
          if (seen == found) throw SpecError({path, line_number, columns[c]}, "column '" + cells[c] + "' appears twice");
        column_to_input.push_back(found);
      }
      if (column_to_input.size() != spec.inputs.size())
        throw SpecError({path, line_number, 1}, "expected a header naming all " + std::to_string(spec.inputs.size()) +
                                                    " inputs of the spec");
      continue;
    }
    if (cells.size() != column_to_input.size())
      throw SpecError({path, line_number, 1}, "expected " + std::to_string(column_to_input.size()) + " values, got " +
                                                  std::to_string(cells.size()));
    std::vector<double> x(spec.inputs.size());
    for (size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v))
        throw SpecError({path, line_number, columns[c]}, "expected a finite number, got '" + cells[c] + "'");
      x[static_cast<size_t>(column_to_input[c])] = v;
    }
    points.push_back(x);
  }
  if (column_to_input.empty()) throw SpecError({path, 1, 1}, "expected a header line naming the inputs");
  return points;
}

int run_eval(const EvalOptions& options) {
  const Spec spec = load_spec(options.spec_path);
  const Engine engine(spec);
  std::string out = header_line(spec);
  if (!options.points_path.empty()) {
    for (const std::vector<double>& x : read_points_text(read_file(options.points_path), options.points_path, spec))
      append_row(out, x, engine.evaluate(x.data()));
  } else {
    const int n = options.grid > 0 ? options.grid : 21;
    std::vector<int> pick(spec.inputs.size(), 0);
    std::vector<double> x(spec.inputs.size());
    for (;;) {
      for (size_t i = 0; i < x.size(); ++i)
        x[i] = spec.inputs[i].min + (spec.inputs[i].max - spec.inputs[i].min) * pick[i] / (n - 1);
      append_row(out, x, engine.evaluate(x.data()));
      size_t i = x.size();
      while (i > 0 && ++pick[i - 1] == n) pick[--i] = 0;
      if (i == 0) break;
    }
  }
  if (options.output_path.empty())
    std::cout << out;
  else
    write_file_atomically(options.output_path, out);
  return 0;
}

}  // namespace flcgen
