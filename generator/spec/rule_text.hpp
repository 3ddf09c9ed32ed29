// fuzzylite's rule syntax, read and written: the `when:` antecedents of a YAML spec and the rules
// of .fll and .fcl files.
//
//   rule        := "if" antecedent "then" conclusion ("and" conclusion)* ["with" weight]
//   antecedent  := conjunct ("or" conjunct)*            (and binds tighter than or, as in fuzzylite)
//   conjunct    := factor ("and" factor)*
//   factor      := "(" antecedent ")" | variable "is" hedge* (term | "any")
//   conclusion  := output "is" hedge* term
//   hedge       := "not" | "seldom" | "somewhat" | "very" | "extremely"
// A variable or term is found by its name, else by its label (the name in the source file).
#pragma once

#include <optional>
#include <string>

#include "spec/spec.hpp"

namespace flcgen {

// Errors are SpecErrors at `where` moved right by the offending word's offset in `text`.
Antecedent parse_antecedent_text(const std::string& text, const Spec& spec, const SourceLocation& where);
// A whole rule; the caller sets Rule::block.
Rule parse_rule_text(const std::string& text, const Spec& spec, const SourceLocation& where);

// The antecedent in that syntax, with the parentheses its structure needs and no more.
std::string antecedent_text(const Antecedent& antecedent, const Spec& spec);
// "if ... then ... [with w]" (the weight when it is not 1).
std::string rule_text(const Rule& rule, const Spec& spec);

std::optional<Hedge> hedge_from_word(const std::string& word);
std::string hedge_words();  // "not, seldom, ..." for messages

}  // namespace flcgen
