#include "emitter/float_baseline.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>


#include "common/number_format.hpp"
#include "emitter/template_render.hpp"

namespace flcgen {

namespace {

using kainjow::mustache::data;
using kainjow::mustache::list;

// The membership call of one term at x_<input>, with its breakpoints as float literals.
std::string membership_call(const std::string& prefix, const std::string& input, const Term& term) {
  static const char* functions[] = {"triangle", "trapezoid", "left_shoulder", "right_shoulder"};
  std::string call = prefix + "_flc_float_" + functions[static_cast<int>(term.shape)] + "(x_" + input;
  for (int k = 0; k < term.point_count(); ++k) call += ", " + float_literal(term.points[static_cast<size_t>(k)]);
  return call + ")";
}

// Names the generated step declares itself; an input may not take one.
void check_names(const Spec& spec) {
  static const std::set<std::string> reserved = {"out",   "weight",  "weighted_sum", "weight_sum",
                                                 "omega", "forward", "turn",         "linear_velocity"};
  std::set<std::string> taken;
  for (const InputVariable& input : spec.inputs) {
    for (const std::string& local : {input.name, "x_" + input.name, "mu_" + input.name}) {
      if (reserved.count(local) || !taken.insert(local).second)
        throw std::invalid_argument("float baseline: input '" + input.name + "' clashes with the generated name '" +
                                    local + "'; rename the input");
    }
  }
}

data template_data(const Spec& spec, const std::string& spec_sha256) {
  check_names(spec);
  const std::string prefix = spec.prefix;
  data d;
  d.set("version", FLCGEN_VERSION);
  d.set("spec_path", spec.source_path);
  d.set("spec_sha256", spec_sha256);
  d.set("spec_name", spec.name);
  d.set("prefix", prefix);
  d.set("GUARD", upper_case(prefix) + "_FLC_FLOAT_H");
  d.set("rule_count", std::to_string(spec.rules.size()));
  const bool min_and = spec.blocks[0].conjunction == TNorm::kMinimum;
  d.set("and_text", min_and ? "min" : "product");
  d.set("uses_min", min_and && spec.inputs.size() > 1);

  bool shapes[4] = {false, false, false, false};
  std::string step_parameters;
  list inputs;
  for (const InputVariable& input : spec.inputs) {
    data x;
    x.set("name", input.name);
    x.set("unit", input.unit.empty() ? std::string("no unit") : input.unit);
    x.set("min", float_literal(input.min));
    x.set("max", float_literal(input.max));
    x.set("min_text", format_number(input.min));
    x.set("max_text", format_number(input.max));
    x.set("term_count", std::to_string(input.terms.size()));
    list terms;
    for (size_t t = 0; t < input.terms.size(); ++t) {
      const Term& term = input.terms[t];
      shapes[static_cast<int>(term.shape)] = true;
      data entry;
      entry.set("input_name", input.name);
      entry.set("index", std::to_string(t));
      entry.set("term_name", term.name);
      entry.set("call", membership_call(prefix, input.name, term));
      terms.push_back(entry);
    }
    x.set("terms", terms);
    inputs.push_back(x);
    step_parameters += (step_parameters.empty() ? "" : ", ") + std::string("float ") + input.name;
  }
  d.set("inputs", inputs);
  d.set("uses_triangle", shapes[static_cast<int>(Shape::kTriangle)]);
  d.set("uses_trapezoid", shapes[static_cast<int>(Shape::kTrapezoid)]);
  d.set("uses_left_shoulder", shapes[static_cast<int>(Shape::kLeftShoulder)]);
  d.set("uses_right_shoulder", shapes[static_cast<int>(Shape::kRightShoulder)]);

  list rules;
  for (const Rule& rule : spec.rules) {
    std::string weight, text;
    const FlatAntecedent flat = *flat_antecedent(rule, spec.inputs.size());  // float_baseline_unsupported checked it
    for (size_t i = 0; i < spec.inputs.size(); ++i) {
      if (flat.terms[i] == Rule::kAnyTerm) continue;
      const InputVariable& input = spec.inputs[i];
      const std::string mu = "mu_" + input.name + "[" + std::to_string(flat.terms[i]) + "]";
      weight = weight.empty() ? mu : min_and ? prefix + "_flc_float_min(" + weight + ", " + mu + ")" : weight + " * " + mu;
      text += (text.empty() ? "" : ", ") + input.name + " " + input.terms[static_cast<size_t>(flat.terms[i])].name;
    }
    const OutputTerm& consequent = spec.outputs[0].terms[static_cast<size_t>(rule.conclusions[0].term)];
    data r;
    r.set("weight", weight.empty() ? std::string("1.0f") : weight);
    r.set("text", (text.empty() ? std::string("always") : text) + " -> " + consequent.name);
    r.set("consequent", float_literal(consequent.value));
    rules.push_back(r);
  }
  d.set("rules", rules);
  d.set("default_value", float_literal(spec.outputs[0].default_value));
  d.set("output_name", spec.outputs[0].name);
  d.set("output_unit", spec.outputs[0].unit);
  d.set("output_min", float_literal(spec.outputs[0].min));
  d.set("output_max", float_literal(spec.outputs[0].max));
  d.set("output_min_text", format_number(spec.outputs[0].min));
  d.set("output_max_text", format_number(spec.outputs[0].max));

  // The kinematics of resolve_kinematics(), in float: wheel = v / R +- s * omega * b / (2 R).
  const int velocity_input = spec.input_with_role(InputRole::kVelocity);
  const bool separate_velocity = velocity_input < 0;
  d.set("separate_velocity", separate_velocity);
  if (separate_velocity) step_parameters += ", float linear_velocity";
  d.set("step_parameters", step_parameters);
  d.set("velocity_name", separate_velocity ? std::string("linear_velocity")
                                           : spec.inputs[static_cast<size_t>(velocity_input)].name);
  const double radius = spec.robot->wheel_radius_m, track = spec.robot->track_width_m;
  const bool counterclockwise = spec.omega_sign == OmegaSign::kCounterclockwisePositive;
  d.set("inverse_radius", float_literal(1.0 / radius));
  d.set("turn_gain", float_literal((counterclockwise ? 1.0 : -1.0) * track / (2.0 * radius)));
  d.set("turn_gain_text", counterclockwise ? "b / (2 R)" : "-b / (2 R)");
  d.set("wheel_min", float_literal(-spec.robot->wheel_speed_limit_radps));
  d.set("wheel_max", float_literal(spec.robot->wheel_speed_limit_radps));
  d.set("wheel_limit_text", format_number(spec.robot->wheel_speed_limit_radps));
  d.set("wheel_radius_text", format_number(radius));
  d.set("track_width_text", format_number(track));
  d.set("omega_sign_text", counterclockwise ? "omega positive counterclockwise"
                                            : "omega positive clockwise: the right wheel slows for positive omega");
  return d;
}

}  // namespace

std::string float_literal(double value) {
  const float f = static_cast<float>(value);
  if (!std::isfinite(f)) throw std::invalid_argument("float_literal: " + format_number(value) + " is not a finite float");
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, f);
  if (error != std::errc()) throw std::logic_error("float_literal: cannot format " + format_number(value));
  std::string text(buffer, end);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";  // "5" -> "5.0"; "1e-07" keeps its exponent
  return text + "f";
}

