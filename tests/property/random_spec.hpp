// A seeded generator of valid controller specs over every construct the loader accepts: 1 to 4
// inputs, partitions and each of the 13 shapes (vertical edges and breakpoints beyond the range
// included), constant, linear and Mamdani outputs, AND and OR rules, complete tables and sparse
// lists, every operator, defuzzifier, resolution and sampling. Each spec is written as YAML
// (spec_to_yaml) and read back by the loader, so a test sees exactly what `flcgen check` passes.
//
// The numbers come from a splitmix64 stream, not from <random>'s distributions (whose algorithms
// the standard leaves to the library), so seed N is the same spec on every platform.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "spec/spec.hpp"

namespace flcgen::property {

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return unit() < p; }
  // 10^u, u uniform in [lo_exponent, hi_exponent]: scales spread over decades.
  double decades(double lo_exponent, double hi_exponent) { return std::pow(10.0, uniform(lo_exponent, hi_exponent)); }

 private:
  std::uint64_t state_;
};

struct GeneratorOptions {
  int max_inputs = 4;         // the engine takes up to 8; `generate` up to 3
  bool robot_roles = false;   // heading_error and velocity roles on the first inputs (simulatable)
  // Partitions on every input, product AND rules only, a constant output with the weighted
  // average: the specs whose knots table `generate` calls exact. The rule base may still be
  // incomplete or test only some inputs.
  bool exact_table_form = false;
};

