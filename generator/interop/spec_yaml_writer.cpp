// spec_to_yaml: a Spec as flcgen's YAML (docs/spec.md), the file `flcgen import` writes.
#include <cctype>
#include <sstream>

#include "interop/interop.hpp"
#include "interop/interop_detail.hpp"

namespace flcgen::interop {
namespace {

using detail::number_text;

// Plain scalars that YAML (1.1 or 1.2) could read as something other than a string.
std::string yaml_name(const std::string& name) {
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* special : {"null", "true", "false", "yes", "no", "on", "off", "y", "n"})
    if (lower == special) return "'" + name + "'";
  return name;
}

std::string yaml_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string range_text(double lo, double hi) { return "[" + number_text(lo) + ", " + number_text(hi) + "]"; }

std::string term_text(const Term& term) {
  std::string out = "{name: " + yaml_name(term.name) + ", shape: " + shape_name(term.shape);
  if (term.piecewise_linear()) {
    out += ", points: [";
    for (int k = 0; k < term.point_count(); ++k) out += (k ? ", " : "") + number_text(term.points[static_cast<size_t>(k)]);
    return out + "]}";
  }
  const std::vector<const char*> names = shape_parameter_names(term.shape);
  for (size_t k = 0; k < names.size(); ++k) out += std::string(", ") + names[k] + ": " + number_text(term.points[k]);
  return out + "}";
}

const char* role_name(InputRole role) {
  switch (role) {
    case InputRole::kHeadingError: return "heading_error";
    case InputRole::kVelocity: return "velocity";
    case InputRole::kNone: return "none";
  }
  return "none";
}

bool same_robot(const Robot& a, const Robot& b) {
  return a.wheel_radius_m == b.wheel_radius_m && a.track_width_m == b.track_width_m &&
         a.wheel_speed_limit_radps == b.wheel_speed_limit_radps;
}

}  // namespace

