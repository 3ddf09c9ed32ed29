#include "fuzzy/engine.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include "fuzzy/formula.hpp"
#include "fuzzy/membership.hpp"

namespace flcgen {
namespace {

double nan_min(double w, double mu) { return mu != mu ? mu : std::min(w, mu); }

bool is_plain_and(const Rule& rule, size_t input_count) {
  if (rule.weight != 1.0 || !rule.enabled || rule.conclusions.size() != 1) return false;
  const Conclusion& c = rule.conclusions[0];
  if (!c.hedges.empty() || c.complement || c.output != 0) return false;
  const std::optional<FlatAntecedent> flat = flat_antecedent(rule, input_count);
  if (!flat || flat->connective != FlatAntecedent::Connective::kAnd) return false;
  for (size_t i = 0; i < input_count; ++i)
    if (flat->terms[i] == Rule::kAnyTerm || flat->negated[i]) return false;
  return true;
}

}  // namespace

struct Engine::Compiled {
  Tolerance tol;
  Semantics semantics = Semantics::kFuzzylite;
  struct Output {
    OutputVariable variable;
    std::vector<double> samples;      // Mamdani
    std::vector<double> set_samples;  // Mamdani: each term's set at the samples, term-major
  };
  std::vector<Output> outputs;
  std::vector<RuleBlock> blocks;
  std::vector<std::pair<size_t, size_t>> block_rules;  // [first, last) per block
  std::vector<Rule> rules;
  bool has_formulas = false;
  bool any_lock_previous = false;
};

struct Engine::Pass {
  std::vector<double> values;             // the inputs after their range locks
  std::vector<std::vector<double>> degree;  // [input][term]
  std::vector<double> variables;          // a formula's values: x, the inputs, the outputs
  std::vector<double> rule_degree;
  std::vector<double> stack;
  struct Output {
    std::vector<std::pair<int, double>> activated;  // Sugeno, Tsukamoto: (term, degree) in firing order
    std::vector<double> aggregate;                  // Mamdani
    std::vector<double> term_degree;                // each term's accumulated degree (chained rules)
    bool fired = false;
  };
  std::vector<Output> outputs;
};

Engine::Engine(const Spec& spec) : outputs_(spec.outputs) {
  auto compiled = std::make_unique<Compiled>();
  compiled->tol = Tolerance{spec.semantics == Semantics::kFuzzylite ? spec.tolerance : 0.0,
                            spec.semantics == Semantics::kMatlab};
  compiled->semantics = spec.semantics;
  compiled->blocks = spec.blocks;
  compiled->rules = spec.rules;
  for (const InputVariable& input : spec.inputs) {
    inputs_.push_back({input.min, input.max, input.lock_range, input.enabled, input.terms});
    for (const Term& term : input.terms) compiled->has_formulas |= term.shape == Shape::kFunction;
  }
  size_t first = 0;
  for (size_t b = 0; b < spec.blocks.size(); ++b) {
    size_t last = first;
    while (last < spec.rules.size() && spec.rules[last].block == static_cast<int>(b)) ++last;
    compiled->block_rules.push_back({first, last});
    first = last;
  }
  for (const OutputVariable& output : spec.outputs) {
    Compiled::Output out;
    out.variable = output;
    compiled->any_lock_previous |= output.lock_previous;
    for (const OutputTerm& term : output.terms)
      compiled->has_formulas |= term.form == OutputTerm::Form::kFunction || term.set.shape == Shape::kFunction;
    if (output.kind == OutputKind::kMamdani) {
      const int n = output.resolution;
      const double lo = output.min, hi = output.max;
      if (output.sampling == Sampling::kMidpoint) {
        const double dx = (hi - lo) / n;  // fuzzylite: minimum + (i + 0.5) * dx
        for (int i = 0; i < n; ++i) out.samples.push_back(lo + (i + 0.5) * dx);
      } else {
        const double dx = (hi - lo) / (n - 1);  // MATLAB linspace(min, max, n)
        for (int i = 0; i < n; ++i) out.samples.push_back(i + 1 == n ? hi : lo + i * dx);
      }
      for (const OutputTerm& term : output.terms)
        for (double y : out.samples) out.set_samples.push_back(membership(term.set, y, compiled->tol));
    }
    compiled->outputs.push_back(std::move(out));
  }

  // The dense form: the paper's kind of controller, evaluated by visiting only active cells.
  if (spec.outputs.size() == 1 && spec.blocks.size() == 1) {
    const OutputVariable& output = spec.outputs[0];
    const RuleBlock& block = spec.blocks[0];
    default_value_ = output.default_value;
    weighted_average_ = output.defuzzifier == Defuzzifier::kWeightedAverage;
    and_is_product_ = block.conjunction == TNorm::kProduct;
    bool fits = inputs_.size() <= kMaxInputs && output.is_constant_sugeno() && !compiled->has_formulas &&
                compiled->tol.eps == 0.0 && block.enabled && block.activation.kind == Activation::Kind::kGeneral &&
                (block.conjunction == TNorm::kProduct || block.conjunction == TNorm::kMinimum) &&
                !output.lock_previous && !output.lock_range && output.enabled;
    size_t combinations = 1;
    for (const CompiledInput& input : inputs_) {
      fits = fits && input.terms.size() <= kMaxTerms && input.lock_range && input.enabled;
      combinations *= input.terms.size();
    }
    for (const Rule& rule : spec.rules) fits = fits && is_plain_and(rule, inputs_.size());
    if (fits && combinations == spec.rules.size()) {
      int stride = 1;
      for (int i = input_count() - 1; i >= 0; --i) {
        stride_[static_cast<size_t>(i)] = stride;
        stride *= static_cast<int>(inputs_[static_cast<size_t>(i)].terms.size());
      }
      std::vector<int> seen(combinations, 0);
      dense_table_.assign(combinations, 0.0);
      bool unique = true;
      for (const Rule& rule : spec.rules) {
        const FlatAntecedent flat = *flat_antecedent(rule, inputs_.size());
        size_t index = 0;
        for (int i = 0; i < input_count(); ++i)
          index += static_cast<size_t>(flat.terms[static_cast<size_t>(i)] * stride_[static_cast<size_t>(i)]);
        if (seen[index]++) unique = false;
        dense_table_[index] = output.terms[static_cast<size_t>(rule.conclusions[0].term)].value;
      }
      dense_ = unique;
      if (dense_) {
        average_min_ = *std::min_element(dense_table_.begin(), dense_table_.end());
        average_max_ = *std::max_element(dense_table_.begin(), dense_table_.end());
      }
    }
  }
  compiled_ = std::move(compiled);
}

Engine::~Engine() = default;

Engine::Engine(const Engine& other)
    : inputs_(other.inputs_),
      and_is_product_(other.and_is_product_),
      default_value_(other.default_value_),
      dense_(other.dense_),
      weighted_average_(other.weighted_average_),
      dense_table_(other.dense_table_),
      stride_(other.stride_),
      average_min_(other.average_min_),
      average_max_(other.average_max_),
      outputs_(other.outputs_),
      compiled_(std::make_unique<Compiled>(*other.compiled_)) {}

EngineState Engine::initial_state() const {
  EngineState state;
  state.value.assign(outputs_.size(), std::nan(""));
  state.previous = state.value;
  return state;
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
    const CompiledInput& input = inputs_[static_cast<size_t>(i)];
    const double xi = std::clamp(x[i], input.min, input.max);
    int count = 0;
    for (size_t t = 0; t < input.terms.size(); ++t) {
      const double mu = membership(input.terms[t], xi);
      if (mu > 0.0 || mu != mu) {
        degree[static_cast<size_t>(i)][static_cast<size_t>(count)] = mu;
        offset[static_cast<size_t>(i)][static_cast<size_t>(count)] = static_cast<int>(t) * stride_[static_cast<size_t>(i)];
        ++count;
      }
    }
    if (count == 0) return {};
    active[static_cast<size_t>(i)] = count;
  }
  Sums sums;
  std::array<int, kMaxInputs> pick{};
  for (;;) {
    double w = degree[0][static_cast<size_t>(pick[0])];
    int index = offset[0][static_cast<size_t>(pick[0])];
    for (int i = 1; i < n; ++i) {
      const double mu = degree[static_cast<size_t>(i)][static_cast<size_t>(pick[static_cast<size_t>(i)])];
      w = and_is_product_ ? w * mu : nan_min(w, mu);
      index += offset[static_cast<size_t>(i)][static_cast<size_t>(pick[static_cast<size_t>(i)])];
    }
    sums.weighted += w * dense_table_[static_cast<size_t>(index)];
    sums.weight += w;
    int i = n - 1;
    while (i >= 0 && ++pick[static_cast<size_t>(i)] == active[static_cast<size_t>(i)]) pick[static_cast<size_t>(i--)] = 0;
    if (i < 0) break;
  }
  return sums;
}

