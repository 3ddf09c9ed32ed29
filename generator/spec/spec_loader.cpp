#include "spec/spec_loader.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "common/number_format.hpp"
#include "common/yaml_reader.hpp"
#include "fuzzy/membership.hpp"
#include "spec/fixed_point_section.hpp"
#include "spec/tuning_section.hpp"

namespace flcgen {
namespace {

std::string quoted(const std::string& name) { return "'" + name + "'"; }

std::string list_of(const std::vector<double>& values) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : ", ") + format_number(v);
  return out;
}

// "VS, S, M": the names of terms or inputs, for messages that list what was expected.
template <typename T>
std::string names_of(const std::vector<T>& items) {
  std::string out;
  for (const T& item : items) out += (out.empty() ? "" : ", ") + item.name;
  return out;
}

constexpr Shape kShapes[] = {Shape::kTriangle,      Shape::kTrapezoid,         Shape::kLeftShoulder,
                             Shape::kRightShoulder, Shape::kGaussian,          Shape::kGaussian2,
                             Shape::kBell,          Shape::kSigmoid,           Shape::kSigmoidDifference,
                             Shape::kSigmoidProduct, Shape::kZShape,           Shape::kSShape,
                             Shape::kPiShape};

Shape parse_shape(const YamlValue& value) {
  const std::string name =
      value.as_choice({"triangle", "trapezoid", "left_shoulder", "right_shoulder", "gaussian", "gaussian2", "bell",
                       "sigmoid", "sigmoid_difference", "sigmoid_product", "z_shape", "s_shape", "pi_shape"});
  for (Shape shape : kShapes)
    if (name == shape_name(shape)) return shape;
  value.fail("unknown shape '" + name + "'");
}

// `partition: {names: [...], peaks: [...]}`: neighbouring triangles that sum to one, with
// shoulders at both ends so that the first and last terms saturate towards the range limits.
std::vector<Term> expand_partition(const YamlValue& value, const InputVariable& input) {
  const MapReader partition(value, {"names", "peaks"});
  const YamlValue names_value = partition.required("names");
  const YamlValue peaks_value = partition.required("peaks");
  const std::vector<YamlValue> names = names_value.items();
  if (names.size() < 2) names_value.fail("a partition needs at least 2 terms, got " + std::to_string(names.size()));
  const std::vector<YamlValue> peak_values = peaks_value.items();
  if (peak_values.size() != names.size())
    peaks_value.fail("expected " + std::to_string(names.size()) + " peaks, one per name, got " +
                     std::to_string(peak_values.size()));
  // Checked here rather than in validate_spec, so the message points at the peak, not at a term
  // whose triangle merely uses it.
  std::vector<double> peaks;
  for (const YamlValue& peak_value : peak_values) {
    const double peak = peak_value.as_number();
    if (peak < input.min || peak > input.max)
      peak_value.fail("peak " + format_number(peak) + " is outside the input's range [" + format_number(input.min) +
                      ", " + format_number(input.max) + "]");
    if (!peaks.empty() && !(peaks.back() < peak))
      peak_value.fail("peaks must be strictly increasing, got " + format_number(peak) + " after " +
                      format_number(peaks.back()));
    peaks.push_back(peak);
  }

  std::vector<Term> terms;
  const size_t n = names.size();
  for (size_t i = 0; i < n; ++i) {
    Term term;
    term.name = names[i].as_identifier();
    term.where = names[i].where();
    if (i == 0) {
      term.shape = Shape::kLeftShoulder;
      term.points = {peaks[0], peaks[1], 0, 0};
    } else if (i + 1 == n) {
      term.shape = Shape::kRightShoulder;
      term.points = {peaks[n - 2], peaks[n - 1], 0, 0};
    } else {
      term.shape = Shape::kTriangle;
      term.points = {peaks[i - 1], peaks[i], peaks[i + 1], 0};
    }
    terms.push_back(term);
  }
  return terms;
}

// What is wrong with a smooth term's parameters, or nothing: the index of the offending parameter
// and what was expected of it.
struct ParameterProblem {
  int index = -1;
  std::string message;
};

