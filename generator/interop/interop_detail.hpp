// What the readers and writers of generator/interop share; not part of the interop API.
#pragma once

#include <string>
#include <vector>

#include "interop/text_scanner.hpp"
#include "spec/spec.hpp"

namespace flcgen::interop::detail {

Spec read_fis(const std::string& text, const std::string& path);
Spec read_fll(const std::string& text, const std::string& path);
Spec read_fcl(const std::string& text, const std::string& path);
std::string write_fis(const Spec& spec);
std::string write_fll(const Spec& spec);
std::string write_fcl(const Spec& spec);

// The shortest text that reads back as the same double (common/number_format).
std::string number_text(double value);
// [A-Za-z_][A-Za-z0-9_]*, what a flcgen spec accepts as a name.
bool is_identifier(const std::string& text);
// A name from a file, or a SpecError at the token saying why flcgen cannot take it.
std::string checked_name(const TokenCursor& cursor, const Token& token, const std::string& what);
// A flcgen name made from free text (a system or file name; any .fis name, since .fis rules
// refer to terms by index): other characters become '_', a leading digit gets a '_' before it.
std::string sanitized_name(const std::string& text);
std::string file_stem(const std::string& path);

// True when no two rules share a consequent term: then an aggregation that merges the rules of
// one term (max) gives what flcgen's per-rule sum gives.
bool consequents_unique(const Spec& spec);

// The index of the input a rule being read names; an unknown name is an error at the token.
int rule_input(const TokenCursor& cursor, const Spec& spec, const Token& variable);

// Records "variable is term" in a rule being read (.fll and .fcl rules name their terms): an
// unknown term, or a second test of the same input, is an error at the token.
void add_antecedent(const TokenCursor& cursor, const Spec& spec, Rule& rule, int input, const Token& variable,
                    const Token& term);

// A term written as a fuzzylite class, "Class p1 p2 ..." (FLL, and fuzzylite's FCL dialect).
struct FuzzyliteTerm {
  enum class Kind { kShape, kConstant, kLinear } kind = Kind::kShape;
  Term term;                    // kShape
  std::vector<double> values;   // kConstant: {c}; kLinear: c1 ... cn c0
};
// class_token names the class; parameters are its numbers. Throws at class_token for an unknown
// or unsupported class, a wrong count or a height other than 1.
FuzzyliteTerm fuzzylite_term(const TokenCursor& cursor, const Token& class_token, const std::string& name,
                             const std::vector<double>& parameters, const std::vector<Token>& parameter_tokens);
// "Triangle 0 0.5 1"; a shoulder with a vertical edge becomes a Trapezoid reaching the range end.
std::string fuzzylite_term_text(const Term& term, double range_min, double range_max);
// "if a is X and b is Y then z is W", the untested inputs left out (FLL and FCL rules).
std::string fuzzylite_rule_text(const Spec& spec, const Rule& rule);

// What a writer throws when its format cannot say what the spec means: a SpecError at the term,
// rule or output concerned.
[[noreturn]] void export_error(const SourceLocation& where, const std::string& message);

// What an imported spec gets for the sections the formats have no place for, so that it loads
// and simulates: the paper's robot and look-ahead (spec_to_yaml says they came from no source).
Robot placeholder_robot();
Guidance placeholder_guidance();

}  // namespace flcgen::interop::detail
