// Locating an expression's errors in the YAML file it came from.
#pragma once

#include "common/expression.hpp"
#include "common/yaml_reader.hpp"

namespace flcgen::sim {

// The file position of character `position` of a single-line scalar's text: a quoted scalar's
// text starts one column after its quote.
SourceLocation expression_location(const YamlValue& value, int position);

// The column (1-based) where the scalar's text starts.
int expression_start_column(const YamlValue& value);

[[noreturn]] void fail_expression(const YamlValue& value, const ExpressionError& error);

}  // namespace flcgen::sim
