#include "common/yaml_expression.hpp"

namespace flcgen::sim {

int expression_start_column(const YamlValue& value) {
  const SourceLocation at = value.where();
  const bool quoted = value.node().Tag() == "!";
  return at.column + (quoted ? 1 : 0);
}

SourceLocation expression_location(const YamlValue& value, int position) {
  SourceLocation at = value.where();
  if (at.line == 0) return at;
  at.column = expression_start_column(value) + position;
  return at;
}

void fail_expression(const YamlValue& value, const ExpressionError& error) {
  const std::string prefix = value.context().empty() ? "" : value.context() + ": ";
  throw SpecError(expression_location(value, error.position()),
                  prefix + "in '" + value.node().Scalar() + "': " + error.what());
}

}  // namespace flcgen::sim