namespace {

// Mamdani defuzzifiers on the aggregate y at the samples x.
double defuzzify_fuzzylite(Defuzzifier method, const std::vector<double>& x, const std::vector<double>& y,
                           const OutputVariable& output, const Tolerance& tol) {
  const int n = static_cast<int>(x.size());
  switch (method) {
    case Defuzzifier::kCentroid: {
      double moment = 0.0, area = 0.0;
      for (int i = 0; i < n; ++i) {
        moment += y[static_cast<size_t>(i)] * x[static_cast<size_t>(i)];
        area += y[static_cast<size_t>(i)];
      }
      // A mean of the samples, which the rounded sums leave by an ulp: clamped to them.
      return area > 0.0 ? std::clamp(moment / area, x.front(), x.back()) : moment / area;
    }
    case Defuzzifier::kBisector: {
      // Adds samples from whichever end has the smaller area so far, then interpolates between
      // the last sample taken from each end, weighted by the opposite area. fuzzylite places the
      // right end's samples at max - (k + 0.5) dx.
      const bool midpoints = output.sampling == Sampling::kMidpoint;
      const double dx = (output.max - output.min) / n;
      int left = 0, right = 0;
      double left_area = 0.0, right_area = 0.0, x_left = output.min, x_right = output.max;
      for (int counter = n; counter-- > 0;) {
        if (tol.le(left_area, right_area)) {
          x_left = x[static_cast<size_t>(left)];
          left_area += y[static_cast<size_t>(left++)];
        } else {
          x_right = midpoints ? output.max - (right + 0.5) * dx : x[static_cast<size_t>(n - 1 - right)];
          right_area += y[static_cast<size_t>(n - 1 - right++)];
        }
      }
      const double bisector = (left_area * x_right + right_area * x_left) / (left_area + right_area);
      // Between two samples of the range, which the rounding leaves by an ulp: clamped to it.
      return bisector == bisector ? std::clamp(bisector, output.min, output.max) : bisector;
    }
    case Defuzzifier::kMeanOfMaximum: {
      // The middle of the first run of samples at the maximum.
      double y_max = -1.0, x_smallest = output.min, x_largest = output.max;
      bool same_plateau = false;
      for (int i = 0; i < n; ++i) {
        const double yi = y[static_cast<size_t>(i)], xi = x[static_cast<size_t>(i)];
        if (tol.gt(yi, y_max)) {
          y_max = yi;
          x_smallest = x_largest = xi;
          same_plateau = true;
        } else if (same_plateau && tol.eq(yi, y_max)) {
          x_largest = xi;
        } else if (tol.lt(yi, y_max)) {
          same_plateau = false;
        }
      }
      return 0.5 * (x_largest + x_smallest);
    }
    case Defuzzifier::kSmallestOfMaximum: {
      double y_max = -1.0, x_smallest = output.min;
      for (int i = 0; i < n; ++i)
        if (tol.gt(y[static_cast<size_t>(i)], y_max)) {
          y_max = y[static_cast<size_t>(i)];
          x_smallest = x[static_cast<size_t>(i)];
        }
      return x_smallest;
    }
    case Defuzzifier::kLargestOfMaximum: {
      double y_max = -1.0, x_largest = output.max;
      for (int i = 0; i < n; ++i)
        if (tol.ge(y[static_cast<size_t>(i)], y_max)) {
          y_max = y[static_cast<size_t>(i)];
          x_largest = x[static_cast<size_t>(i)];
        }
      return x_largest;
    }
    case Defuzzifier::kWeightedAverage:
    case Defuzzifier::kWeightedSum: break;
  }
  return std::nan("");
}

// MATLAB's defuzz: centroid sum(y x) / sum(y); bisector the first sample where the running area
// reaches half the total; mean of maximum the mean of every maximal sample; smallest and largest
// of maximum the maximal sample of least and of greatest magnitude (the first one on a tie).
double defuzzify_matlab(Defuzzifier method, const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  double y_max = y[0];
  for (double v : y) y_max = std::max(y_max, v);
  switch (method) {
    case Defuzzifier::kCentroid: {
      double moment = 0.0, area = 0.0;
      for (size_t i = 0; i < n; ++i) {
        moment += y[i] * x[i];
        area += y[i];
      }
      return area > 0.0 ? std::clamp(moment / area, x.front(), x.back()) : moment / area;
    }
    case Defuzzifier::kBisector: {
      double total = 0.0;
      for (double v : y) total += v;
      double running = 0.0;
      for (size_t i = 0; i < n; ++i) {
        running += y[i];
        if (running >= total / 2.0) return x[i];
      }
      return x[n - 1];
    }
    case Defuzzifier::kMeanOfMaximum: {
      double sum = 0.0;
      int count = 0;
      for (size_t i = 0; i < n; ++i)
        if (y[i] == y_max) {
          sum += x[i];
          ++count;
        }
      return sum / count;
    }
    case Defuzzifier::kSmallestOfMaximum:
    case Defuzzifier::kLargestOfMaximum: {
      const bool smallest = method == Defuzzifier::kSmallestOfMaximum;
      double best = std::nan("");
      for (size_t i = 0; i < n; ++i) {
        if (y[i] != y_max) continue;
        if (best != best || (smallest ? std::abs(x[i]) < std::abs(best) : std::abs(x[i]) > std::abs(best))) best = x[i];
      }
      return best;
    }
    case Defuzzifier::kWeightedAverage:
    case Defuzzifier::kWeightedSum: break;
  }
  return std::nan("");
}

}  // namespace