ParameterProblem smooth_parameter_problem(const Term& term) {
  const auto& p = term.points;
  const auto positive = [&](int k) -> ParameterProblem {
    if (p[k] > 0.0) return {};
    return {k, std::string("expected ") + shape_parameter_names(term.shape)[k] + " > 0, got " + format_number(p[k])};
  };
  switch (term.shape) {
    case Shape::kGaussian: return positive(1);
    case Shape::kGaussian2: {
      const ParameterProblem left = positive(1);
      return left.index >= 0 ? left : positive(3);
    }
    case Shape::kBell:
      if (p[1] == 0.0) return {1, "expected a non-zero width, got 0"};
      return {};
    case Shape::kZShape:
    case Shape::kSShape:
      if (!(p[0] < p[1]))
        return {1, "expected end > start, got start " + format_number(p[0]) + " and end " + format_number(p[1])};
      return {};
    case Shape::kPiShape:
      if (!(p[0] < p[1] && p[1] <= p[2] && p[2] < p[3])) {
        const int k = !(p[0] < p[1]) ? 1 : !(p[1] <= p[2]) ? 2 : 3;
        return {k, "expected bottom_left < top_left <= top_right < bottom_right, got " +
                       list_of({p[0], p[1], p[2], p[3]})};
      }
      return {};
    default: return {};
  }
}

// A term: `{name, shape, points: [...]}` for the breakpoint shapes, `{name, shape, <parameters>}`
// for the smooth ones (the keys of shape_parameter_names). Used for input terms and Mamdani sets.
Term parse_term(const YamlValue& value) {
  std::optional<Shape> shape;
  if (value.is_map() && value.node()["shape"])
    shape = parse_shape(YamlValue(value.node()["shape"], value.file(),
                                  value.context().empty() ? "shape" : value.context() + ".shape"));
  std::vector<const char*> keys = {"name", "shape"};
  const std::vector<const char*> parameters = shape ? shape_parameter_names(*shape) : std::vector<const char*>();
  if (!shape || shape_is_piecewise_linear(*shape))
    keys.push_back("points");
  else
    keys.insert(keys.end(), parameters.begin(), parameters.end());
  const MapReader reader(value, keys);
  Term term;
  const YamlValue name = reader.required("name");
  term.name = name.as_identifier();
  term.where = name.where();
  reader.required("shape");  // reports a missing shape
  term.shape = *shape;
  if (term.piecewise_linear()) {
    const YamlValue points_value = reader.required("points");
    const std::vector<YamlValue> points = points_value.items();
    if (static_cast<int>(points.size()) != term.point_count())
      points_value.fail("expected " + std::to_string(term.point_count()) + " points for a " + shape_name(term.shape) +
                        ", got " + std::to_string(points.size()));
    for (int i = 0; i < term.point_count(); ++i) term.points[i] = points[i].as_number();
    return term;
  }
  std::vector<YamlValue> values;
  for (size_t k = 0; k < parameters.size(); ++k) {
    values.push_back(reader.required(parameters[k]));
    term.points[k] = values.back().as_number();
  }
  const ParameterProblem problem = smooth_parameter_problem(term);
  if (problem.index >= 0) values[static_cast<size_t>(problem.index)].fail(problem.message);
  return term;
}

// Names an input in messages before its keys are checked, so that a misspelt key says which input.
YamlValue named_input(const YamlValue& item) {
  const YAML::Node name = item.is_map() ? item.node()["name"] : YAML::Node();
  return name && name.IsScalar() ? item.renamed("input " + quoted(name.Scalar())) : item;
}

InputVariable parse_input(const YamlValue& item) {
  const YamlValue value = named_input(item);
  const MapReader reader(value, {"name", "unit", "role", "range", "terms"});
  InputVariable input;
  input.where = value.where();
  input.name = reader.required("name").as_identifier();
  const std::string context = "input " + quoted(input.name);
  if (auto unit = reader.optional("unit")) input.unit = unit->as_string();
  if (auto role = reader.optional("role")) {
    const std::string r = role->renamed(context + ".role").as_choice({"heading_error", "velocity", "none"});
    input.role = r == "heading_error" ? InputRole::kHeadingError : r == "velocity" ? InputRole::kVelocity : InputRole::kNone;
  }
  std::tie(input.min, input.max) = reader.required("range").renamed(context + ".range").range();

  const YamlValue terms = reader.required("terms").renamed(context + ".terms");
  if (terms.is_map()) {
    const MapReader shorthand(terms, {"partition"});
    input.terms = expand_partition(shorthand.required("partition").renamed(context + ".terms.partition"), input);
  } else if (terms.is_sequence()) {
    for (const YamlValue& term : terms.items()) input.terms.push_back(parse_term(term));
  } else {
    terms.fail("expected a list of terms or a 'partition', got '" + terms.node().Scalar() + "'");
  }
  if (input.terms.empty()) terms.fail("expected at least one term");
  return input;
}

