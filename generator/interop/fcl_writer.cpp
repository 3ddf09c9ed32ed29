// Writes a Spec as IEC 61131-7 FCL. Piecewise-linear terms are point lists and singletons are
// numbers, which any IEC tool reads; smooth and linear terms use fuzzylite's dialect
// ("Gaussian 0 0.3", "Linear 1 2 0"), which only fuzzylite reads. One statement per line, rule
// keywords in lower case: fuzzylite's FclImporter reads line by line and parses rules with its own
// (case-sensitive) rule parser, and IEC 61131-3 keywords are case-insensitive.
#include <algorithm>
#include <cctype>
#include <sstream>

#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {
namespace {

bool is_reserved(const std::string& name) {
  std::string up;
  for (char c : name) up += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const char* k : {"FUNCTION_BLOCK", "END_FUNCTION_BLOCK", "VAR_INPUT", "VAR_OUTPUT", "END_VAR", "FUZZIFY",
                        "END_FUZZIFY", "DEFUZZIFY", "END_DEFUZZIFY", "RULEBLOCK", "END_RULEBLOCK", "TERM", "RANGE",
                        "METHOD", "DEFAULT", "ACCU", "ACT", "AND", "OR", "NOT", "IF", "IS", "THEN", "WITH", "RULE",
                        "REAL", "NC", "LOCK", "ENABLED", "NONE", "VERY", "SOMEWHAT", "EXTREMELY", "SELDOM", "ANY"})
    if (up == k) return true;
  return false;
}

void check_name(const std::string& name, const SourceLocation& where, const std::string& what) {
  if (is_reserved(name))
    export_error(where, what + " '" + name + "' is an FCL keyword (in any case); rename it to export as .fcl");
}

// (x, m) pairs of a breakpoint shape. Outside the first and last points the degree stays, as
// IEC 61131-7 says, so a point is left out when its neighbour has the same degree (a trapezoid
// with one peak is a triangle's points) or when it is the foot of a vertical edge at or beyond the
// range limit: a point list has two degrees on a vertical edge, of which fuzzylite takes the
// outer one, and flcgen the top.
std::string points_text(const Term& term, double lo, double hi) {
  const auto& p = term.points;
  std::vector<std::pair<double, double>> points;
  switch (term.shape) {
    case Shape::kTriangle: points = {{p[0], 0.0}, {p[1], 1.0}, {p[2], 0.0}}; break;
    case Shape::kTrapezoid: points = {{p[0], 0.0}, {p[1], 1.0}, {p[2], 1.0}, {p[3], 0.0}}; break;
    case Shape::kLeftShoulder: points = {{p[0], 1.0}, {p[1], 0.0}}; break;
    case Shape::kRightShoulder: points = {{p[0], 0.0}, {p[1], 1.0}}; break;
    default: break;
  }
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() >= 2 && points[0].first <= lo && points[0].first == points[1].first) points.erase(points.begin());
  const size_t n = points.size();
  if (n >= 2 && points[n - 1].first >= hi && points[n - 1].first == points[n - 2].first) points.pop_back();
  while (points.size() >= 2 && points[0].second == points[1].second) points.erase(points.begin());
  while (points.size() >= 2 && points[points.size() - 1].second == points[points.size() - 2].second) points.pop_back();
  std::string out;
  for (const auto& [x, m] : points) out += (out.empty() ? "(" : " (") + number_text(x) + ", " + number_text(m) + ")";
  return out;
}

std::string term_text(const Term& term, double lo, double hi) {
  return term.piecewise_linear() ? points_text(term, lo, hi) : fuzzylite_term_text(term, lo, hi);
}

const char* method_name(Defuzzifier d) {
  switch (d) {
    case Defuzzifier::kWeightedAverage: return "COGS";
    case Defuzzifier::kWeightedSum: return "COGSS";
    case Defuzzifier::kCentroid: return "COG";
    case Defuzzifier::kBisector: return "COA";
    case Defuzzifier::kMeanOfMaximum: return "MM";
    case Defuzzifier::kSmallestOfMaximum: return "LM";
    case Defuzzifier::kLargestOfMaximum: return "RM";
  }
  return "?";
}