void Engine::run(const double* x, double* result, EngineState* state, Pass& pass) const {
  const Compiled& c = *compiled_;
  const Tolerance& tol = c.tol;
  const size_t n_in = inputs_.size(), n_out = c.outputs.size();
  for (size_t i = 0; i < n_in; ++i)
    if (x[i] != x[i]) {
      for (size_t o = 0; o < n_out; ++o) result[o] = x[i];
      if (state)
        for (size_t o = 0; o < n_out; ++o) state->value[o] = x[i];
      return;
    }

  pass.values.resize(n_in);
  pass.variables.resize(1 + n_in + n_out);
  for (size_t i = 0; i < n_in; ++i) {
    const CompiledInput& input = inputs_[i];
    pass.values[i] = input.lock_range ? std::clamp(x[i], input.min, input.max) : x[i];
    pass.variables[1 + i] = pass.values[i];
  }
  for (size_t o = 0; o < n_out; ++o) pass.variables[1 + n_in + o] = state ? state->value[o] : std::nan("");
  pass.degree.resize(n_in);
  for (size_t i = 0; i < n_in; ++i) {
    const CompiledInput& input = inputs_[i];
    pass.degree[i].resize(input.terms.size());
    for (size_t t = 0; t < input.terms.size(); ++t)
      pass.degree[i][t] = membership(input.terms[t], pass.values[i], tol, pass.variables.data());
  }
  pass.outputs.resize(n_out);
  for (size_t o = 0; o < n_out; ++o) {
    Pass::Output& out = pass.outputs[o];
    out.activated.clear();
    out.aggregate.assign(c.outputs[o].samples.size(), 0.0);
    out.term_degree.assign(c.outputs[o].variable.terms.size(), 0.0);
    out.fired = false;
  }

  const auto proposition_degree = [&](const Proposition& p) {
    if (p.on_output) {
      if (!c.outputs[static_cast<size_t>(p.variable)].variable.enabled) return 0.0;
      return hedged_degree(p.hedges, [&] { return pass.outputs[static_cast<size_t>(p.variable)].term_degree[static_cast<size_t>(p.term)]; }, tol, c.semantics);
    }
    if (!inputs_[static_cast<size_t>(p.variable)].enabled) return 0.0;
    return hedged_degree(p.hedges, [&] { return pass.degree[static_cast<size_t>(p.variable)][static_cast<size_t>(p.term)]; }, tol, c.semantics);
  };
  const auto activation_degree = [&](const Rule& rule, const RuleBlock& block) {
    pass.stack.clear();
    if (rule.antecedent.steps.empty()) return 0.0;
    for (const Antecedent::Step& step : rule.antecedent.steps) {
      if (step.kind == Antecedent::Step::Kind::kProposition) {
        pass.stack.push_back(proposition_degree(rule.antecedent.propositions[static_cast<size_t>(step.proposition)]));
        continue;
      }
      const double right = pass.stack.back();
      pass.stack.pop_back();
      double& left = pass.stack.back();
      left = step.kind == Antecedent::Step::Kind::kAnd ? apply_tnorm(block.conjunction, left, right, tol)
                                                        : apply_snorm(block.disjunction, left, right, tol);
    }
    return rule.weight * pass.stack.back();
  };
  // fuzzylite's Rule::trigger: an enabled rule whose degree exceeds 0 adds its conclusions. MATLAB
  // weighs every rule by its degree, a negative one too (a dsigmf below 0).
  const bool matlab = c.semantics == Semantics::kMatlab;
  // A conclusion's hedges: fuzzylite modifies the activation degree with them, from one conclusion
  // to the next (Consequent::modify hedges the same variable each time round). The Octave toolkit
  // (MATLAB has no hedges) raises a Sugeno rule's degree to 1/power and a Mamdani set to the power.
  const auto trigger = [&](const Rule& rule, const RuleBlock& block, double degree) {
    if (!rule.enabled || !(matlab ? degree != 0.0 : tol.gt(degree, 0.0))) return;
    const double rule_degree = degree;
    for (const Conclusion& conclusion : rule.conclusions) {
      const Compiled::Output& output = c.outputs[static_cast<size_t>(conclusion.output)];
      if (!output.variable.enabled) continue;
      const bool shape_hedges = matlab && output.variable.kind == OutputKind::kMamdani && !conclusion.hedges.empty();
      if (!matlab) {
        for (size_t k = conclusion.hedges.size(); k-- > 0;) degree = apply_hedge(conclusion.hedges[k], degree, tol);
      } else {
        degree = rule_degree;
        if (!shape_hedges)
          for (size_t k = conclusion.hedges.size(); k-- > 0;) {
            const Hedge hedge = conclusion.hedges[k];
            degree = hedge == Hedge::kNot ? 1.0 - degree
                   : hedge == Hedge::kAny ? 1.0
                                          : std::pow(degree, 1.0 / matlab_hedge_power(hedge));
          }
      }
      Pass::Output& out = pass.outputs[static_cast<size_t>(conclusion.output)];
      out.fired = true;
      double& accumulated = out.term_degree[static_cast<size_t>(conclusion.term)];
      accumulated = output.variable.aggregation ? apply_snorm(*output.variable.aggregation, accumulated, degree, tol)
                                                : accumulated + degree;
      if (output.variable.kind != OutputKind::kMamdani) {
        out.activated.push_back({conclusion.term, degree});
        continue;
      }
      const size_t samples = output.samples.size();
      const double* mu = &output.set_samples[static_cast<size_t>(conclusion.term) * samples];
      const SNorm aggregation = output.variable.aggregation.value_or(SNorm::kUnboundedSum);
      for (size_t j = 0; j < samples; ++j) {
        double set = mu[j];
        if (shape_hedges)
          for (size_t k = conclusion.hedges.size(); k-- > 0;) set = apply_hedge(conclusion.hedges[k], set, tol, Semantics::kMatlab);
        if (conclusion.complement) set = 1.0 - set;
        out.aggregate[j] = apply_snorm(aggregation, out.aggregate[j], apply_tnorm(block.implication, set, degree, tol), tol);
      }
    }
  };

  for (size_t b = 0; b < c.blocks.size(); ++b) {
    const RuleBlock& block = c.blocks[b];
    if (!block.enabled) continue;
    const auto [first, last] = c.block_rules[b];
    const Activation& activation = block.activation;
    switch (activation.kind) {
      case Activation::Kind::kGeneral:
        for (size_t r = first; r < last; ++r) trigger(c.rules[r], block, activation_degree(c.rules[r], block));
        break;
      case Activation::Kind::kFirst:
      case Activation::Kind::kLast: {
        int activated = 0;
        const bool forward = activation.kind == Activation::Kind::kFirst;
        for (size_t k = 0; k < last - first; ++k) {
          const Rule& rule = c.rules[forward ? first + k : last - 1 - k];
          const double degree = activation_degree(rule, block);
          if (activated < activation.count && tol.gt(degree, 0.0) && tol.ge(degree, activation.threshold)) {
            trigger(rule, block, degree);
            ++activated;
          }
        }
        break;
      }
      case Activation::Kind::kHighest:
      case Activation::Kind::kLowest: {
        pass.rule_degree.assign(last - first, 0.0);
        const bool highest = activation.kind == Activation::Kind::kHighest;
        const auto order = [&](size_t a, size_t b2) {
          return highest ? pass.rule_degree[a] < pass.rule_degree[b2] : pass.rule_degree[a] > pass.rule_degree[b2];
        };
        std::priority_queue<size_t, std::vector<size_t>, decltype(order)> queue(order);
        for (size_t k = 0; k < last - first; ++k) {
          pass.rule_degree[k] = activation_degree(c.rules[first + k], block);
          if (tol.gt(pass.rule_degree[k], 0.0)) queue.push(k);
        }
        int activated = 0;
        while (!queue.empty() && activated++ < activation.count) {
          const size_t k = queue.top();
          trigger(c.rules[first + k], block, pass.rule_degree[k]);
          queue.pop();
        }
        break;
      }
      case Activation::Kind::kProportional: {
        pass.rule_degree.assign(last - first, 0.0);
        double sum = 0.0;
        for (size_t k = 0; k < last - first; ++k) {
          pass.rule_degree[k] = activation_degree(c.rules[first + k], block);
          sum += pass.rule_degree[k];
        }
        for (size_t k = 0; k < last - first; ++k) trigger(c.rules[first + k], block, pass.rule_degree[k] / sum);
        break;
      }
      case Activation::Kind::kThreshold:
        for (size_t r = first; r < last; ++r) {
          const double degree = activation_degree(c.rules[r], block);
          const double v = activation.threshold;
          bool fire = false;
          switch (activation.comparison) {
            case Activation::Comparison::kLess: fire = tol.lt(degree, v); break;
            case Activation::Comparison::kLessOrEqual: fire = tol.le(degree, v); break;
            case Activation::Comparison::kEqual: fire = tol.eq(degree, v); break;
            case Activation::Comparison::kNotEqual: fire = !tol.eq(degree, v); break;
            case Activation::Comparison::kGreaterOrEqual: fire = tol.ge(degree, v); break;
            case Activation::Comparison::kGreater: fire = tol.gt(degree, v); break;
          }
          if (fire) trigger(c.rules[r], block, degree);
        }
        break;
    }
  }

  for (size_t o = 0; o < n_out; ++o) {
    const Compiled::Output& output = c.outputs[o];
    const OutputVariable& v = output.variable;
    Pass::Output& out = pass.outputs[o];
    double previous = state ? state->previous[o] : std::nan("");
    const double latest = state ? state->value[o] : std::nan("");
    if (!v.enabled) {
      result[o] = latest;
      continue;
    }
    if (std::isfinite(latest)) previous = latest;
    double value = std::nan("");
    bool valid = out.fired;
    if (valid && v.kind == OutputKind::kMamdani) {
      double area = 0.0;
      for (double a : out.aggregate) area += a;
      // Rules fired but the aggregate is 0 at every sample: MATLAB answers the middle of the
      // range; fuzzylite defuzzifies the empty set as it is (NaN for centroid and bisector).
      if (c.semantics == Semantics::kMatlab)
        value = area == 0.0 ? 0.5 * (v.min + v.max) : defuzzify_matlab(v.defuzzifier, output.samples, out.aggregate);
      else
        value = defuzzify_fuzzylite(v.defuzzifier, output.samples, out.aggregate, v, tol);
    } else if (valid) {
      double sum = 0.0, weights = 0.0;
      // A weighted average of non-negative weights lies in the hull of its values, which the
      // rounded sums leave by an ulp or two (-5 - 1 ulp on the paper's table): clamped to it.
      double z_min = HUGE_VAL, z_max = -HUGE_VAL;
      bool convex = true;
      for (const auto& [term_index, w] : out.activated) {
        const OutputTerm& term = v.terms[static_cast<size_t>(term_index)];
        double z = 0.0;
        if (v.kind == OutputKind::kTsukamoto) {
          z = tsukamoto(term.set, w, v.min, v.max, tol);
        } else if (term.form == OutputTerm::Form::kConstant) {
          z = term.value;
        } else if (term.form == OutputTerm::Form::kLinear) {
          // fuzzylite's fl::Linear order: the input terms first, then the intercept.
          for (size_t i = 0; i < n_in; ++i) z += term.coefficients[i] * pass.values[i];
          z += term.value;
        } else {
          pass.variables[0] = w;  // fuzzylite evaluates a Function consequent at the rule's degree
          z = term.function.compiled ? term.function.compiled->evaluate(pass.variables.data()) : std::nan("");
        }
        sum += w * z;
        weights += w;
        z_min = std::min(z_min, z);
        z_max = std::max(z_max, z);
        convex = convex && w >= 0.0;
      }
      value = v.defuzzifier == Defuzzifier::kWeightedSum ? sum : sum / weights;
      if (v.defuzzifier == Defuzzifier::kWeightedAverage && convex && value == value)
        value = std::clamp(value, z_min, z_max);
    }
    if (!valid) value = v.lock_previous && previous == previous ? previous : v.default_value;
    if (v.lock_range) value = value > v.max ? v.max : (value < v.min ? v.min : value);
    result[o] = value;
    pass.variables[1 + n_in + o] = value;
    if (state) {
      state->previous[o] = previous;
      state->value[o] = value;
    }
  }
}

