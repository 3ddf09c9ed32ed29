// The float reference engine.
//
// Sugeno (constant or linear consequents):
//   y = sum_r w_r z_r / sum_r w_r   (weighted_average)   or   y = sum_r w_r z_r   (weighted_sum)
// with w_r = AND_i mu_{r,i}(x_i) (AND = min or product) for an `if` rule and OR_i mu_{r,i}(x_i)
// (OR = max or probabilistic a + b - ab) for an `if_any` rule, and z_r the rule's constant or
// its linear function sum_i c_i x_i + c_0 of the (clamped) inputs. The weighted average of
// constants is clamped to the output's range, which it leaves only by the rounding of the sums
// (by a few ulp at the limits).
//
// Mamdani: each rule's strength w_r cuts its output set, min(w_r, mu(y)) or w_r mu(y); the cut sets
// are aggregated (max, or the unbounded sum) at `resolution` samples of the output range (midpoints
// of equal cells, or an evenly spaced grid with both ends), and the aggregate is defuzzified by
// fuzzylite 6's algorithm for the chosen method (docs/spec.md#inference).
//
// Inputs are clamped to their declared range first, so shoulders saturate and no input is ever
// "outside" the controller. When no rule fires (every strength 0; Mamdani: also when the
// aggregate is 0 at every sample) the result is the output's declared default. NaN inputs give NaN.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "spec/spec.hpp"

namespace flcgen {

class Engine {
 public:
  explicit Engine(const Spec& spec);

  int input_count() const { return static_cast<int>(inputs_.size()); }

  // inputs points at input_count() values, in the spec's input order.
  double evaluate(const double* inputs) const;
  double evaluate(double x0, double x1) const {
    const double in[2] = {x0, x1};
    return evaluate(in);
  }
  // The sum of rule strengths at a point: 0 means no rule fires there.
  double total_weight(const double* inputs) const;

  // Mamdani: the output samples and the aggregated set at them (empty for Sugeno).
  const std::vector<double>& output_samples() const { return samples_; }
  std::vector<double> aggregate(const double* inputs) const;

 private:
  static constexpr int kMaxInputs = 8;
  static constexpr int kMaxTerms = 32;

  struct CompiledInput {
    double min, max;
    std::vector<Term> terms;
  };
  struct Sums {
    double weighted = 0.0, weight = 0.0;
  };
  Sums dense_sums(const double* inputs) const;
  Sums rule_sums(const double* inputs) const;
  Sums sums(const double* inputs) const {
    if (dense_) [[likely]]
      return dense_sums(inputs);
    return rule_sums(inputs);
  }
  // Each rule's strength at the clamped inputs.
  void strengths(const double* inputs, std::vector<double>& clamped, std::vector<double>& w) const;
  // Mamdani: false when no rule fires (a NaN strength makes the whole aggregate NaN).
  bool aggregate_into(const double* inputs, std::vector<double>& aggregate) const;
  double mamdani(const double* inputs) const;
  double evaluate_other(const double* inputs) const;
  double defuzzify(const std::vector<double>& aggregate) const;

  // The members of the dense weighted-average path first, as they were before the others.
  std::vector<CompiledInput> inputs_;
  AndOperator and_operator_;
  double default_value_;
  double average_min_, average_max_;  // the weighted average's bounds: the range for constants
  // Dense form, when every combination of input terms has exactly one AND rule with a constant
  // consequent: the consequent of combination (t_0, ..., t_n) is dense_table_[sum t_i * stride_i].
  bool dense_ = false;
  bool weighted_average_;  // Sugeno with the weighted average: evaluate()'s fast path
  std::vector<double> dense_table_;
  std::array<int, kMaxInputs> stride_{};
  OrOperator or_operator_;
  OutputKind kind_;
  Inference inference_;
  double output_min_, output_max_;
  // General form: one entry per rule.
  struct CompiledRule {
    std::vector<int> antecedent;
    Connective connective;
    int consequent;  // index into the output's terms
    double constant;  // constant: z; linear: the intercept c_0
  };
  std::vector<CompiledRule> rules_;
  std::vector<std::vector<double>> coefficients_;  // linear: per output term, per input
  // Mamdani: the output samples, and each output set's membership at them (term-major).
  std::vector<double> samples_;
  std::vector<double> set_samples_;
};

}  // namespace flcgen
