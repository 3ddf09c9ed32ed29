// Writes a Spec in fuzzylite's FLL, the layout of fuzzylite 6's FllExporter.
#include <sstream>

#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {
namespace {

// Words fuzzylite's rule parser gives a meaning: a name equal to one cannot appear in a rule.
bool is_fuzzylite_keyword(const std::string& word) {
  for (const char* k : {"if", "is", "then", "and", "or", "with", "not", "any", "extremely", "seldom", "somewhat", "very",
                        "none"})
    if (word == k) return true;
  return false;
}

void check_name(const std::string& name, const SourceLocation& where, const std::string& what) {
  if (is_fuzzylite_keyword(name))
    export_error(where, what + " '" + name + "' is a keyword of fuzzylite's rule language; rename it to export as .fll");
}

const char* defuzzifier_class(Defuzzifier d) {
  switch (d) {
    case Defuzzifier::kWeightedAverage: return "WeightedAverage";
    case Defuzzifier::kWeightedSum: return "WeightedSum";
    case Defuzzifier::kCentroid: return "Centroid";
    case Defuzzifier::kBisector: return "Bisector";
    case Defuzzifier::kMeanOfMaximum: return "MeanOfMaximum";
    case Defuzzifier::kSmallestOfMaximum: return "SmallestOfMaximum";
    case Defuzzifier::kLargestOfMaximum: return "LargestOfMaximum";
  }
  return "?";
}

}  // namespace

std::string fuzzylite_rule_text(const Spec& spec, const Rule& rule) {
  std::string text = "if";
  bool first = true;
  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    if (rule.antecedent[i] == Rule::kAnyTerm) continue;
    if (!first) text += rule.connective == Connective::kAnd ? " and" : " or";
    first = false;
    text += " " + spec.inputs[i].name + " is " + spec.inputs[i].terms[static_cast<size_t>(rule.antecedent[i])].name;
  }
  if (first) export_error(rule.where, "a rule that tests no input cannot be written in fuzzylite's rule language");
  return text + " then " + spec.output.name + " is " + spec.output.terms[static_cast<size_t>(rule.consequent)].name;
}

std::string write_fll(const Spec& spec) {
  const bool mamdani = spec.is_mamdani();
  const OutputVariable& output = spec.output;
  if (mamdani && spec.inference.sampling != Inference::Sampling::kMidpoint)
    export_error(output.where, "output '" + output.name + "': fuzzylite samples a Mamdani output at the midpoints of " +
                                   std::to_string(spec.inference.resolution) +
                                   " cells and the spec samples both ends; expected inference sampling: midpoint");
  for (const InputVariable& input : spec.inputs) {
    check_name(input.name, input.where, "input");
    for (const Term& term : input.terms) check_name(term.name, term.where, "term");
  }
  check_name(output.name, output.where, "output");
  for (const OutputTerm& term : output.terms) check_name(term.name, term.where, "term");

  std::ostringstream out;
  out << "Engine: " << spec.name << "\n";
  if (!spec.description.empty()) {
    std::string description = spec.description;
    for (char& c : description)
      if (c == '\n' || c == '\r' || c == '#') c = ' ';
    out << "  description: " << description << "\n";
  }
  for (const InputVariable& input : spec.inputs) {
    out << "InputVariable: " << input.name << "\n"
        << "  enabled: true\n"
        << "  range: " << number_text(input.min) << " " << number_text(input.max) << "\n"
        << "  lock-range: true\n";  // flcgen clamps every input into its range
    for (const Term& term : input.terms)
      out << "  term: " << term.name << " " << fuzzylite_term_text(term, input.min, input.max) << "\n";
  }
  out << "OutputVariable: " << output.name << "\n"
      << "  enabled: true\n"
      << "  range: " << number_text(output.min) << " " << number_text(output.max) << "\n"
      << "  lock-range: false\n";
  if (mamdani)
    out << "  aggregation: " << (spec.inference.aggregation == Aggregation::kMax ? "Maximum" : "UnboundedSum") << "\n"
        << "  defuzzifier: " << defuzzifier_class(spec.inference.defuzzifier) << " " << spec.inference.resolution << "\n";
  else  // no aggregation: fuzzylite then weighs every fired rule on its own, as flcgen does
    out << "  aggregation: none\n"
        << "  defuzzifier: " << defuzzifier_class(spec.inference.defuzzifier) << " TakagiSugeno\n";
  out << "  default: " << number_text(output.default_value) << "\n"
      << "  lock-previous: false\n";
  for (const OutputTerm& term : output.terms) {
    out << "  term: " << term.name << " ";
    switch (output.kind) {
      case OutputKind::kMamdani: out << fuzzylite_term_text(term.set, output.min, output.max); break;
      case OutputKind::kConstant: out << "Constant " << number_text(term.value); break;
      case OutputKind::kLinear:
        out << "Linear";
        for (double c : term.coefficients) out << " " << number_text(c);
        out << " " << number_text(term.value);
        break;
    }
    out << "\n";
  }
  out << "RuleBlock: rules\n"
      << "  enabled: true\n"
      << "  conjunction: " << (spec.inference.and_operator == AndOperator::kMin ? "Minimum" : "AlgebraicProduct") << "\n"
      << "  disjunction: " << (spec.inference.or_operator == OrOperator::kMax ? "Maximum" : "AlgebraicSum") << "\n"
      << "  implication: "
      << (!mamdani ? "none" : spec.inference.implication == Implication::kMin ? "Minimum" : "AlgebraicProduct") << "\n"
      << "  activation: General\n";
  for (const Rule& rule : spec.rules) out << "  rule: " << fuzzylite_rule_text(spec, rule) << "\n";
  return out.str();
}

}  // namespace flcgen::interop::detail
