// Reads a controller spec (YAML) into the resolved model and checks that it means something.
// Every mistake is a SpecError naming file:line:col, what is wrong and what was expected.
#pragma once

#include <string>

#include "spec/spec.hpp"

namespace flcgen {

Spec load_spec(const std::string& path);
// The same for a spec already in memory; `path` names it in messages and is Spec::source_path.
Spec load_spec_text(const std::string& text, const std::string& path);

// Parses every formula (function terms) of a built model against its variables; a mistake is a
// SpecError at the formula. Readers of other formats call it too.
void compile_formulas(Spec& spec);

// The semantic checks, on an already built model (the tuner re-checks decoded candidates).
void validate_spec(const Spec& spec);

}  // namespace flcgen
