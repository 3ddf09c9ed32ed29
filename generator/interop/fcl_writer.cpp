// Writes a Spec as FCL in fuzzylite's dialect, the layout of fuzzylite 6's FclExporter: terms as
// fuzzylite classes ("TERM a := Triangle 0 1 2;"), a discrete term as IEC points, a constant
// singleton as a number. One statement per line, rule keywords in lower case: fuzzylite's
// FclImporter reads line by line and parses rules with its own (case-sensitive) rule parser, and
// IEC 61131-3 keywords are case-insensitive.
#include <algorithm>
#include <cctype>
#include <sstream>

#include "interop/interop_detail.hpp"
#include "spec/rule_text.hpp"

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

std::string set_text(const Term& term, double lo, double hi) {
  if (term.shape == Shape::kDiscrete && term.height == 1.0) {
    std::string out;
    for (const auto& [x, y] : term.xy) out += (out.empty() ? "(" : " (") + number_text(x) + ", " + number_text(y) + ")";
    return out;
  }
  return fuzzylite_set_text(term, lo, hi);
}

const char* fcl_tnorm(TNorm op) {
  switch (op) {
    case TNorm::kMinimum: return "MIN";
    case TNorm::kProduct: return "PROD";
    case TNorm::kBoundedDifference: return "BDIF";
    case TNorm::kDrasticProduct: return "DPROD";
    case TNorm::kEinsteinProduct: return "EPROD";
    case TNorm::kHamacherProduct: return "HPROD";
    case TNorm::kNilpotentMinimum: return "NMIN";
  }
  return "?";
}

const char* fcl_snorm(SNorm op) {
  switch (op) {
    case SNorm::kMaximum: return "MAX";
    case SNorm::kProbabilisticSum: return "ASUM";
    case SNorm::kBoundedSum: return "BSUM";
    case SNorm::kNormalizedSum: return "NSUM";
    case SNorm::kDrasticSum: return "DSUM";
    case SNorm::kEinsteinSum: return "ESUM";
    case SNorm::kHamacherSum: return "HSUM";
    case SNorm::kNilpotentMaximum: return "NMAX";
    case SNorm::kUnboundedSum: return "UnboundedSum";  // FCL has no name for it; fuzzylite reads its class name
  }
  return "?";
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

}  // namespace

std::string write_fcl(const Spec& original) {
  check_fuzzylite_semantics(original, "FCL");
  const Spec spec = with_fuzzylite_names(original);
  for (const InputVariable& input : spec.inputs) {
    check_name(input.name, input.where, "input");
    for (const Term& term : input.terms) check_name(term.name, term.where, "term");
  }
  for (const OutputVariable& output : spec.outputs) {
    check_name(output.name, output.where, "output");
    for (const OutputTerm& term : output.terms) check_name(term.name, term.where, "term");
    // fuzzylite reads an FCL Mamdani output with its default resolution, 100.
    if (output.kind == OutputKind::kMamdani && output.resolution != 100)
      export_error(output.where, "output '" + output.name + "': FCL has no resolution, and fuzzylite reads it as 100; "
                                 "this output samples " + std::to_string(output.resolution) + " points (export as .fll)");
  }
  for (const RuleBlock& block : spec.blocks)
    if (block.activation.kind != Activation::Kind::kGeneral)
      export_error(block.where, "FCL has no activation method; rule block '" + block.name + "' uses " +
                                    activation_name(block.activation.kind) + " (export as .fll)");

  std::ostringstream out;
  out << "FUNCTION_BLOCK " << sanitized_name(written_name(spec)) << "\n\n";
  out << "VAR_INPUT\n";
  for (const InputVariable& input : spec.inputs) out << "  " << input.name << ": REAL;\n";
  out << "END_VAR\n\nVAR_OUTPUT\n";
  for (const OutputVariable& output : spec.outputs) out << "  " << output.name << ": REAL;\n";
  out << "END_VAR\n";
  for (const InputVariable& input : spec.inputs) {
    out << "\nFUZZIFY " << input.name << "\n";
    if (!input.enabled) out << "  ENABLED : FALSE;\n";
    out << "  RANGE := (" << number_text(input.min) << " .. " << number_text(input.max) << ");\n";
    for (const Term& term : input.terms)
      out << "  TERM " << term.name << " := " << set_text(term, input.min, input.max) << ";\n";
    // fuzzylite's FCL has no LOCK for inputs: a clamped input reads the same on its range.
    out << "END_FUZZIFY\n";
  }
  for (const OutputVariable& output : spec.outputs) {
    out << "\nDEFUZZIFY " << output.name << "\n";
    if (!output.enabled) out << "  ENABLED : FALSE;\n";
    out << "  RANGE := (" << number_text(output.min) << " .. " << number_text(output.max) << ");\n";
    for (const OutputTerm& term : output.terms) {
      out << "  TERM " << term.name << " := ";
      if (term.form == OutputTerm::Form::kConstant)
        out << number_text(term.value);
      else if (term.form == OutputTerm::Form::kSet)
        out << set_text(term.set, output.min, output.max);
      else
        out << fuzzylite_output_term_text(spec, output, term);
      out << ";\n";
    }
    out << "  METHOD : " << method_name(output.defuzzifier) << ";\n";
    if (output.aggregation) out << "  ACCU : " << fcl_snorm(*output.aggregation) << ";\n";
    out << "  DEFAULT := " << number_text(output.default_value) << (output.lock_previous ? " | NC" : "") << ";\n";
    if (output.lock_range) out << "  LOCK : RANGE;\n";
    out << "END_DEFUZZIFY\n";
  }
  for (size_t b = 0; b < spec.blocks.size(); ++b) {
    const RuleBlock& block = spec.blocks[b];
    out << "\nRULEBLOCK " << (block.name.empty() ? "" : sanitized_name(block.name)) << "\n";
    if (!block.enabled) out << "  ENABLED : FALSE;\n";
    out << "  AND : " << fcl_tnorm(block.conjunction) << ";\n";
    out << "  OR : " << fcl_snorm(block.disjunction) << ";\n";
    out << "  ACT : " << fcl_tnorm(block.implication) << ";\n";
    int number = 0;
    for (const Rule& rule : spec.rules) {
      if (rule.block != static_cast<int>(b)) continue;
      if (!rule.enabled) export_error(rule.where, "a disabled rule has no FCL form");
      out << "  RULE " << ++number << " : " << rule_text(rule, spec) << ";\n";
    }
    out << "END_RULEBLOCK\n";
  }
  out << "\nEND_FUNCTION_BLOCK\n";
  return out.str();
}

}  // namespace flcgen::interop::detail