// The output terms of `type: constant`: a mapping from term name to constant.
void parse_constant_terms(const YamlValue& terms, OutputVariable& output, const std::string& range_text) {
  for (const auto& [key, constant] : named_entries(terms)) {
    OutputTerm term;
    term.name = key.as_identifier();
    term.where = key.where();
    term.value = constant.as_number();
    if (term.value < output.min || term.value > output.max)
      constant.fail("constant " + format_number(term.value) + " is outside the output's range " + range_text);
    output.terms.push_back(term);
  }
}

// `type: linear`: `- {name: A, coefficients: {input: c, ...}, constant: c0}`, a coefficient for
// every input (0 for an input the term does not depend on), so a file says what it means.
void parse_linear_terms(const YamlValue& terms, OutputVariable& output, const std::vector<InputVariable>& inputs) {
  for (const YamlValue& item : terms.items()) {
    const MapReader reader(item, {"name", "coefficients", "constant"});
    OutputTerm term;
    const YamlValue name = reader.required("name");
    term.name = name.as_identifier();
    term.where = name.where();
    const YamlValue coefficients = reader.required("coefficients");
    term.coefficients.assign(inputs.size(), 0.0);
    std::vector<bool> given(inputs.size(), false);
    for (const auto& [input_name, coefficient] : named_entries(coefficients)) {
      const std::string key = input_name.as_string();
      size_t i = 0;
      while (i < inputs.size() && inputs[i].name != key) ++i;
      if (i == inputs.size())
        input_name.fail("unknown input " + quoted(key) + "; expected one of " + names_of(inputs));
      term.coefficients[i] = coefficient.as_number();
      given[i] = true;
    }
    for (size_t i = 0; i < inputs.size(); ++i)
      if (!given[i])
        coefficients.fail("missing the coefficient of input " + quoted(inputs[i].name) +
                          "; every input needs one (write 0 for an input the term does not use)");
    term.value = reader.required("constant").as_number();
    output.terms.push_back(term);
  }
}

// `type: mamdani`: a list of fuzzy sets over the output's range, in the input terms' syntax.
void parse_mamdani_terms(const YamlValue& terms, OutputVariable& output) {
  for (const YamlValue& item : terms.items()) {
    OutputTerm term;
    term.set = parse_term(item);
    term.name = term.set.name;
    term.where = term.set.where;
    output.terms.push_back(term);
  }
}

