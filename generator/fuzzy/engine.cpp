#include "fuzzy/engine.hpp"

#include <algorithm>
#include <cmath>

#include "fuzzy/membership.hpp"

namespace flcgen {
namespace {

// The min AND must let a NaN degree through: std::min(w, NaN) is w, which would turn a NaN input
// into a finite output (the product AND propagates NaN by itself). The max OR likewise.
double nan_min(double w, double mu) { return mu != mu ? mu : std::min(w, mu); }
double nan_max(double w, double mu) { return mu != mu ? mu : std::max(w, mu); }

}  // namespace

Engine::Engine(const Spec& spec)
    : and_operator_(spec.inference.and_operator),
      default_value_(spec.output.default_value),
      // Constants lie in the range, so their weighted average does too, but for the rounding of
      // the sums: 5 + 2 ulp at the paper's VBR limit. Linear consequents are not bounded by it.
      average_min_(spec.output.kind == OutputKind::kConstant ? spec.output.min : -HUGE_VAL),
      average_max_(spec.output.kind == OutputKind::kConstant ? spec.output.max : HUGE_VAL),
      weighted_average_(spec.output.kind != OutputKind::kMamdani &&
                        spec.inference.defuzzifier == Defuzzifier::kWeightedAverage),
      or_operator_(spec.inference.or_operator),
      kind_(spec.output.kind),
      inference_(spec.inference),
      output_min_(spec.output.min),
      output_max_(spec.output.max) {
  for (const InputVariable& input : spec.inputs) inputs_.push_back({input.min, input.max, input.terms});
  bool all_and = true;
  for (const Rule& rule : spec.rules) {
    rules_.push_back({rule.antecedent, rule.connective, rule.consequent, spec.output.terms[rule.consequent].value});
    all_and = all_and && rule.connective == Connective::kAnd;
  }
  if (kind_ == OutputKind::kLinear)
    for (const OutputTerm& term : spec.output.terms) coefficients_.push_back(term.coefficients);
  if (kind_ == OutputKind::kMamdani) {
    const int n = inference_.resolution;
    const double lo = output_min_, hi = output_max_;
    if (inference_.sampling == Inference::Sampling::kMidpoint) {
      const double dx = (hi - lo) / n;  // fuzzylite: minimum + (i + 0.5) * dx
      for (int i = 0; i < n; ++i) samples_.push_back(lo + (i + 0.5) * dx);
    } else {
      const double dx = (hi - lo) / (n - 1);  // MATLAB/Octave linspace(min, max, n)
      for (int i = 0; i < n; ++i) samples_.push_back(i + 1 == n ? hi : lo + i * dx);
    }
    for (const OutputTerm& term : spec.output.terms)
      for (double y : samples_) set_samples_.push_back(membership(term.set, y));
  }

  bool fits = inputs_.size() <= kMaxInputs && kind_ == OutputKind::kConstant && all_and;
  size_t combinations = 1;
  for (const CompiledInput& input : inputs_) {
    fits = fits && input.terms.size() <= kMaxTerms;
    combinations *= input.terms.size();
  }
  if (!fits || combinations != rules_.size()) return;
  int stride = 1;
  for (int i = input_count() - 1; i >= 0; --i) {
    stride_[i] = stride;
    stride *= static_cast<int>(inputs_[i].terms.size());
  }
  std::vector<int> seen(combinations, 0);
  dense_table_.assign(combinations, 0.0);
  for (const CompiledRule& rule : rules_) {
    size_t index = 0;
    for (int i = 0; i < input_count(); ++i) {
      if (rule.antecedent[i] == Rule::kAnyTerm) return;
      index += static_cast<size_t>(rule.antecedent[i] * stride_[i]);
    }
    if (seen[index]++) return;
    dense_table_[index] = rule.constant;
  }
  dense_ = true;
}

// Enumerates only the combinations of terms that are active (membership > 0) on every input.
// On a partition at most two terms per input are active, so the paper's controller visits at
// most 4 of its 45 rules.
Engine::Sums Engine::dense_sums(const double* x) const {
  const int n = input_count();
  std::array<std::array<double, kMaxTerms>, kMaxInputs> degree;
  std::array<std::array<int, kMaxTerms>, kMaxInputs> offset;
  std::array<int, kMaxInputs> active{};
  for (int i = 0; i < n; ++i) {
    const CompiledInput& input = inputs_[i];
    const double xi = std::clamp(x[i], input.min, input.max);
    int count = 0;
    for (size_t t = 0; t < input.terms.size(); ++t) {
      const double mu = membership(input.terms[t], xi);
      if (mu > 0.0 || mu != mu) {
        degree[i][count] = mu;
        offset[i][count] = static_cast<int>(t) * stride_[i];
        ++count;
      }
    }
    if (count == 0) return {};
    active[i] = count;
  }
  Sums sums;
  std::array<int, kMaxInputs> pick{};
  for (;;) {
    double w = degree[0][pick[0]];
    int index = offset[0][pick[0]];
    for (int i = 1; i < n; ++i) {
      const double mu = degree[i][pick[i]];
      w = and_operator_ == AndOperator::kProduct ? w * mu : nan_min(w, mu);
      index += offset[i][pick[i]];
    }
    sums.weighted += w * dense_table_[static_cast<size_t>(index)];
    sums.weight += w;
    int i = n - 1;
    while (i >= 0 && ++pick[i] == active[i]) pick[i--] = 0;
    if (i < 0) break;
  }
  return sums;
}

void Engine::strengths(const double* x, std::vector<double>& clamped, std::vector<double>& w) const {
  std::vector<std::vector<double>> degree(inputs_.size());
  clamped.resize(inputs_.size());
  for (size_t i = 0; i < inputs_.size(); ++i) {
    clamped[i] = std::clamp(x[i], inputs_[i].min, inputs_[i].max);
    for (const Term& term : inputs_[i].terms) degree[i].push_back(membership(term, clamped[i]));
  }
  w.clear();
  for (const CompiledRule& rule : rules_) {
    const bool conjunction = rule.connective == Connective::kAnd;
    double s = conjunction ? 1.0 : 0.0;
    for (size_t i = 0; i < inputs_.size(); ++i) {
      if (rule.antecedent[i] == Rule::kAnyTerm) continue;
      const double mu = degree[i][static_cast<size_t>(rule.antecedent[i])];
      if (conjunction)
        s = and_operator_ == AndOperator::kProduct ? s * mu : nan_min(s, mu);
      else
        s = or_operator_ == OrOperator::kMax ? nan_max(s, mu) : s + mu - s * mu;
    }
    w.push_back(s);
  }
}

Engine::Sums Engine::rule_sums(const double* x) const {
  std::vector<double> clamped, w;
  strengths(x, clamped, w);
  Sums sums;
  for (size_t r = 0; r < rules_.size(); ++r) {
    const CompiledRule& rule = rules_[r];
    double z = rule.constant;
    if (kind_ == OutputKind::kLinear) {
      // fuzzylite's fl::Linear order: the input terms first, then the intercept.
      const std::vector<double>& c = coefficients_[static_cast<size_t>(rule.consequent)];
      z = 0.0;
      for (size_t i = 0; i < clamped.size(); ++i) z += c[i] * clamped[i];
      z += rule.constant;
    }
    sums.weighted += w[r] * z;
    sums.weight += w[r];
  }
  return sums;
}

bool Engine::aggregate_into(const double* x, std::vector<double>& aggregate) const {
  std::vector<double> clamped, w;
  strengths(x, clamped, w);
  const size_t n = samples_.size();
  aggregate.assign(n, 0.0);
  bool fired = false;
  for (size_t r = 0; r < rules_.size(); ++r) {
    const double s = w[r];
    if (s != s) {
      aggregate.assign(n, s);
      return true;
    }
    if (!(s > 0.0)) continue;  // as fuzzylite: a rule fires when its strength is above 0
    fired = true;
    const double* mu = &set_samples_[static_cast<size_t>(rules_[r].consequent) * n];
    const bool cut = inference_.implication == Implication::kMin;
    if (inference_.aggregation == Aggregation::kMax) {
      for (size_t j = 0; j < n; ++j) aggregate[j] = std::max(aggregate[j], cut ? std::min(mu[j], s) : mu[j] * s);
    } else {
      for (size_t j = 0; j < n; ++j) aggregate[j] += cut ? std::min(mu[j], s) : mu[j] * s;
    }
  }
  return fired;
}

std::vector<double> Engine::aggregate(const double* inputs) const {
  std::vector<double> out;
  if (kind_ == OutputKind::kMamdani) aggregate_into(inputs, out);
  return out;
}

// fuzzylite 6's algorithms (fl/defuzzifier/*.cpp), on samples_ instead of its midpoints, with
// exact comparisons where fuzzylite compares within fl::fuzzylite::macheps().
double Engine::defuzzify(const std::vector<double>& y) const {
  const std::vector<double>& x = samples_;
  const int n = static_cast<int>(x.size());
  switch (inference_.defuzzifier) {
    case Defuzzifier::kCentroid: {
      double moment = 0.0, area = 0.0;
      for (int i = 0; i < n; ++i) {
        moment += y[i] * x[i];
        area += y[i];
      }
      return moment / area;
    }
    case Defuzzifier::kBisector: {
      // Adds samples from whichever end has the smaller area so far, then interpolates between
      // the last sample taken from each end, weighted by the opposite area.
      int left = 0, right = 0;
      double left_area = 0.0, right_area = 0.0, x_left = output_min_, x_right = output_max_;
      for (int counter = n; counter-- > 0;) {
        if (left_area <= right_area) {
          x_left = x[left];
          left_area += y[left++];
        } else {
          x_right = x[n - 1 - right];
          right_area += y[n - 1 - right++];
        }
      }
      return (left_area * x_right + right_area * x_left) / (left_area + right_area);
    }
    case Defuzzifier::kMeanOfMaximum: {
      // The middle of the first run of samples at the maximum.
      double y_max = -1.0, x_smallest = output_min_, x_largest = output_max_;
      bool same_plateau = false;
      for (int i = 0; i < n; ++i) {
        if (y[i] > y_max) {
          y_max = y[i];
          x_smallest = x_largest = x[i];
          same_plateau = true;
        } else if (y[i] == y_max && same_plateau) {
          x_largest = x[i];
        } else if (y[i] < y_max) {
          same_plateau = false;
        }
      }
      return (x_largest + x_smallest) / 2.0;
    }
    case Defuzzifier::kSmallestOfMaximum: {
      double y_max = -1.0, x_smallest = output_min_;
      for (int i = 0; i < n; ++i)
        if (y[i] > y_max) {
          y_max = y[i];
          x_smallest = x[i];
        }
      return x_smallest;
    }
    case Defuzzifier::kLargestOfMaximum: {
      double y_max = -1.0, x_largest = output_max_;
      for (int i = 0; i < n; ++i)
        if (y[i] >= y_max) {
          y_max = y[i];
          x_largest = x[i];
        }
      return x_largest;
    }
    case Defuzzifier::kWeightedAverage:
    case Defuzzifier::kWeightedSum: break;
  }
  return default_value_;
}

double Engine::mamdani(const double* inputs) const {
  std::vector<double> aggregate;
  if (!aggregate_into(inputs, aggregate)) return default_value_;
  double area = 0.0;
  for (double a : aggregate) area += a;
  if (area != area) return area;  // NaN input
  if (area == 0.0) return default_value_;  // fired, but the cut sets are 0 at every sample
  return defuzzify(aggregate);
}

// Mamdani and the weighted sum, out of line so that the weighted average's path stays as short
// as it was (bench/engine_bench.cpp).
[[gnu::noinline]] double Engine::evaluate_other(const double* inputs) const {
  if (kind_ == OutputKind::kMamdani) return mamdani(inputs);
  const Sums s = sums(inputs);
  if (s.weight != s.weight) return s.weight;  // NaN input
  if (s.weight == 0.0) return default_value_;
  return s.weighted;  // weighted_sum
}

double Engine::evaluate(const double* inputs) const {
  if (!weighted_average_) [[unlikely]]
    return evaluate_other(inputs);
  const Sums s = sums(inputs);
  if (s.weight != s.weight) return s.weight;  // NaN input
  if (s.weight == 0.0) return default_value_;
  return std::clamp(s.weighted / s.weight, average_min_, average_max_);
}

double Engine::total_weight(const double* inputs) const {
  if (kind_ != OutputKind::kMamdani) return sums(inputs).weight;
  std::vector<double> clamped, w;
  strengths(inputs, clamped, w);
  double total = 0.0;
  for (double s : w) total += s;
  return total;
}

}  // namespace flcgen
