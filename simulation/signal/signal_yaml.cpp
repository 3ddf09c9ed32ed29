#include "signal/signal_yaml.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/number_format.hpp"

namespace flcgen::sim {
namespace {

struct Cell {
  std::string text;
  int column;  // 1-based
};

std::vector<Cell> split_csv_line(const std::string& line) {
  std::vector<Cell> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string::npos ? line.size() : comma;
    size_t a = start, b = end;
    while (a < b && (line[a] == ' ' || line[a] == '\t')) ++a;
    while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t' || line[b - 1] == '\r')) --b;
    cells.push_back({line.substr(a, b - a), static_cast<int>(a) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool parse_double(const std::string& text, double& out) {
  if (text.empty()) return false;
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  in >> out;
  return in && in.peek() == std::char_traits<char>::eof();
}

int column_index(const std::string& wanted, const std::vector<Cell>* header, const SourceLocation& where,
                 const char* role) {
  if (header) {
    for (size_t i = 0; i < header->size(); ++i)
      if ((*header)[i].text == wanted) return static_cast<int>(i);
  }
  double number = 0;
  if (parse_double(wanted, number) && number >= 0 && number == std::floor(number)) return static_cast<int>(number);
  std::string names;
  if (header)
    for (const Cell& c : *header) names += (names.empty() ? "" : ", ") + c.text;
  throw SpecError(where, std::string("no ") + role + " column '" + wanted + "'" +
                             (header ? "; the header names " + names : "; the file has no header, so columns are numbered from 0"));
}

}  // namespace

std::vector<SignalPoint> read_csv_table(const std::string& path, const std::string& time_column,
                                        const std::string& value_column) {
  std::ifstream in(path);
  if (!in) throw SpecError({path, 0, 0}, "cannot open file");
  std::string line;
  int line_number = 0;
  std::vector<Cell> header;
  bool have_header = false, first = true;
  int time_index = -1, value_index = -1;
  std::vector<SignalPoint> points;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t text = line.find_first_not_of(" \t\r");
    if (text == std::string::npos || line[text] == '#') continue;
    std::vector<Cell> cells = split_csv_line(line);
    if (first) {
      first = false;
      double ignored = 0;
      have_header = !std::all_of(cells.begin(), cells.end(), [&](const Cell& c) { return parse_double(c.text, ignored); });
      if (have_header) header = cells;
      const SourceLocation at{path, line_number, 1};
      time_index = column_index(time_column, have_header ? &header : nullptr, at, "time");
      value_index = column_index(value_column, have_header ? &header : nullptr, at, "value");
      if (have_header) continue;
    }
    const int needed = std::max(time_index, value_index) + 1;
    if (static_cast<int>(cells.size()) < needed)
      throw SpecError({path, line_number, static_cast<int>(line.size()) + 1},
                      "expected at least " + std::to_string(needed) + " columns, got " + std::to_string(cells.size()));
    SignalPoint p{};
    const Cell& t = cells[static_cast<size_t>(time_index)];
    const Cell& v = cells[static_cast<size_t>(value_index)];
    if (!parse_double(t.text, p.t_s) || !std::isfinite(p.t_s))
      throw SpecError({path, line_number, t.column}, "expected a time in seconds, got '" + t.text + "'");
    if (!parse_double(v.text, p.value) || !std::isfinite(p.value))
      throw SpecError({path, line_number, v.column}, "expected a number, got '" + v.text + "'");
    if (!points.empty() && p.t_s < points.back().t_s)
      throw SpecError({path, line_number, t.column}, "time " + format_number(p.t_s) + " is before the previous row's " +
                                                         format_number(points.back().t_s) + "; expected non-decreasing times");
    points.push_back(p);
  }
  if (points.empty()) throw SpecError({path, line_number, 1}, "no data rows");
  return points;
}

Signal parse_signal(const YamlValue& value, bool allow_noise) {
  if (value.is_sequence()) {
    Signal sum;
    bool first = true;
    for (const YamlValue& item : value.items()) {
      const Signal s = parse_signal(item, allow_noise);
      sum = first ? s : sum + s;
      first = false;
    }
    if (first) value.fail("expected at least one signal in the list");
    return sum;
  }
  if (value.is_scalar()) return Signal::constant(value.as_number());
  if (!value.is_map()) value.fail("expected a number, a signal mapping with a `type`, or a list of them");
  const MapReader t(value, {"type", "value", "at_s", "from", "to", "start_s", "slope_per_s", "amplitude", "frequency_hz",
                            "phase_rad", "offset", "points", "file", "time_column", "value_column", "sigma", "mean"});
  const YamlValue type_value = t.required("type");
  const std::string type = allow_noise
                               ? type_value.as_choice({"constant", "step", "ramp", "sine", "piecewise_linear", "csv", "noise"})
                               : type_value.as_choice({"constant", "step", "ramp", "sine", "piecewise_linear", "csv"});
  const auto number = [](const MapReader& r, const char* key, double fallback) {
    auto v = r.optional(key);
    return v ? v->as_number() : fallback;
  };
  if (type == "constant") {
    const MapReader r(value, {"type", "value"});
    return Signal::constant(r.required("value").as_number());
  }
  if (type == "step") {
    const MapReader r(value, {"type", "at_s", "from", "to"});
    return Signal::step(number(r, "at_s", 0.0), number(r, "from", 0.0), r.required("to").as_number());
  }
  if (type == "ramp") {
    const MapReader r(value, {"type", "start_s", "slope_per_s", "from"});
    return Signal::ramp(number(r, "start_s", 0.0), r.required("slope_per_s").as_number(), number(r, "from", 0.0));
  }
  if (type == "sine") {
    const MapReader r(value, {"type", "amplitude", "frequency_hz", "phase_rad", "offset"});
    const YamlValue f = r.required("frequency_hz");
    const double frequency = f.as_number();
    if (!(frequency >= 0.0)) f.fail("expected a frequency >= 0, got " + format_number(frequency));
    return Signal::sine(r.required("amplitude").as_number(), frequency, number(r, "phase_rad", 0.0), number(r, "offset", 0.0));
  }
  if (type == "piecewise_linear") {
    const MapReader r(value, {"type", "points"});
    const YamlValue list = r.required("points");
    std::vector<SignalPoint> points;
    for (const YamlValue& item : list.items()) {
      const std::vector<double> pair = item.numbers(2);
      if (!points.empty() && pair[0] < points.back().t_s)
        item.fail("time " + format_number(pair[0]) + " is before the previous point's " + format_number(points.back().t_s) +
                  "; expected [t_s, value] pairs with non-decreasing times");
      points.push_back({pair[0], pair[1]});
    }
    if (points.empty()) list.fail("expected at least one [t_s, value] point");
    return Signal::piecewise_linear(std::move(points));
  }
  if (type == "csv") {
    const MapReader r(value, {"type", "file", "time_column", "value_column"});
    const YamlValue file = r.required("file");
    std::filesystem::path path = file.as_string();
    if (path.is_relative()) path = std::filesystem::path(value.file()).parent_path() / path;
    const std::string time_column = r.optional("time_column") ? r.optional("time_column")->as_string() : "0";
    const std::string value_column = r.optional("value_column") ? r.optional("value_column")->as_string() : "1";
    if (!std::filesystem::exists(path)) file.fail("cannot open '" + path.string() + "'");
    return Signal::piecewise_linear(read_csv_table(path.string(), time_column, value_column));
  }
  const MapReader r(value, {"type", "sigma", "mean"});
  const YamlValue s = r.required("sigma");
  const double sigma = s.as_number();
  if (!(sigma >= 0.0)) s.fail("expected a sigma >= 0, got " + format_number(sigma));
  return Signal::noise(sigma, number(r, "mean", 0.0));
}

std::vector<Disturbance> parse_disturbances(const YamlValue& value, const PlantSignature& signature) {
  std::vector<Disturbance> out;
  for (const YamlValue& item : value.items()) {
    const MapReader r(item, {"input", "output", "signal"});
    const auto input = r.optional("input"), output = r.optional("output");
    if (input.has_value() == output.has_value())
      item.fail("expected exactly one of `input` (a load on a plant input) and `output` (added to a plant output)");
    Disturbance d;
    d.target = input ? Disturbance::Target::kInput : Disturbance::Target::kOutput;
    const YamlValue& name_value = input ? *input : *output;
    const std::vector<std::string>& names = input ? signature.inputs : signature.outputs;
    const std::string name = name_value.as_string();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      name_value.fail("the plant has no " + std::string(input ? "input" : "output") + " '" + name + "'; expected one of " + known);
    }
    d.channel = static_cast<int>(it - names.begin());
    d.signal = parse_signal(r.required("signal"), true);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace flcgen::sim
