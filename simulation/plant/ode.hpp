// Nonlinear plants written as expressions: x' = f(x, u, p, t), y = g(x, u, p, t), integrated
// with the classical fourth-order Runge-Kutta method at a fixed step, `substeps` steps per
// control period, the input held over the period.
//
// Expressions are muparser's (https://beltoforion.de/en/muparser/): + - * / ^, comparisons,
// && ||, the ternary c ? a : b, sin cos tan asin acos atan sinh cosh tanh exp ln log10 sqrt
// abs sign rint, min(a, b, ...) max(...) sum(...) avg(...), and the constants _pi and _e.
// Definitions are named intermediate values, computed in order before the derivatives, so a
// subexpression used several times is written, and computed, once.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/expression.hpp"
#include "plant/parameters.hpp"
#include "plant/plant.hpp"

namespace flcgen::sim {

struct NamedExpression {
  std::string name, expression;
};

// After every Runge-Kutta step the state is clamped into [min, max]: a physical stop, such as a
// tank that cannot hold less than nothing. (The derivative should not need values beyond the
// stop in the intermediate stages either: write sqrt(max(h, 0)), not sqrt(h).)
struct StateClamp {
  int state = 0;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

struct OdeModel {
  std::vector<std::string> states, inputs;
  std::vector<Parameter> parameters;
  std::vector<NamedExpression> definitions;
  std::vector<std::string> derivatives;  // one per state, d(state)/dt
  std::vector<NamedExpression> outputs;  // empty: the states themselves
  std::vector<StateClamp> clamps;
  int substeps = 1;
};

// Where a model's expression is, for messages: the derivative of state i, definition i, output i.
struct ExpressionSite {
  enum class Part { kDefinition, kDerivative, kOutput } part;
  int index;
};

// An ExpressionError that knows which of the model's expressions it is about.
class ModelExpressionError : public ExpressionError {
 public:
  ModelExpressionError(const ExpressionError& error, ExpressionSite site)
      : ExpressionError(error.position(), error.what()), site_(site) {}
  ExpressionSite site() const { return site_; }

 private:
  ExpressionSite site_;
};

// The compiled expressions of one model over its own variable slots.
class OdeFunctions {
 public:
  // Throws ModelExpressionError for a bad expression, std::invalid_argument for inconsistent
  // names or counts.
  explicit OdeFunctions(const OdeModel& model);

  void set_parameters(const std::vector<double>& values);
  // dx = f(x, u, t).
  void derivatives(const double* x, const double* u, double t, double* dx);
  void outputs(const double* x, const double* u, double t, double* y);
  bool outputs_are_states() const { return outputs_ == 0; }

 private:
  void load(const double* x, const double* u, double t);

  int states_, inputs_, parameters_, definitions_, outputs_;
  int time_slot_;
  ExpressionSet set_;
  // Each expression is compiled alone first, for its errors; the model is then evaluated as two
  // comma-separated lists, "d1 = (...), d2 = (...), (f1), (f2)" and the same with the outputs,
  // one muparser call each instead of one per definition and derivative.
  int derivative_list_ = -1, output_list_ = -1;
};

class OdePlant final : public Plant {
 public:
  OdePlant(const OdeModel& model, const PlantOptions& options, double period_s, const Variant& variant = {});

 private:
  void do_step(const InputVector& applied) override;
  void do_reset(const InputVector& applied) override;
  void compute_outputs(const InputVector& applied);

  OdeFunctions functions_;
  std::vector<StateClamp> clamps_;
  int substeps_;
};

PlantSignature ode_signature(const OdeModel& model);

}  // namespace flcgen::sim