OutputVariable parse_output(const YamlValue& value, const std::vector<InputVariable>& inputs) {
  const MapReader reader(value, {"name", "unit", "type", "range", "default", "terms"});
  OutputVariable output;
  output.where = value.where();
  output.name = reader.required("name").as_identifier();
  const std::string context = "output " + quoted(output.name);
  if (auto unit = reader.optional("unit")) output.unit = unit->as_string();
  if (auto type = reader.optional("type")) {
    const std::string kind = type->renamed(context + ".type").as_choice({"constant", "linear", "mamdani"});
    output.kind = kind == "constant" ? OutputKind::kConstant : kind == "linear" ? OutputKind::kLinear : OutputKind::kMamdani;
  }
  std::tie(output.min, output.max) = reader.required("range").renamed(context + ".range").range();
  const std::string range_text = "[" + format_number(output.min) + ", " + format_number(output.max) + "]";
  if (auto fallback = reader.optional("default")) {
    output.default_value = fallback->renamed(context + ".default").as_number();
    if (output.default_value < output.min || output.default_value > output.max)
      fallback->renamed(context + ".default").fail("the default " + format_number(output.default_value) +
                                                   " is outside the output's range " + range_text);
  } else if (output.min > 0.0 || output.max < 0.0) {
    value.renamed(context).fail("missing required field 'default' (the implicit default 0 is outside the output's "
                                "range " + range_text + ")");
  }
  const YamlValue terms = reader.required("terms").renamed(context + ".terms");
  switch (output.kind) {
    case OutputKind::kConstant:
      if (terms.is_sequence())
        terms.fail("expected a mapping of term name to constant for a constant output, got a list "
                   "(a list of terms is for 'type: linear' or 'type: mamdani')");
      parse_constant_terms(terms, output, range_text);
      break;
    case OutputKind::kLinear:
    case OutputKind::kMamdani:
      if (terms.is_map())
        terms.fail(std::string("expected a list of terms for a ") + output_kind_name(output.kind) +
                   " output, got a mapping (a mapping of term name to constant is for 'type: constant')");
      if (output.kind == OutputKind::kLinear)
        parse_linear_terms(terms, output, inputs);
      else
        parse_mamdani_terms(terms, output);
      break;
  }
  if (output.terms.empty()) terms.fail("expected at least one term");
  for (size_t i = 0; i < output.terms.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (output.terms[j].name == output.terms[i].name)
        throw SpecError(output.terms[i].where, "duplicate term name " + quoted(output.terms[i].name) + " in output " +
                                                   quoted(output.name) + " (first at line " +
                                                   std::to_string(output.terms[j].where.line) + ")");
  return output;
}

int find_input(const Spec& spec, const YamlValue& name_value) {
  const std::string name = name_value.as_string();
  for (size_t i = 0; i < spec.inputs.size(); ++i)
    if (spec.inputs[i].name == name) return static_cast<int>(i);
  name_value.fail("unknown input " + quoted(name) + "; expected one of " + names_of(spec.inputs));
}

int find_input_term(const InputVariable& input, const YamlValue& name_value) {
  const std::string name = name_value.as_string();
  const int index = input.term_index(name);
  if (index < 0)
    name_value.fail("unknown term " + quoted(name) + " of input " + quoted(input.name) + "; expected one of " +
                    names_of(input.terms));
  return index;
}

int find_output_term(const OutputVariable& output, const YamlValue& name_value) {
  const std::string name = name_value.as_string();
  const int index = output.term_index(name);
  if (index < 0)
    name_value.fail("unknown output term " + quoted(name) + " of output " + quoted(output.name) + "; expected one of " +
                    names_of(output.terms));
  return index;
}

// `matrix:` is the paper's Table 2 layout: one row per term of `rows`, one column per term of
// `columns`, each cell an output term.
std::vector<Rule> parse_rule_matrix(const Spec& spec, const YamlValue& value) {
  const MapReader reader(value, {"rows", "columns", "column_terms", "table"});
  if (spec.inputs.size() != 2)
    value.fail("a rule matrix needs exactly 2 inputs, the spec has " + std::to_string(spec.inputs.size()) +
               "; write the rules as a 'list'");
  const int row_input = find_input(spec, reader.required("rows"));
  const YamlValue columns_value = reader.required("columns");
  const int column_input = find_input(spec, columns_value);
  if (row_input == column_input) columns_value.fail("rows and columns must name different inputs");
  const InputVariable& rows = spec.inputs[row_input];
  const InputVariable& columns = spec.inputs[column_input];

  const YamlValue header_value = reader.required("column_terms");
  std::vector<int> column_of_cell;
  for (const YamlValue& name : header_value.items()) {
    const int term = find_input_term(columns, name);
    for (int seen : column_of_cell)
      if (seen == term) name.fail("column term " + quoted(columns.terms[term].name) + " appears twice");
    column_of_cell.push_back(term);
  }
  if (column_of_cell.size() != columns.terms.size()) {
    std::string missing;
    for (size_t t = 0; t < columns.terms.size(); ++t)
      if (std::find(column_of_cell.begin(), column_of_cell.end(), static_cast<int>(t)) == column_of_cell.end())
        missing += (missing.empty() ? "" : ", ") + columns.terms[t].name;
    header_value.fail("expected all " + std::to_string(columns.terms.size()) + " terms of input " + quoted(columns.name) +
                      " as columns, got " + std::to_string(column_of_cell.size()) + " (missing " + missing + ")");
  }

  const YamlValue table = reader.required("table");
  std::vector<bool> row_seen(rows.terms.size(), false);
  std::vector<Rule> rules;
  for (const auto& [key, cells_value] : named_entries(table)) {
    const int row_term = find_input_term(rows, key);
    row_seen[row_term] = true;
    const std::vector<YamlValue> cells = cells_value.items();
    if (cells.size() != column_of_cell.size())
      cells_value.fail("row " + quoted(rows.terms[row_term].name) + " has " + std::to_string(cells.size()) +
                       " cells, expected " + std::to_string(column_of_cell.size()) + " (one per column term)");
    for (size_t c = 0; c < cells.size(); ++c) {
      Rule rule;
      rule.antecedent.assign(2, Rule::kAnyTerm);
      rule.antecedent[row_input] = row_term;
      rule.antecedent[column_input] = column_of_cell[c];
      rule.consequent = find_output_term(spec.output, cells[c]);
      rule.where = cells[c].where();
      rules.push_back(rule);
    }
  }
  for (size_t r = 0; r < row_seen.size(); ++r)
    if (!row_seen[r]) table.fail("missing row " + quoted(rows.terms[r].name) + " of input " + quoted(rows.name));
  return rules;
}

// `list:` rules, `- if: {input: term, ...}` (all tests hold: `inference.and`) or `- if_any:
// {...}` (any test holds: `inference.or`), then `then: term`; an input left out is not tested.
std::vector<Rule> parse_rule_list(const Spec& spec, const YamlValue& value) {
  std::vector<Rule> rules;
  std::vector<size_t> test_counts;
  for (const YamlValue& item : value.items()) {
    const MapReader reader(item, {"if", "if_any", "then"});
    Rule rule;
    rule.where = item.where();
    rule.antecedent.assign(spec.inputs.size(), Rule::kAnyTerm);
    if (reader.has("if") == reader.has("if_any"))
      item.fail(std::string("expected exactly one of 'if' (all tests hold) or 'if_any' (any test holds), got ") +
                (reader.has("if") ? "both" : "neither"));
    rule.connective = reader.has("if") ? Connective::kAnd : Connective::kOr;
    const YamlValue condition = reader.required(rule.connective == Connective::kAnd ? "if" : "if_any");
    const auto tests = named_entries(condition);
    if (tests.empty()) condition.fail("expected at least one 'input: term' test");
    for (const auto& [input_name, term_name] : tests) {
      const int input = find_input(spec, input_name);
      rule.antecedent[input] = find_input_term(spec.inputs[input], term_name);
    }
    rule.consequent = find_output_term(spec.output, reader.required("then"));
    // With one test `if` and `if_any` mean the same.
    for (size_t r = 0; r < rules.size(); ++r)
      if (rules[r].antecedent == rule.antecedent &&
          (rules[r].connective == rule.connective || (tests.size() == 1 && test_counts[r] == 1)))
        item.fail("rule repeats the condition of the rule at line " + std::to_string(rules[r].where.line));
    rules.push_back(rule);
    test_counts.push_back(tests.size());
  }
  if (rules.empty()) value.fail("expected at least one rule");
  return rules;
}

double positive(const MapReader& reader, const char* key) {
  const YamlValue value = reader.required(key);
  const double number = value.as_number();
  if (!(number > 0.0)) value.fail("expected a positive number, got " + format_number(number));
  return number;
}

double non_negative(const YamlValue& value) {
  const double number = value.as_number();
  if (number < 0.0) value.fail("expected a number >= 0, got " + format_number(number));
  return number;
}

RealisticPlant parse_realistic(const YamlValue& value) {
  const MapReader reader(value, {"motor_time_constant_s", "encoder_counts_per_rev", "heading_noise_rad",
                                 "position_noise_m", "wheel_speed_noise_radps", "wheel_radius_tolerance",
                                 "latency_periods"});
  RealisticPlant plant;
  if (auto v = reader.optional("motor_time_constant_s")) plant.motor_time_constant_s = non_negative(*v);
  if (auto v = reader.optional("encoder_counts_per_rev")) {
    plant.encoder_counts_per_rev = v->as_integer();
    if (plant.encoder_counts_per_rev < 1)
      v->fail("expected a positive integer, got " + std::to_string(plant.encoder_counts_per_rev));
  }
  if (auto v = reader.optional("heading_noise_rad")) plant.heading_noise_rad = non_negative(*v);
  if (auto v = reader.optional("position_noise_m")) plant.position_noise_m = non_negative(*v);
  if (auto v = reader.optional("wheel_speed_noise_radps")) plant.wheel_speed_noise_radps = non_negative(*v);
  if (auto v = reader.optional("wheel_radius_tolerance")) {
    // The standard deviation of a relative error: 2 meant as 2 % would make wheel radii negative.
    plant.wheel_radius_tolerance = v->as_number();
    if (plant.wheel_radius_tolerance < 0.0 || plant.wheel_radius_tolerance > 0.1)
      v->fail("expected a fraction from 0 to 0.1 (0.002 is 0.2 %), got " + format_number(plant.wheel_radius_tolerance));
  }
  if (auto v = reader.optional("latency_periods")) {
    plant.latency_periods = v->as_integer();
    if (plant.latency_periods < 0 || plant.latency_periods > 100)
      v->fail("expected an integer from 0 to 100, got " + std::to_string(plant.latency_periods));
  }
  return plant;
}

Robot parse_robot(const YamlValue& value) {
  const MapReader reader(value, {"wheel_radius_m", "track_width_m", "wheel_speed_limit_radps", "realistic"});
  Robot robot;
  robot.wheel_radius_m = positive(reader, "wheel_radius_m");
  robot.track_width_m = positive(reader, "track_width_m");
  robot.wheel_speed_limit_radps = positive(reader, "wheel_speed_limit_radps");
  if (auto realistic = reader.optional("realistic")) robot.realistic = parse_realistic(*realistic);
  return robot;
}

const char* role_name(InputRole role) {
  switch (role) {
    case InputRole::kHeadingError: return "heading_error";
    case InputRole::kVelocity: return "velocity";
    case InputRole::kNone: return "none";
  }
  return "?";
}

// `inference:`. The Mamdani keys (implication, aggregation, resolution, sampling) are errors in a
// Sugeno spec, and each output kind has its own defuzzifiers.
Inference parse_inference(const YamlValue& value, const OutputVariable& output) {
  const MapReader reader(value, {"and", "or", "implication", "aggregation", "defuzzification", "resolution", "sampling"});
  const bool mamdani = output.kind == OutputKind::kMamdani;
  const auto mamdani_only = [&](const char* key) -> std::optional<YamlValue> {
    std::optional<YamlValue> v = reader.optional(key);
    if (v && !mamdani)
      v->fail(std::string("only a Mamdani controller has '") + key + "' (output " + quoted(output.name) +
              " is of type " + output_kind_name(output.kind) + ")");
    return v;
  };
  Inference inference;
  inference.defuzzifier = mamdani ? Defuzzifier::kCentroid : Defuzzifier::kWeightedAverage;
  if (auto op = reader.optional("and"))
    inference.and_operator = op->as_choice({"min", "product"}) == "min" ? AndOperator::kMin : AndOperator::kProduct;
  if (auto op = reader.optional("or"))
    inference.or_operator = op->as_choice({"max", "probabilistic"}) == "max" ? OrOperator::kMax : OrOperator::kProbabilistic;
  if (auto op = mamdani_only("implication"))
    inference.implication = op->as_choice({"min", "product"}) == "min" ? Implication::kMin : Implication::kProduct;
  if (auto op = mamdani_only("aggregation"))
    inference.aggregation = op->as_choice({"max", "sum"}) == "max" ? Aggregation::kMax : Aggregation::kSum;
  if (auto defuzz = reader.optional("defuzzification")) {
    const std::string name = defuzz->as_string();
    bool found = false;
    for (Defuzzifier d : {Defuzzifier::kWeightedAverage, Defuzzifier::kWeightedSum, Defuzzifier::kCentroid,
                          Defuzzifier::kBisector, Defuzzifier::kMeanOfMaximum, Defuzzifier::kSmallestOfMaximum,
                          Defuzzifier::kLargestOfMaximum}) {
      if (name != defuzzifier_name(d)) continue;
      if (defuzzifier_is_sugeno(d) == mamdani)
        defuzz->fail("'" + name + "' is a " + (mamdani ? "Sugeno" : "Mamdani") + " defuzzifier, and output " +
                     quoted(output.name) + " is of type " + output_kind_name(output.kind) + "; expected one of " +
                     (mamdani ? "centroid, bisector, mean_of_maximum, smallest_of_maximum, largest_of_maximum"
                              : "weighted_average, weighted_sum"));
      inference.defuzzifier = d;
      found = true;
    }
    if (!found) {
      if (mamdani)
        defuzz->as_choice({"centroid", "bisector", "mean_of_maximum", "smallest_of_maximum", "largest_of_maximum"});
      else
        defuzz->as_choice({"weighted_average", "weighted_sum"});
    }
  }
  if (auto resolution = mamdani_only("resolution")) {
    inference.resolution = resolution->as_integer();
    if (inference.resolution < 2 || inference.resolution > 1'000'000)
      resolution->fail("expected an integer from 2 to 1000000 (samples of the output range), got " +
                       std::to_string(inference.resolution));
  }
  if (auto sampling = mamdani_only("sampling"))
    inference.sampling = sampling->as_choice({"midpoint", "endpoints"}) == "midpoint" ? Inference::Sampling::kMidpoint
                                                                                     : Inference::Sampling::kEndpoints;
  return inference;
}

// `what` names the term ("term 'M' of input 'velocity'"), [lo, hi] is its variable's range.
void check_term(const std::string& what, double lo, double hi, const char* range_owner, const Term& term) {
  if (!term.piecewise_linear()) {
    const ParameterProblem problem = smooth_parameter_problem(term);
    if (problem.index >= 0)
      throw SpecError(term.where, what + ": " + shape_parameter_names(term.shape)[static_cast<size_t>(problem.index)] +
                                      ": " + problem.message);
    return;
  }
  std::vector<double> points(term.points.begin(), term.points.begin() + term.point_count());
  for (size_t i = 1; i < points.size(); ++i)
    if (points[i] < points[i - 1])
      throw SpecError(term.where, what + ": breakpoints must be non-decreasing (got " + list_of(points) + ")");
  // Breakpoints may lie beyond the range (MATLAB and fuzzylite files have them, e.g. a shoulder
  // written as a trapezoid whose outer foot is past the limit; the engine clamps its inputs), but
  // a term whose membership is 0 on all of the range would only ever be dead weight.
  const Support s = support(term, lo, hi);
  const bool misses = s.hi < lo || s.lo > hi || (s.hi == lo && !s.hi_closed) || (s.lo == hi && !s.lo_closed);
  if (misses)
    throw SpecError(term.where, what + ": lies outside the " + range_owner + "'s range [" + format_number(lo) + ", " +
                                    format_number(hi) + "] (breakpoints " + list_of(points) +
                                    "; its membership is 0 all over the range)");
  if ((term.shape == Shape::kTriangle || term.shape == Shape::kTrapezoid) && points.front() == points.back())
    throw SpecError(term.where, what + ": zero width (all breakpoints at " + format_number(points.front()) +
                                    "); the first breakpoint must be below the last");
}

}  // namespace