std::string range_text(double lo, double hi) { return "(" + number_text(lo) + " .. " + number_text(hi) + ")"; }

}  // namespace

std::string write_fcl(const Spec& spec) {
  const bool mamdani = spec.is_mamdani();
  const OutputVariable& output = spec.output;
  if (mamdani && (spec.inference.resolution != 100 || spec.inference.sampling != Inference::Sampling::kMidpoint))
    export_error(output.where, "output '" + output.name + "': FCL cannot say how a Mamdani output is sampled and "
                               "fuzzylite reads it with 100 midpoints; expected inference resolution: 100 and "
                               "sampling: midpoint");
  for (const InputVariable& input : spec.inputs) {
    check_name(input.name, input.where, "input");
    for (const Term& term : input.terms) check_name(term.name, term.where, "term");
  }
  check_name(output.name, output.where, "output");
  for (const OutputTerm& term : output.terms) check_name(term.name, term.where, "term");
  check_name(spec.name, {spec.source_path, 0, 0}, "the function block name");

  std::ostringstream out;
  out << "FUNCTION_BLOCK " << spec.name << "\n\nVAR_INPUT\n";
  for (const InputVariable& input : spec.inputs) out << "    " << input.name << " : REAL;\n";
  out << "END_VAR\n\nVAR_OUTPUT\n    " << output.name << " : REAL;\nEND_VAR\n";
  for (const InputVariable& input : spec.inputs) {
    out << "\nFUZZIFY " << input.name << "\n"
        << "    RANGE := " << range_text(input.min, input.max) << ";\n";
    for (const Term& term : input.terms)
      out << "    TERM " << term.name << " := " << term_text(term, input.min, input.max) << ";\n";
    out << "END_FUZZIFY\n";
  }
  out << "\nDEFUZZIFY " << output.name << "\n"
      << "    RANGE := " << range_text(output.min, output.max) << ";\n";
  for (const OutputTerm& term : output.terms) {
    out << "    TERM " << term.name << " := ";
    switch (output.kind) {
      case OutputKind::kMamdani: out << term_text(term.set, output.min, output.max); break;
      case OutputKind::kConstant: out << number_text(term.value); break;
      case OutputKind::kLinear:
        out << "Linear";
        for (double c : term.coefficients) out << " " << number_text(c);
        out << " " << number_text(term.value);
        break;
    }
    out << ";\n";
  }
  out << "    METHOD : " << method_name(spec.inference.defuzzifier) << ";\n";
  // fuzzylite takes the aggregation from DEFUZZIFY; IEC 61131-7 puts ACCU in the RULEBLOCK, below.
  // Singletons have none: fuzzylite then weighs every fired rule on its own, as flcgen does.
  const char* accu = spec.inference.aggregation == Aggregation::kMax ? "MAX" : "UnboundedSum";
  if (mamdani) out << "    ACCU : " << accu << ";\n";
  out << "    DEFAULT := " << number_text(output.default_value) << ";\n"
      << "END_DEFUZZIFY\n\nRULEBLOCK rules\n"
      << "    AND : " << (spec.inference.and_operator == AndOperator::kMin ? "MIN" : "PROD") << ";\n"
      << "    OR : " << (spec.inference.or_operator == OrOperator::kMax ? "MAX" : "ASUM") << ";\n";
  if (mamdani) out << "    ACT : " << (spec.inference.implication == Implication::kMin ? "MIN" : "PROD") << ";\n";
  for (size_t r = 0; r < spec.rules.size(); ++r)
    out << "    RULE " << r + 1 << " : " << fuzzylite_rule_text(spec, spec.rules[r]) << ";\n";
  out << "END_RULEBLOCK\n\nEND_FUNCTION_BLOCK\n";
  return out.str();
}

}  // namespace flcgen::interop::detail
