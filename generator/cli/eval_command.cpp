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

// The input names, then the output names.
std::string header_line(const Spec& spec) {
  std::string out;
  for (const InputVariable& input : spec.inputs) out += input.name + ",";
  for (size_t o = 0; o < spec.outputs.size(); ++o) out += (o ? "," : "") + spec.outputs[o].name;
  return out + "\n";
}

// A value as the CSV holds it: %.17g, which reads back as the same double, and "nan" for NaN.
void append_cell(std::string& out, double v, char end) {
  char cell[40];
  if (v != v)
    std::snprintf(cell, sizeof cell, "nan%c", end);
  else
    std::snprintf(cell, sizeof cell, "%.17g%c", v, end);
  out += cell;
}

void append_row(std::string& out, const std::vector<double>& x, const std::vector<double>& y) {
  for (double v : x) append_cell(out, v, ',');
  for (size_t o = 0; o < y.size(); ++o) append_cell(out, y[o], o + 1 == y.size() ? '\n' : ',');
}

// A cell as a message shows it: control bytes (a NUL) as \xHH, so that they are seen.
std::string shown(const std::string& cell) {
  std::string out;
  for (unsigned char c : cell) {
    if (c >= 0x20 && c != 0x7f) {
      out += static_cast<char>(c);
      continue;
    }
    char escaped[8];
    std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
    out += escaped;
  }
  return out;
}

// The cell without the spaces and tabs around it ("0.1, 0.2" is common CSV).
std::string trimmed(const std::string& cell) {
  const size_t first = cell.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return cell.substr(first, cell.find_last_not_of(" \t") - first + 1);
}

}  // namespace

// Reads a CSV whose header names the spec's inputs (in any order); extra columns are an error.
// A UTF-8 byte order mark before the header is skipped, as the YAML reader skips it.
std::vector<std::vector<double>> read_points_text(const std::string& file_text, const std::string& path,
                                                  const Spec& spec) {
  std::string text = file_text;
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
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
        const std::string name = trimmed(cells[c]);
        int found = -1;
        for (size_t i = 0; i < spec.inputs.size(); ++i)
          if (spec.inputs[i].name == name || (!spec.inputs[i].label.empty() && spec.inputs[i].label == name))
            found = static_cast<int>(i);
        if (found < 0)
          throw SpecError({path, line_number, columns[c]}, "column '" + shown(cells[c]) + "' is not an input of the spec");
        for (int seen : column_to_input)
          if (seen == found) throw SpecError({path, line_number, columns[c]}, "column '" + name + "' appears twice");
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
      // The whole cell must be the number: strtod stops at a NUL byte or other trailing text,
      // which "1\0" used to pass as 1.
      const std::string cell = trimmed(cells[c]);
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v))
        throw SpecError({path, line_number, columns[c]}, "expected a finite number, got '" + shown(cells[c]) + "'");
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
  OutputSet outputs;
  outputs.add_input(options.spec_path);
  outputs.add_input(options.points_path);
  if (!options.output_path.empty()) outputs.reserve_file(options.output_path);
  if (options.points_path.empty()) check_grid_size(options.grid > 0 ? options.grid : 21, spec.inputs.size(), options.max_points);
  std::string out = header_line(spec);
  // Points are evaluated in order, each after the one before, as fuzzylite evaluates them: an
  // output that keeps its previous value (lock_previous) sees the row above.
  EngineState state = engine.initial_state();
  std::vector<double> y(spec.outputs.size());
  if (!options.points_path.empty()) {
    for (const std::vector<double>& x : read_points_text(read_file(options.points_path), options.points_path, spec)) {
      engine.evaluate(x.data(), y.data(), &state);
      append_row(out, x, y);
    }
  } else {
    const int n = options.grid > 0 ? options.grid : 21;
    std::vector<int> pick(spec.inputs.size(), 0);
    std::vector<double> x(spec.inputs.size());
    for (;;) {
      for (size_t i = 0; i < x.size(); ++i)
        x[i] = spec.inputs[i].min + (spec.inputs[i].max - spec.inputs[i].min) * pick[i] / (n - 1);
      engine.evaluate(x.data(), y.data(), &state);
      append_row(out, x, y);
      size_t i = x.size();
      while (i > 0 && ++pick[i - 1] == n) pick[--i] = 0;
      if (i == 0) break;
    }
  }
  if (options.output_path.empty()) {
    std::cout << out;
  } else {
    outputs.add_file(options.output_path, out);
    outputs.commit();
  }
  return 0;
}

}  // namespace flcgen