std::string float_baseline_unsupported(const Spec& spec) {
  if (spec.outputs.size() != 1) return "the float baseline writes controllers with one output only";
  if (!spec.robot) return "the float baseline writes the robot's kinematics, and the spec has no robot";
  if (!spec.outputs[0].is_constant_sugeno())
    return std::string("output '") + spec.outputs[0].name + "' is of type " + output_kind_name(spec.outputs[0].kind) +
           " (the float baseline writes constant consequents only)";
  if (spec.outputs[0].defuzzifier != Defuzzifier::kWeightedAverage)
    return std::string("defuzzification ") + defuzzifier_name(spec.outputs[0].defuzzifier) +
           " (the float baseline writes the weighted average only)";
  if (spec.blocks.size() != 1 || (spec.blocks[0].conjunction != TNorm::kMinimum && spec.blocks[0].conjunction != TNorm::kProduct))
    return "the float baseline writes one rule block with min or product AND only";
  if (spec.tolerance != 0.0) return "the float baseline compares exactly (the spec has a tolerance)";
  for (const InputVariable& input : spec.inputs)
    for (const Term& term : input.terms)
      if (!term.piecewise_linear() || term.shape == Shape::kDiscrete || term.height != 1.0)
        return "term '" + term.name + "' of input '" + input.name + "' is a " + shape_name(term.shape) +
               " (the float baseline writes triangles, trapezoids and shoulders only)";
  for (const Rule& rule : spec.rules) {
    const std::optional<FlatAntecedent> flat = flat_antecedent(rule, spec.inputs.size());
    if (!flat || flat->connective == FlatAntecedent::Connective::kOr ||
        std::any_of(flat->negated.begin(), flat->negated.end(), [](bool n) { return n; }) || rule.weight != 1.0 ||
        rule.conclusions.size() != 1 || !rule.conclusions[0].hedges.empty())
      return "the rule at line " + std::to_string(rule.where.line) +
             " is not a plain AND rule of weight 1 (the float baseline writes those only)";
  }
  return "";
}

std::vector<GeneratedFile> emit_float_baseline(const Spec& spec, const std::string& spec_sha256) {
  const std::string unsupported = float_baseline_unsupported(spec);
  if (!unsupported.empty()) throw std::invalid_argument("float baseline: " + unsupported);
  data values = template_data(spec, spec_sha256);
  values.set("header", true);
  const std::string header = render_template("flc_float.c", values);
  values.set("header", false);
  const std::string source = render_template("flc_float.c", values);
  return {{spec.prefix + "_flc_float.h", header}, {spec.prefix + "_flc_float.c", source}};
}

}  // namespace flcgen
