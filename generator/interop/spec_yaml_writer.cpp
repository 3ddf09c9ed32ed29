// spec_to_yaml: a Spec as flcgen's YAML (docs/spec.md), the file `flcgen import` writes.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "interop/interop.hpp"
#include "interop/interop_detail.hpp"
#include "spec/rule_text.hpp"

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

// A number YAML reads back as the same double: ".nan", ".inf" and "-.inf" for the special ones.
std::string yaml_number(double value) {
  if (value != value) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  return number_text(value);
}

std::string term_text(const Term& term) {
  std::string out = "{name: " + yaml_name(term.name);
  if (!term.label.empty()) out += ", label: " + yaml_string(term.label);
  out += std::string(", shape: ") + shape_name(term.shape);
  if (term.height != 1.0) out += ", height: " + number_text(term.height);
  if (term.shape == Shape::kDiscrete) {
    out += ", xy: [";
    for (size_t k = 0; k < term.xy.size(); ++k)
      out += (k ? ", [" : "[") + number_text(term.xy[k].first) + ", " + number_text(term.xy[k].second) + "]";
    return out + "]}";
  }
  if (term.shape == Shape::kFunction) return out + ", formula: " + yaml_string(term.function.text) + "}";
  if (term.piecewise_linear()) {
    out += ", points: [";
    for (int k = 0; k < term.point_count(); ++k)
      out += (k ? ", " : "") + yaml_number(term.points[static_cast<size_t>(k)]);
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

// The word `type:` takes (constant and linear for Sugeno outputs whose terms are all so).
std::string output_type(const OutputVariable& output) {
  if (output.kind != OutputKind::kSugeno) return output_kind_name(output.kind);
  if (output.all_terms(OutputTerm::Form::kConstant)) return "constant";
  if (output.all_terms(OutputTerm::Form::kLinear)) return "linear";
  return "sugeno";
}

std::string hedged(const std::vector<Hedge>& hedges, const std::string& term) {
  std::string out;
  for (Hedge h : hedges) out += std::string(hedge_name(h)) + " ";
  if (!hedges.empty() && hedges.back() == Hedge::kAny) return yaml_string(out.substr(0, out.size() - 1));
  out += term;
  return hedges.empty() ? yaml_name(out) : yaml_string(out);
}

void write_output(std::ostringstream& out, const Spec& spec, const OutputVariable& output, const char* indent) {
  const std::string pad(indent);
  out << pad << "name: " << yaml_name(output.name) << "\n";
  if (!output.label.empty()) out << pad << "label: " << yaml_string(output.label) << "\n";
  if (!output.description.empty()) out << pad << "description: " << yaml_string(output.description) << "\n";
  if (!output.unit.empty()) out << pad << "unit: " << yaml_string(output.unit) << "\n";
  const bool labels = std::any_of(output.terms.begin(), output.terms.end(), [](const OutputTerm& t) { return !t.label.empty(); });
  // Constant terms with labels need the list form, which `type: sugeno` reads.
  const std::string type = output_type(output) == "constant" && labels ? "sugeno" : output_type(output);
  out << pad << "type: " << type << "\n"
      << pad << "range: " << range_text(output.min, output.max) << "\n"
      << pad << "default: " << yaml_number(output.default_value) << "\n";
  if (output.lock_previous) out << pad << "lock_previous: true\n";
  if (output.lock_range) out << pad << "lock_range: true\n";
  if (!output.enabled) out << pad << "enabled: false\n";
  out << pad << "defuzzification: " << defuzzifier_name(output.defuzzifier) << "\n";
  if (output.aggregation) out << pad << "aggregation: " << snorm_name(*output.aggregation) << "\n";
  if (output.kind == OutputKind::kMamdani)
    out << pad << "resolution: " << output.resolution << "\n"
        << pad << "sampling: " << (output.sampling == Sampling::kMidpoint ? "midpoint" : "endpoints") << "\n";
  if (type == "constant") {
    out << pad << "terms: {";
    for (size_t t = 0; t < output.terms.size(); ++t)
      out << (t ? ", " : "") << yaml_name(output.terms[t].name) << ": " << number_text(output.terms[t].value);
    out << "}\n";
    return;
  }
  out << pad << "terms:\n";
  for (const OutputTerm& term : output.terms) {
    out << pad << "  - ";
    if (term.form == OutputTerm::Form::kSet) {
      Term set = term.set;
      set.name = term.name;
      set.label = term.label;
      out << term_text(set) << "\n";
      continue;
    }
    out << "{name: " << yaml_name(term.name);
    if (!term.label.empty()) out << ", label: " << yaml_string(term.label);
    if (term.form == OutputTerm::Form::kFunction) {
      out << ", formula: " << yaml_string(term.function.text) << "}\n";
      continue;
    }
    if (term.form == OutputTerm::Form::kLinear) {
      out << ", coefficients: {";
      for (size_t i = 0; i < spec.inputs.size(); ++i)
        out << (i ? ", " : "") << yaml_name(spec.inputs[i].name) << ": "
            << number_text(i < term.coefficients.size() ? term.coefficients[i] : 0.0);
      out << "}";
    }
    out << ", constant: " << number_text(term.value) << "}\n";
  }
}

// A rule as a YAML list item: `if`/`if_any` for unhedged tests of inputs joined one way, `when`
// (fuzzylite's syntax) for the rest.
std::string rule_item(const Spec& spec, const Rule& rule) {
  std::string out = "{";
  bool and_seen = false, or_seen = false;
  for (const Antecedent::Step& step : rule.antecedent.steps) {
    and_seen = and_seen || step.kind == Antecedent::Step::Kind::kAnd;
    or_seen = or_seen || step.kind == Antecedent::Step::Kind::kOr;
  }
  std::vector<bool> seen(spec.inputs.size() + spec.outputs.size(), false);
  bool mapping = !(and_seen && or_seen);
  for (const Proposition& p : rule.antecedent.propositions) {
    const size_t key = p.on_output ? spec.inputs.size() + static_cast<size_t>(p.variable) : static_cast<size_t>(p.variable);
    mapping = mapping && !seen[key];
    seen[key] = true;
  }
  if (mapping) {
    out += or_seen ? "if_any: {" : "if: {";
    for (size_t k = 0; k < rule.antecedent.propositions.size(); ++k) {
      const Proposition& p = rule.antecedent.propositions[k];
      const std::string& variable = p.on_output ? spec.outputs[static_cast<size_t>(p.variable)].name
                                                : spec.inputs[static_cast<size_t>(p.variable)].name;
      const std::string& term = p.on_output
                                    ? spec.outputs[static_cast<size_t>(p.variable)].terms[static_cast<size_t>(p.term)].name
                                    : spec.inputs[static_cast<size_t>(p.variable)].terms[static_cast<size_t>(p.term)].name;
      out += (k ? ", " : "") + yaml_name(variable) + ": " + hedged(p.hedges, term);
    }
    out += "}";
  } else {
    out += "when: " + yaml_string(antecedent_text(rule.antecedent, spec));
  }
  out += ", then: ";
  const bool single = spec.outputs.size() == 1 && rule.conclusions.size() == 1 && !rule.conclusions[0].complement;
  if (single) {
    const Conclusion& c = rule.conclusions[0];
    out += hedged(c.hedges, spec.outputs[0].terms[static_cast<size_t>(c.term)].name);
  } else {
    out += "{";
    for (size_t k = 0; k < rule.conclusions.size(); ++k) {
      const Conclusion& c = rule.conclusions[k];
      const OutputVariable& output = spec.outputs[static_cast<size_t>(c.output)];
      std::string term = output.terms[static_cast<size_t>(c.term)].name;
      std::string text;
      for (Hedge h : c.hedges) text += std::string(hedge_name(h)) + " ";
      text = (c.complement ? "complement " : "") + text + term;
      out += (k ? ", " : "") + yaml_name(output.name) + ": " + (text == term ? yaml_name(term) : yaml_string(text));
    }
    out += "}";
  }
  if (rule.weight != 1.0) out += ", weight: " + number_text(rule.weight);
  if (!rule.enabled) out += ", enabled: false";
  return out + "}";
}

const char* activation_text(const Activation& a, std::string& storage) {
  if (a.kind == Activation::Kind::kGeneral || a.kind == Activation::Kind::kProportional) return activation_name(a.kind);
  storage = std::string("{method: ") + activation_name(a.kind);
  if (a.kind == Activation::Kind::kThreshold) {
    static const char* comparisons[] = {"'<'", "'<='", "'=='", "'!='", "'>='", "'>'"};
    storage += std::string(", comparison: ") + comparisons[static_cast<int>(a.comparison)] + ", value: " + number_text(a.threshold);
  } else {
    storage += ", rules: " + std::to_string(a.count);
    if (a.kind == Activation::Kind::kFirst || a.kind == Activation::Kind::kLast)
      storage += ", threshold: " + number_text(a.threshold);
  }
  storage += "}";
  return storage.c_str();
}

void write_block_keys(std::ostringstream& out, const RuleBlock& block, const char* indent, bool with_implication) {
  std::string storage;
  out << indent << "and: " << tnorm_name(block.conjunction) << "\n"
      << indent << "or: " << snorm_name(block.disjunction) << "\n";
  if (with_implication) out << indent << "implication: " << tnorm_name(block.implication) << "\n";
  if (block.activation.kind != Activation::Kind::kGeneral)
    out << indent << "activation: " << activation_text(block.activation, storage) << "\n";
}

}  // namespace

std::string spec_to_yaml(const Spec& spec) {
  std::ostringstream out;
  if (!spec.source_path.empty()) out << "# Written by flcgen " FLCGEN_VERSION " from " << spec.source_path << ".\n";
  out << "flcgen: 1\n"
      << "name: " << spec.name << "\n";
  if (!spec.label.empty()) out << "label: " << yaml_string(spec.label) << "\n";
  out << "prefix: " << spec.prefix << "\n";
  if (!spec.description.empty()) out << "description: " << yaml_string(spec.description) << "\n";
  if (spec.semantics != Semantics::kFuzzylite) out << "semantics: " << semantics_name(spec.semantics) << "\n";
  if (spec.tolerance != 0.0) out << "tolerance: " << number_text(spec.tolerance) << "\n";

  out << "\ninputs:\n";
  for (const InputVariable& input : spec.inputs) {
    out << "  - name: " << yaml_name(input.name) << "\n";
    if (!input.label.empty()) out << "    label: " << yaml_string(input.label) << "\n";
    if (!input.description.empty()) out << "    description: " << yaml_string(input.description) << "\n";
    if (!input.unit.empty()) out << "    unit: " << yaml_string(input.unit) << "\n";
    if (input.role != InputRole::kNone) out << "    role: " << role_name(input.role) << "\n";
    if (!input.enabled) out << "    enabled: false\n";
    if (!input.lock_range) out << "    lock_range: false\n";
    out << "    range: " << range_text(input.min, input.max) << "\n"
        << "    terms:\n";
    for (const Term& term : input.terms) out << "      - " << term_text(term) << "\n";
  }

  if (spec.outputs.size() == 1) {
    out << "\noutput:\n";
    write_output(out, spec, spec.outputs[0], "  ");
  } else {
    out << "\noutputs:\n";
    for (const OutputVariable& output : spec.outputs) {
      out << "  -\n";
      write_output(out, spec, output, "    ");
    }
  }

  const bool mamdani = std::any_of(spec.outputs.begin(), spec.outputs.end(),
                                   [](const OutputVariable& o) { return o.kind == OutputKind::kMamdani; });
  if (spec.blocks.size() == 1 && spec.blocks[0].enabled && spec.blocks[0].name.empty() &&
      spec.blocks[0].description.empty()) {
    out << "\ninference:\n";
    write_block_keys(out, spec.blocks[0], "  ", mamdani);
    out << "\nrules:\n  list:\n";
    for (const Rule& rule : spec.rules) out << "    - " << rule_item(spec, rule) << "\n";
  } else {
    out << "\nrule_blocks:\n";
    for (size_t b = 0; b < spec.blocks.size(); ++b) {
      const RuleBlock& block = spec.blocks[b];
      out << "  - name: " << yaml_string(block.name) << "\n";
      if (!block.description.empty()) out << "    description: " << yaml_string(block.description) << "\n";
      if (!block.enabled) out << "    enabled: false\n";
      write_block_keys(out, block, "    ", mamdani);
      out << "    rules:\n      list:\n";
      for (const Rule& rule : spec.rules)
        if (rule.block == static_cast<int>(b)) out << "        - " << rule_item(spec, rule) << "\n";
    }
  }

  out << "\nconventions:\n"
      << "  heading_error: "
      << (spec.heading_error_sign == HeadingErrorSign::kRobotMinusTarget ? "robot_minus_target" : "target_minus_robot")
      << "\n  omega: "
      << (spec.omega_sign == OmegaSign::kCounterclockwisePositive ? "counterclockwise_positive" : "clockwise_positive")
      << "\n";
  if (spec.robot) {
    const Robot placeholder = placeholder_robot();
    const bool from_another_format = spec.source_path.size() < 5 || spec.source_path.substr(spec.source_path.size() - 5) != ".yaml";
    if (from_another_format && spec.robot->wheel_radius_m == placeholder.wheel_radius_m &&
        spec.robot->track_width_m == placeholder.track_width_m &&
        spec.robot->wheel_speed_limit_radps == placeholder.wheel_speed_limit_radps)
      out << "\n# The robot and the look-ahead below come from no source file: .fis, .fll and .fcl have no place\n"
             "# for them. They are the paper's robot (specs/nguyen_vu_2021.yaml), so the controller can be\n"
             "# simulated once its inputs have roles; replace them with your robot's.";
    out << "\nrobot:\n"
        << "  wheel_radius_m: " << number_text(spec.robot->wheel_radius_m) << "\n"
        << "  track_width_m: " << number_text(spec.robot->track_width_m) << "\n"
        << "  wheel_speed_limit_radps: " << number_text(spec.robot->wheel_speed_limit_radps) << "\n";
    const RealisticPlant defaults, &plant = spec.robot->realistic;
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
  }
  out << "\ncontrol_period_s: " << number_text(spec.control_period_s) << "\n";
  bool guided = false;
  for (const GuidanceField& g : kGuidanceFields) guided = guided || spec.guidance.*g.member != 0.0;
  if (guided) {
    out << "\nguidance:\n";
    for (const GuidanceField& g : kGuidanceFields) out << "  " << g.key << ": " << number_text(spec.guidance.*g.member) << "\n";
  }
  return out.str();
}

}  // namespace flcgen::interop