namespace detail {

inline Term make_term(const std::string& name, Shape shape, std::array<double, 4> points) {
  Term term;
  term.name = name;
  term.shape = shape;
  term.points = points;
  return term;
}

// n strictly increasing values in [lo, hi], the first at lo and the last at hi when asked.
inline std::vector<double> increasing(Random& r, int n, double lo, double hi, bool pin_ends) {
  for (;;) {
    std::vector<double> v;
    for (int k = 0; k < n; ++k) v.push_back(r.uniform(lo, hi));
    std::sort(v.begin(), v.end());
    if (pin_ends) {
      v.front() = lo;
      v.back() = hi;
    }
    bool strict = true;
    for (int k = 1; k < n; ++k) strict = strict && v[static_cast<size_t>(k - 1)] < v[static_cast<size_t>(k)];
    if (strict) return v;
  }
}

// A term over [lo, hi] that is non-zero somewhere on it (check_term refuses one that is not).
inline Term random_term(Random& r, const std::string& name, double lo, double hi) {
  const double width = hi - lo;
  const auto inside = [&] { return r.uniform(lo, hi); };
  const auto spread = [&] { return width * r.uniform(0.02, 0.6); };
  static constexpr Shape kShapes[] = {Shape::kTriangle,          Shape::kTrapezoid,      Shape::kLeftShoulder,
                                      Shape::kRightShoulder,     Shape::kGaussian,       Shape::kGaussian2,
                                      Shape::kBell,              Shape::kSigmoid,        Shape::kSigmoidDifference,
                                      Shape::kSigmoidProduct,    Shape::kZShape,         Shape::kSShape,
                                      Shape::kPiShape};
  const Shape shape = kShapes[r.integer(0, 12)];
  Term term = make_term(name, shape, {0, 0, 0, 0});
  auto& p = term.points;
  switch (shape) {
    case Shape::kTriangle:
    case Shape::kTrapezoid:
    case Shape::kLeftShoulder:
    case Shape::kRightShoulder: {
      const int n = shape_point_count(shape);
      // Mostly inside the range, sometimes past a limit (as MATLAB files write shoulders), and
      // sometimes with equal neighbours: vertical edges.
      for (;;) {
        std::vector<double> points;
        const double centre = inside();
        for (int k = 0; k < n; ++k) points.push_back(centre + r.uniform(-1.0, 1.0) * spread());
        std::sort(points.begin(), points.end());
        if (r.chance(0.15)) {
          const int k = r.integer(1, n - 1);
          points[static_cast<size_t>(k)] = points[static_cast<size_t>(k - 1)];
        }
        if ((shape == Shape::kTriangle || shape == Shape::kTrapezoid) && !(points.front() < points.back())) continue;
        // Keep a part of the support (a left shoulder's reaches down to -inf, a right one's up to
        // +inf) inside (lo, hi).
        const bool reaches = shape == Shape::kLeftShoulder    ? points.back() > lo
                             : shape == Shape::kRightShoulder ? points.front() < hi
                                                              : points.front() < hi && points.back() > lo;
        if (!reaches) continue;
        for (int k = 0; k < n; ++k) p[static_cast<size_t>(k)] = points[static_cast<size_t>(k)];
        break;
      }
      break;
    }
    case Shape::kGaussian: p = {inside(), spread(), 0, 0}; break;
    case Shape::kGaussian2: {
      double a = inside(), b = inside();
      if (a > b) std::swap(a, b);
      p = {a, spread(), b, spread()};
      break;
    }
    case Shape::kBell: p = {inside(), spread() * (r.chance(0.1) ? -1.0 : 1.0), r.uniform(0.5, 5.0), 0}; break;
    case Shape::kSigmoid: p = {inside(), (r.chance(0.5) ? -1.0 : 1.0) * r.uniform(1.0, 40.0) / width, 0, 0}; break;
    case Shape::kSigmoidDifference:
    case Shape::kSigmoidProduct: {
      double a = inside(), b = inside();
      if (a > b) std::swap(a, b);
      const double rising = r.uniform(1.0, 40.0) / width, falling = r.uniform(1.0, 40.0) / width;
      // dsigmf: s(rising, left) - s(falling, right); psigmf: s(rising, left) * s(-falling, right).
      p = {a, rising, shape == Shape::kSigmoidProduct ? -falling : falling, b};
      break;
    }
    case Shape::kZShape:
    case Shape::kSShape: {
      const std::vector<double> v = increasing(r, 2, lo - 0.2 * width, hi + 0.2 * width, false);
      p = {std::min(v[0], hi - 1e-3 * width), std::max(v[1], lo + 1e-3 * width), 0, 0};
      if (!(p[0] < p[1])) p = {lo, hi, 0, 0};
      break;
    }
    case Shape::kPiShape: {
      std::vector<double> v = increasing(r, 4, lo - 0.1 * width, hi + 0.1 * width, false);
      if (r.chance(0.2)) v[2] = v[1];  // top_left == top_right is allowed
      p = {v[0], v[1], v[2], v[3]};
      break;
    }
    default: break;  // the 13 shapes above are the ones drawn (fuzzylite's others: later)
  }
  return term;
}

// Triangles between shoulders whose degrees sum to 1, as `partition:` expands.
inline std::vector<Term> random_partition(Random& r, const std::string& prefix, int n, double lo, double hi) {
  const std::vector<double> peaks = increasing(r, n, lo, hi, r.chance(0.7));
  std::vector<Term> terms;
  for (int i = 0; i < n; ++i) {
    const std::string name = prefix + std::to_string(i);
    const auto k = static_cast<size_t>(i);
    if (i == 0)
      terms.push_back(make_term(name, Shape::kLeftShoulder, {peaks[0], peaks[1], 0, 0}));
    else if (i + 1 == n)
      terms.push_back(make_term(name, Shape::kRightShoulder, {peaks[k - 1], peaks[k], 0, 0}));
    else
      terms.push_back(make_term(name, Shape::kTriangle, {peaks[k - 1], peaks[k], peaks[k + 1], 0}));
  }
  return terms;
}

inline InputVariable random_input(Random& r, int index, InputRole role, bool partition) {
  InputVariable input;
  input.name = role == InputRole::kHeadingError ? "heading_error" : role == InputRole::kVelocity ? "velocity"
                                                                                                 : "x" + std::to_string(index);
  input.role = role;
  if (role == InputRole::kHeadingError) {
    const double half = r.chance(0.5) ? std::numbers::pi : r.uniform(0.3, 4.0);
    input.min = -half;
    input.max = half;
  } else if (role == InputRole::kVelocity) {
    input.min = r.chance(0.8) ? 0.0 : -r.uniform(0.1, 1.0);
    input.max = r.uniform(0.4, 2.5);
  } else {
    const double scale = r.decades(-3, 4);
    input.min = scale * r.uniform(-1.0, 1.0);
    input.max = input.min + scale * r.uniform(0.05, 2.0);
  }
  const int n = r.chance(0.1) ? r.integer(8, 15) : r.integer(2, 7);
  const std::string prefix = "T" + std::to_string(index) + "_";
  if (partition || r.chance(0.4)) {
    input.terms = random_partition(r, prefix, n, input.min, input.max);
  } else {
    for (int t = 0; t < n; ++t) input.terms.push_back(random_term(r, prefix + std::to_string(t), input.min, input.max));
  }
  return input;
}

}  // namespace detail