void Engine::evaluate(const double* inputs, double* outputs, EngineState* state) const {
  if (dense_ && !state) {
    outputs[0] = evaluate(inputs);
    return;
  }
  thread_local Pass pass;
  run(inputs, outputs, state, pass);
}

[[gnu::noinline]] double Engine::evaluate_general(const double* inputs) const {
  thread_local Pass pass;
  thread_local std::vector<double> outputs;
  outputs.resize(outputs_.size());
  run(inputs, outputs.data(), nullptr, pass);
  return outputs[0];
}

double Engine::evaluate(const double* inputs) const {
  if (!dense_) [[unlikely]]
    return evaluate_general(inputs);
  const Sums s = dense_sums(inputs);
  if (s.weight != s.weight) return s.weight;  // NaN input
  if (s.weight == 0.0) return default_value_;
  return weighted_average_ ? std::clamp(s.weighted / s.weight, average_min_, average_max_) : s.weighted;
}

bool Engine::fires(const double* inputs, int output) const {
  thread_local Pass pass;
  thread_local std::vector<double> outputs;
  outputs.resize(outputs_.size());
  run(inputs, outputs.data(), nullptr, pass);
  const Pass::Output& out = pass.outputs[static_cast<size_t>(output)];
  if (!out.fired) return false;
  if (outputs_[static_cast<size_t>(output)].kind != OutputKind::kMamdani) return true;
  for (double a : out.aggregate)
    if (a != 0.0) return true;
  return false;
}

const std::vector<double>& Engine::output_samples(int output) const {
  return compiled_->outputs[static_cast<size_t>(output)].samples;
}

std::vector<double> Engine::aggregate(const double* inputs, int output) const {
  if (outputs_[static_cast<size_t>(output)].kind != OutputKind::kMamdani) return {};
  Pass pass;
  std::vector<double> outputs(outputs_.size());
  run(inputs, outputs.data(), nullptr, pass);
  return pass.outputs[static_cast<size_t>(output)].aggregate;
}

double Engine::weight_cost() const {
  double memberships = 0.0;
  for (const CompiledInput& input : inputs_) memberships += static_cast<double>(input.terms.size());
  // The dense form visits the combinations of active terms: two per input on a partition.
  if (dense_) return memberships + static_cast<double>(1 << input_count());
  double rules = 0.0;
  for (const Rule& rule : compiled_->rules) {
    rules += static_cast<double>(rule.antecedent.steps.size());
    for (const Conclusion& conclusion : rule.conclusions)
      rules += static_cast<double>(compiled_->outputs[static_cast<size_t>(conclusion.output)].samples.size()) + 1.0;
  }
  return memberships + rules;
}

}  // namespace flcgen
