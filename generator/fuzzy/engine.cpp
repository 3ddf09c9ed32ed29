#include "fuzzy/engine.hpp"

#include <algorithm>

#include "fuzzy/membership.hpp"

namespace flcgen {
namespace {

// The min AND must let a NaN degree through: std::min(w, NaN) is w, which would turn a NaN input
// into a finite output (the product AND propagates NaN by itself).
double nan_min(double w, double mu) { return mu != mu ? mu : std::min(w, mu); }

}  // namespace

Engine::Engine(const Spec& spec) : and_operator_(spec.inference.and_operator), default_value_(spec.output.default_value) {
  for (const InputVariable& input : spec.inputs) inputs_.push_back({input.min, input.max, input.terms});
  for (const Rule& rule : spec.rules) rules_.push_back({rule.antecedent, spec.output.terms[rule.consequent].value});

  bool fits = inputs_.size() <= kMaxInputs;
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
    dense_table_[index] = rule.consequent;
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

Engine::Sums Engine::rule_sums(const double* x) const {
  std::vector<std::vector<double>> degree(inputs_.size());
  for (size_t i = 0; i < inputs_.size(); ++i) {
    const double xi = std::clamp(x[i], inputs_[i].min, inputs_[i].max);
    for (const Term& term : inputs_[i].terms) degree[i].push_back(membership(term, xi));
  }
  Sums sums;
  for (const CompiledRule& rule : rules_) {
    double w = 1.0;
    for (size_t i = 0; i < inputs_.size(); ++i) {
      if (rule.antecedent[i] == Rule::kAnyTerm) continue;
      const double mu = degree[i][static_cast<size_t>(rule.antecedent[i])];
      w = and_operator_ == AndOperator::kProduct ? w * mu : nan_min(w, mu);
    }
    sums.weighted += w * rule.consequent;
    sums.weight += w;
  }
  return sums;
}

double Engine::evaluate(const double* inputs) const {
  const Sums s = sums(inputs);
  if (s.weight != s.weight) return s.weight;  // NaN input
  if (s.weight == 0.0) return default_value_;
  return s.weighted / s.weight;
}

double Engine::total_weight(const double* inputs) const { return sums(inputs).weight; }

}  // namespace flcgen