void validate_spec(const Spec& spec) {
  for (const InputVariable& input : spec.inputs) {
    for (size_t i = 0; i < input.terms.size(); ++i) {
      check_term("term " + quoted(input.terms[i].name) + " of input " + quoted(input.name), input.min, input.max,
                 "input", input.terms[i]);
      for (size_t j = 0; j < i; ++j)
        if (input.terms[j].name == input.terms[i].name)
          throw SpecError(input.terms[i].where, "duplicate term name " + quoted(input.terms[i].name) + " in input " +
                                                    quoted(input.name) + " (first at line " +
                                                    std::to_string(input.terms[j].where.line) + ")");
    }
  }
  const OutputVariable& output = spec.output;
  for (const OutputTerm& term : output.terms) {
    if (output.kind == OutputKind::kMamdani)
      check_term("term " + quoted(term.name) + " of output " + quoted(output.name), output.min, output.max, "output",
                 term.set);
    if (output.kind == OutputKind::kLinear && term.coefficients.size() != spec.inputs.size())
      throw SpecError(term.where, "term " + quoted(term.name) + " of output " + quoted(output.name) + ": " +
                                      std::to_string(term.coefficients.size()) + " coefficients for " +
                                      std::to_string(spec.inputs.size()) + " inputs");
  }
  if (defuzzifier_is_sugeno(spec.inference.defuzzifier) == (output.kind == OutputKind::kMamdani))
    throw SpecError(output.where, std::string("defuzzification ") + defuzzifier_name(spec.inference.defuzzifier) +
                                      " does not fit output " + quoted(output.name) + " of type " +
                                      output_kind_name(output.kind));
  for (size_t i = 0; i < spec.inputs.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (spec.inputs[j].name == spec.inputs[i].name)
        throw SpecError(spec.inputs[i].where, "duplicate input name " + quoted(spec.inputs[i].name) +
                                                  " (first at line " + std::to_string(spec.inputs[j].where.line) + ")");
  for (size_t i = 0; i < spec.inputs.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (spec.inputs[i].role != InputRole::kNone && spec.inputs[i].role == spec.inputs[j].role)
        throw SpecError(spec.inputs[i].where, "input " + quoted(spec.inputs[i].name) + ": role " +
                                                  role_name(spec.inputs[i].role) + " is already given to input " +
                                                  quoted(spec.inputs[j].name) + "; each role may be given once");
}

namespace {

Spec spec_from_document(const YamlValue& root, const std::string& path) {
  const MapReader reader(root, {"flcgen", "name", "prefix", "description", "inputs", "output", "inference", "rules",
                                "conventions", "robot", "control_period_s", "guidance", "tuning", "fixed_point"});
  Spec spec;
  spec.source_path = path;
  if (auto version = reader.optional("flcgen")) {
    const int number = version->as_integer();
    if (number != 1) version->fail("unsupported spec format version " + std::to_string(number) + "; expected 1");
  }
  spec.name = reader.required("name").as_identifier();
  spec.prefix = reader.has("prefix") ? reader.required("prefix").as_identifier() : spec.name;
  if (auto description = reader.optional("description")) spec.description = description->as_string();

  const YamlValue inputs = reader.required("inputs");
  for (const YamlValue& item : inputs.items()) spec.inputs.push_back(parse_input(item));
  if (spec.inputs.empty()) inputs.fail("expected at least one input");
  spec.output = parse_output(reader.required("output"), spec.inputs);
  if (spec.is_mamdani()) spec.inference.defuzzifier = Defuzzifier::kCentroid;

  if (auto inference = reader.optional("inference")) spec.inference = parse_inference(*inference, spec.output);

  validate_spec(spec);  // rules refer to terms: check the terms first

  const YamlValue rules = reader.required("rules");
  const MapReader rules_reader(rules, {"matrix", "list"});
  if (rules_reader.has("matrix") == rules_reader.has("list"))
    rules.fail(std::string("expected exactly one of 'matrix' or 'list', got ") +
               (rules_reader.has("matrix") ? "both" : "neither"));
  spec.rules = rules_reader.has("matrix") ? parse_rule_matrix(spec, rules_reader.required("matrix"))
                                          : parse_rule_list(spec, rules_reader.required("list"));

  if (auto conventions = reader.optional("conventions")) {
    const MapReader conv(*conventions, {"heading_error", "omega"});
    if (auto v = conv.optional("heading_error"))
      spec.heading_error_sign = v->as_choice({"robot_minus_target", "target_minus_robot"}) == "robot_minus_target"
                                    ? HeadingErrorSign::kRobotMinusTarget
                                    : HeadingErrorSign::kTargetMinusRobot;
    if (auto v = conv.optional("omega"))
      spec.omega_sign = v->as_choice({"counterclockwise_positive", "clockwise_positive"}) == "clockwise_positive"
                            ? OmegaSign::kClockwisePositive
                            : OmegaSign::kCounterclockwisePositive;
  }
  spec.robot = parse_robot(reader.required("robot"));
  if (reader.has("control_period_s")) spec.control_period_s = positive(reader, "control_period_s");
  if (auto guidance = reader.optional("guidance")) {
    const MapReader g(*guidance, {"lookahead_distance_m", "lookahead_time_s", "lookahead_time_slope_s_per_mps"});
    for (const GuidanceField& field : kGuidanceFields)
      if (auto v = g.optional(field.key)) spec.guidance.*field.member = non_negative(*v);
  }
  if (auto fixed_point = reader.optional("fixed_point")) {
    spec.fixed_point = parse_fixed_point_section(*fixed_point);
    for (const auto& [name, format] : spec.fixed_point->input_formats)
        if (spec.input_with_name(name) < 0)
          throw SpecError(spec.fixed_point->where, "fixed_point.inputs: unknown input '" + name + "'");
    for (const auto& [name, bits] : spec.fixed_point->uniform_cell_bits)
      if (spec.input_with_name(name) < 0)
        throw SpecError(spec.fixed_point->where, "fixed_point.uniform_cell_bits: unknown input '" + name + "'");
  }
  if (auto tuning = reader.optional("tuning")) {
    spec.tuning = parse_tuning_section(*tuning);
    for (const FreeBreakpoints& free : spec.tuning->breakpoints) {
      bool found = false;
      for (const InputVariable& input : spec.inputs) found = found || input.name == free.input;
      if (!found)
        throw SpecError(free.where, "tuning.breakpoints: unknown input " + quoted(free.input) + "; expected one of " +
                                        names_of(spec.inputs));
      // The tuner moves breakpoints; a smooth term's parameters are none.
      for (const Term& term : spec.inputs[static_cast<size_t>(spec.input_with_name(free.input))].terms)
        if (!term.piecewise_linear())
          throw SpecError(free.where, "tuning.breakpoints." + free.input + ": term " + quoted(term.name) + " is a " +
                                          shape_name(term.shape) +
                                          "; tune moves the breakpoints of triangle, trapezoid and shoulder terms "
                                          "only (leave this input out of tuning.breakpoints)");
      // The tuner's coding keeps the range limits fixed and every breakpoint between them.
      const InputVariable& free_input = spec.inputs[static_cast<size_t>(spec.input_with_name(free.input))];
      for (const Term& term : free_input.terms)
        for (int k = 0; k < term.point_count(); ++k)
          if (term.points[k] < free_input.min || term.points[k] > free_input.max)
            throw SpecError(free.where, "tuning.breakpoints." + free.input + ": term " + quoted(term.name) +
                                            " has breakpoint " + format_number(term.points[k]) +
                                            " outside the input's range [" + format_number(free_input.min) + ", " +
                                            format_number(free_input.max) +
                                            "]; tune moves breakpoints inside the range only");
    }
    if (spec.tuning->output && spec.output.kind != OutputKind::kConstant)
      throw SpecError(spec.tuning->output->where,
                      "tuning.output: output " + quoted(spec.output.name) + " is of type " +
                          output_kind_name(spec.output.kind) +
                          "; tune moves the constants of a constant output only (remove tuning.output)");
  }
  return spec;
}

}  // namespace

Spec load_spec(const std::string& path) { return spec_from_document(YamlValue::load_file(path), path); }

Spec load_spec_text(const std::string& text, const std::string& path) {
  return spec_from_document(YamlValue::load_text(text, path), path);
}

}  // namespace flcgen