std::string spec_to_yaml(const Spec& spec) {
  std::ostringstream out;
  if (!spec.source_path.empty()) out << "# Written by flcgen " FLCGEN_VERSION " from " << spec.source_path << ".\n";
  out << "flcgen: 1\n"
      << "name: " << spec.name << "\n"
      << "prefix: " << spec.prefix << "\n";
  if (!spec.description.empty()) out << "description: " << yaml_string(spec.description) << "\n";

  out << "\ninputs:\n";
  for (const InputVariable& input : spec.inputs) {
    out << "  - name: " << yaml_name(input.name) << "\n";
    if (!input.unit.empty()) out << "    unit: " << yaml_string(input.unit) << "\n";
    if (input.role != InputRole::kNone) out << "    role: " << role_name(input.role) << "\n";
    out << "    range: " << range_text(input.min, input.max) << "\n"
        << "    terms:\n";
    for (const Term& term : input.terms) out << "      - " << term_text(term) << "\n";
  }

  const OutputVariable& output = spec.output;
  out << "\noutput:\n"
      << "  name: " << yaml_name(output.name) << "\n";
  if (!output.unit.empty()) out << "  unit: " << yaml_string(output.unit) << "\n";
  out << "  type: " << output_kind_name(output.kind) << "\n"
      << "  range: " << range_text(output.min, output.max) << "\n"
      << "  default: " << number_text(output.default_value) << "\n";
  switch (output.kind) {
    case OutputKind::kConstant:
      out << "  terms: {";
      for (size_t t = 0; t < output.terms.size(); ++t)
        out << (t ? ", " : "") << yaml_name(output.terms[t].name) << ": " << number_text(output.terms[t].value);
      out << "}\n";
      break;
    case OutputKind::kLinear:
      out << "  terms:\n";
      for (const OutputTerm& term : output.terms) {
        out << "    - {name: " << yaml_name(term.name) << ", coefficients: {";
        for (size_t i = 0; i < spec.inputs.size(); ++i)
          out << (i ? ", " : "") << yaml_name(spec.inputs[i].name) << ": "
              << number_text(i < term.coefficients.size() ? term.coefficients[i] : 0.0);
        out << "}, constant: " << number_text(term.value) << "}\n";
      }
      break;
    case OutputKind::kMamdani:
      out << "  terms:\n";
      for (const OutputTerm& term : output.terms) {
        Term set = term.set;
        set.name = term.name;
        out << "    - " << term_text(set) << "\n";
      }
      break;
  }

  const Inference& inference = spec.inference;
  out << "\ninference:\n"
      << "  and: " << and_operator_name(inference.and_operator) << "\n"
      << "  or: " << or_operator_name(inference.or_operator) << "\n";
  if (spec.is_mamdani())
    out << "  implication: " << implication_name(inference.implication) << "\n"
        << "  aggregation: " << aggregation_name(inference.aggregation) << "\n";
  out << "  defuzzification: " << defuzzifier_name(inference.defuzzifier) << "\n";
  if (spec.is_mamdani())
    out << "  resolution: " << inference.resolution << "\n"
        << "  sampling: " << (inference.sampling == Inference::Sampling::kMidpoint ? "midpoint" : "endpoints") << "\n";

  out << "\nrules:\n  list:\n";
  for (const Rule& rule : spec.rules) {
    out << "    - {" << (rule.connective == Connective::kAnd ? "if" : "if_any") << ": {";
    bool first = true;
    for (size_t i = 0; i < spec.inputs.size(); ++i) {
      if (rule.antecedent[i] == Rule::kAnyTerm) continue;
      out << (first ? "" : ", ") << yaml_name(spec.inputs[i].name) << ": "
          << yaml_name(spec.inputs[i].terms[static_cast<size_t>(rule.antecedent[i])].name);
      first = false;
    }
    out << "}, then: " << yaml_name(output.terms[static_cast<size_t>(rule.consequent)].name) << "}\n";
  }

  out << "\nconventions:\n"
      << "  heading_error: "
      << (spec.heading_error_sign == HeadingErrorSign::kRobotMinusTarget ? "robot_minus_target" : "target_minus_robot")
      << "\n  omega: "
      << (spec.omega_sign == OmegaSign::kCounterclockwisePositive ? "counterclockwise_positive" : "clockwise_positive")
      << "\n\n";
  if (same_robot(spec.robot, detail::placeholder_robot()))
    out << "# The robot and the look-ahead below come from no source file: .fis, .fll and .fcl have no place\n"
           "# for them. They are the paper's robot (specs/nguyen_vu_2021.yaml), so the controller can be\n"
           "# simulated once its inputs have roles; replace them with your robot's.\n";
  out << "robot:\n"
      << "  wheel_radius_m: " << number_text(spec.robot.wheel_radius_m) << "\n"
      << "  track_width_m: " << number_text(spec.robot.track_width_m) << "\n"
      << "  wheel_speed_limit_radps: " << number_text(spec.robot.wheel_speed_limit_radps) << "\n";
  const RealisticPlant defaults, &plant = spec.robot.realistic;
  std::ostringstream realistic;
  const auto field = [&](const char* key, double value, double fallback) {
    if (value != fallback) realistic << "    " << key << ": " << number_text(value) << "\n";
  };
  field("motor_time_constant_s", plant.motor_time_constant_s, defaults.motor_time_constant_s);
  field("encoder_counts_per_rev", plant.encoder_counts_per_rev, defaults.encoder_counts_per_rev);
  field("heading_noise_rad", plant.heading_noise_rad, defaults.heading_noise_rad);
  field("position_noise_m", plant.position_noise_m, defaults.position_noise_m);
  field("wheel_speed_noise_radps", plant.wheel_speed_noise_radps, defaults.wheel_speed_noise_radps);
  field("wheel_radius_tolerance", plant.wheel_radius_tolerance, defaults.wheel_radius_tolerance);
  field("latency_periods", plant.latency_periods, defaults.latency_periods);
  if (!realistic.str().empty()) out << "  realistic:\n" << realistic.str();
  out << "\ncontrol_period_s: " << number_text(spec.control_period_s) << "\n"
      << "\nguidance:\n";
  for (const GuidanceField& g : kGuidanceFields) out << "  " << g.key << ": " << number_text(spec.guidance.*g.member) << "\n";
  return out.str();
}

}  // namespace flcgen::interop