inline Spec random_spec(std::uint64_t seed, const GeneratorOptions& options = {}) {
  Random r(seed);
  Spec spec;
  spec.name = "random_" + std::to_string(seed);
  spec.prefix = "rnd";
  const int max_inputs = options.robot_roles ? std::min(options.max_inputs, 2) : options.max_inputs;
  const int pick = r.integer(0, 19);  // 1: 25 %, 2: 50 %, 3: 20 %, 4: 5 %
  const int input_count = std::min(max_inputs, pick < 5 ? 1 : pick < 15 ? 2 : pick < 19 ? 3 : 4);
  const bool velocity_first = r.chance(0.3);
  for (int i = 0; i < input_count; ++i) {
    InputRole role = InputRole::kNone;
    if (options.robot_roles)
      role = input_count == 1 ? InputRole::kHeadingError
             : (i == 0) != velocity_first ? InputRole::kHeadingError
                                          : InputRole::kVelocity;
    spec.inputs.push_back(detail::random_input(r, i, role, options.exact_table_form));
  }

  spec.outputs.emplace_back();
  OutputVariable& out = spec.outputs.front();
  out.name = "y";
  const int kind = r.integer(0, 9);
  // 0: constant Sugeno, 1: linear Sugeno, 2: Mamdani.
  const int form = options.exact_table_form ? 0 : kind < 5 ? 0 : kind < 7 ? 1 : 2;
  out.kind = form == 2 ? OutputKind::kMamdani : OutputKind::kSugeno;
  const double scale = r.decades(-2, 3);
  out.min = scale * r.uniform(-1.0, 0.5);
  out.max = out.min + scale * r.uniform(0.1, 2.0);
  out.default_value = r.chance(0.5) ? r.uniform(out.min, out.max) : (out.min <= 0.0 && out.max >= 0.0 ? 0.0 : out.min);
  const int term_count = r.integer(2, 9);
  for (int t = 0; t < term_count; ++t) {
    OutputTerm term;
    term.name = "Z" + std::to_string(t);
    switch (form) {
      case 0:
        term.form = OutputTerm::Form::kConstant;
        term.value = r.chance(0.15) ? (r.chance(0.5) ? out.min : out.max) : r.uniform(out.min, out.max);
        break;
      case 1:
        // Coefficients on the scale of output width per input width: the function leaves the
        // output's range on part of the domain about as often as not (docs/spec.md allows that).
        term.form = OutputTerm::Form::kLinear;
        for (const InputVariable& input : spec.inputs)
          term.coefficients.push_back(r.chance(0.2) ? 0.0 : r.uniform(-1.0, 1.0) * (out.max - out.min) / (input.max - input.min));
        term.value = r.uniform(out.min, out.max);
        break;
      default:
        term.form = OutputTerm::Form::kSet;
        term.set = detail::random_term(r, term.name, out.min, out.max);
        // A piecewise-linear output set keeps its breakpoints inside the range (docs/spec.md).
        if (term.set.piecewise_linear())
          for (int k = 0; k < term.set.point_count(); ++k)
            term.set.points[static_cast<size_t>(k)] = std::clamp(term.set.points[static_cast<size_t>(k)], out.min, out.max);
        if ((term.set.shape == Shape::kTriangle || term.set.shape == Shape::kTrapezoid) &&
            !(term.set.points[0] < term.set.points[static_cast<size_t>(term.set.point_count() - 1)]))
          term.set = detail::make_term(term.name, Shape::kTriangle, {out.min, 0.5 * (out.min + out.max), out.max, 0});
        break;
    }
    out.terms.push_back(term);
  }

  spec.blocks.emplace_back();
  RuleBlock& block = spec.blocks.front();
  block.conjunction = r.chance(0.5) ? TNorm::kMinimum : TNorm::kProduct;
  block.disjunction = r.chance(0.5) ? SNorm::kMaximum : SNorm::kProbabilisticSum;
  if (out.kind == OutputKind::kMamdani) {
    block.implication = r.chance(0.5) ? TNorm::kMinimum : TNorm::kProduct;
    out.aggregation = r.chance(0.5) ? SNorm::kMaximum : SNorm::kUnboundedSum;
    out.defuzzifier = static_cast<Defuzzifier>(r.integer(2, 6));
    out.resolution = r.chance(0.1) ? r.integer(2, 9) : r.integer(10, 300);
    out.sampling = r.chance(0.5) ? Sampling::kMidpoint : Sampling::kEndpoints;
  } else {
    out.defuzzifier = r.chance(0.8) ? Defuzzifier::kWeightedAverage : Defuzzifier::kWeightedSum;
  }
  if (options.exact_table_form) {
    block.conjunction = TNorm::kProduct;
    out.defuzzifier = Defuzzifier::kWeightedAverage;
  }

  // Rules: a complete AND table over every combination of terms (when it is small enough), or a
  // list of rules each testing some of the inputs, joined by AND or OR, no condition repeated.
  std::size_t combinations = 1;
  for (const InputVariable& input : spec.inputs) combinations *= input.terms.size();
  const auto concluding = [&](const std::vector<int>& terms, FlatAntecedent::Connective connective) {
    Rule rule;
    rule.antecedent = make_flat_antecedent(terms, connective);
    Conclusion conclusion;
    conclusion.term = r.integer(0, term_count - 1);
    rule.conclusions.push_back(conclusion);
    return rule;
  };
  if (combinations <= 400 && r.chance(0.5)) {
    std::vector<int> index(spec.inputs.size(), 0);
    for (;;) {
      spec.rules.push_back(concluding(index, FlatAntecedent::Connective::kAnd));
      std::size_t i = index.size();
      while (i > 0 && ++index[i - 1] == static_cast<int>(spec.inputs[i - 1].terms.size())) index[--i] = 0;
      if (i == 0) break;
    }
  } else {
    const int wanted = r.integer(1, 40);
    std::vector<std::vector<int>> seen;
    for (int attempt = 0; attempt < 4 * wanted && static_cast<int>(spec.rules.size()) < wanted; ++attempt) {
      FlatAntecedent::Connective connective =
          !options.exact_table_form && r.chance(0.3) ? FlatAntecedent::Connective::kOr : FlatAntecedent::Connective::kAnd;
      std::vector<int> terms(spec.inputs.size(), Rule::kAnyTerm);
      int tested = 0;
      for (std::size_t i = 0; i < spec.inputs.size(); ++i)
        if (r.chance(0.7)) {
          terms[i] = r.integer(0, static_cast<int>(spec.inputs[i].terms.size()) - 1);
          ++tested;
        }
      if (tested == 0) {
        const std::size_t i = static_cast<std::size_t>(r.integer(0, static_cast<int>(spec.inputs.size()) - 1));
        terms[i] = r.integer(0, static_cast<int>(spec.inputs[i].terms.size()) - 1);
        tested = 1;
      }
      if (tested == 1) connective = FlatAntecedent::Connective::kAnd;  // one test: if and if_any are the same rule
      if (std::find(seen.begin(), seen.end(), terms) != seen.end()) continue;
      seen.push_back(terms);
      spec.rules.push_back(concluding(terms, connective));
    }
  }

  // Today's firmware computes the robot's wheel speeds and needs a robot (issue 11 makes it an
  // optional stage); the engine ignores it.
  {
    spec.robot.emplace();
    spec.robot->wheel_radius_m = 0.075;
    spec.robot->track_width_m = 0.40;
    spec.robot->wheel_speed_limit_radps = 30.0;
  }
  spec.guidance.lookahead_time_s = r.uniform(0.0, 1.0);
  return spec;
}

}  // namespace flcgen::property
