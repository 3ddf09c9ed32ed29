// The operators of fuzzy inference, written once: T-norms (AND, implication), S-norms (OR,
// aggregation) and hedges, with fuzzylite 6's formulas, and the comparisons they use.
//
//   T-norms                                   S-norms
//   minimum            min(a, b)              maximum            max(a, b)
//   product            a b                    probabilistic_sum  a + b - a b
//   bounded_difference max(0, a + b - 1)      bounded_sum        min(1, a + b)
//   drastic_product    min(a, b) if max = 1   drastic_sum        max(a, b) if min = 0, else 1
//   einstein_product   a b / (2 - (a + b - a b))   einstein_sum  (a + b) / (1 + a b)
//   hamacher_product   a b / (a + b - a b), 0 at a + b = 0   hamacher_sum (a + b - 2ab) / (1 - ab), 1 at ab = 1
//   nilpotent_minimum  min(a, b) if a + b > 1, else 0    nilpotent_maximum  max(a, b) if a + b < 1, else 1
//                                             normalized_sum     (a + b) / max(1, a + b)
//                                             unbounded_sum      a + b
//   Hedges: not 1 - x; very x^2; somewhat sqrt(x); extremely 2x^2 (x <= 1/2), 1 - 2(1 - x)^2;
//           seldom sqrt(x / 2) (x <= 1/2), 1 - sqrt((1 - x) / 2); any: 1 whatever the term.
//   MATLAB semantics: a .fis writes a hedge as the fraction of a rule's term index (.01 .05 .2 .3
//   .99); MATLAB itself has no hedges, and the Octave toolkit, the one MATLAB-format tool that
//   reads them, raises the degree to the power ten times the fraction: seldom x^0.1, somewhat
//   x^0.5, very x^2, extremely x^3 (fuzzylite reads the same codes as its own hedges). `any` (.99)
//   is fuzzylite's code, which no MATLAB-format tool writes: it keeps fuzzylite's meaning, 1
//   whatever the term, under both semantics (the toolkit's formula would give x^9.9).
// min and max skip a NaN operand, as fuzzylite's Op::min and Op::max do; the engine deals with NaN
// inputs before any operator sees them.
#pragma once

#include <cmath>

#include "spec/spec.hpp"

namespace flcgen {

// fuzzylite's comparisons: a and b are equal when they are within `eps` (its macheps), or both
// NaN. With eps = 0 they are the plain comparisons.
struct Tolerance {
  double eps = 0.0;
  // MATLAB's dsigmf is the plain difference of its two sigmoids; fuzzylite's SigmoidDifference
  // its absolute value (the two differ only where the difference is negative).
  bool signed_sigmoid_difference = false;

  bool eq(double a, double b) const { return a == b || std::abs(a - b) < eps || (a != a && b != b); }
  bool lt(double a, double b) const { return !eq(a, b) && a < b; }
  bool le(double a, double b) const { return eq(a, b) || a < b; }
  bool gt(double a, double b) const { return !eq(a, b) && a > b; }
  bool ge(double a, double b) const { return eq(a, b) || a > b; }
};

inline double fuzzy_min(double a, double b) {
  if (a != a) return b;
  if (b != b) return a;
  return a < b ? a : b;
}
inline double fuzzy_max(double a, double b) {
  if (a != a) return b;
  if (b != b) return a;
  return a > b ? a : b;
}

inline double apply_tnorm(TNorm op, double a, double b, const Tolerance& tol) {
  switch (op) {
    case TNorm::kMinimum: return fuzzy_min(a, b);
    case TNorm::kProduct: return a * b;
    case TNorm::kBoundedDifference: return fuzzy_max(0.0, a + b - 1.0);
    case TNorm::kDrasticProduct: return tol.eq(fuzzy_max(a, b), 1.0) ? fuzzy_min(a, b) : 0.0;
    case TNorm::kEinsteinProduct: return (a * b) / (2.0 - (a + b - a * b));
    case TNorm::kHamacherProduct: return tol.eq(a + b, 0.0) ? 0.0 : (a * b) / (a + b - a * b);
    case TNorm::kNilpotentMinimum: return tol.gt(a + b, 1.0) ? fuzzy_min(a, b) : 0.0;
  }
  return 0.0;
}

inline double apply_snorm(SNorm op, double a, double b, const Tolerance& tol) {
  switch (op) {
    case SNorm::kMaximum: return fuzzy_max(a, b);
    case SNorm::kProbabilisticSum: return a + b - (a * b);
    case SNorm::kBoundedSum: return fuzzy_min(1.0, a + b);
    case SNorm::kDrasticSum: return tol.eq(fuzzy_min(a, b), 0.0) ? fuzzy_max(a, b) : 1.0;
    case SNorm::kEinsteinSum: return (a + b) / (1.0 + a * b);
    case SNorm::kHamacherSum: return tol.eq(a * b, 1.0) ? 1.0 : (a + b - 2.0 * a * b) / (1.0 - a * b);
    case SNorm::kNilpotentMaximum: return tol.lt(a + b, 1.0) ? fuzzy_max(a, b) : 1.0;
    case SNorm::kNormalizedSum: return (a + b) / fuzzy_max(1.0, a + b);
    case SNorm::kUnboundedSum: return a + b;
  }
  return 0.0;
}

// The Octave toolkit's power for a hedge in a .fis rule (10 x the index's fraction); 0 for not
// and any, which are no powers.
inline double matlab_hedge_power(Hedge hedge) {
  switch (hedge) {
    case Hedge::kNot: return 0.0;
    case Hedge::kSeldom: return 0.1;
    case Hedge::kSomewhat: return 0.5;
    case Hedge::kVery: return 2.0;
    case Hedge::kExtremely: return 3.0;
    case Hedge::kAny: return 0.0;
  }
  return 1.0;
}

inline double apply_hedge(Hedge hedge, double x, const Tolerance& tol, Semantics semantics = Semantics::kFuzzylite) {
  if (semantics == Semantics::kMatlab) {
    if (hedge == Hedge::kNot) return 1.0 - x;
    if (hedge == Hedge::kAny) return 1.0;
    const double power = matlab_hedge_power(hedge);
    return power == 2.0 ? x * x : std::pow(x, power);
  }
  switch (hedge) {
    case Hedge::kNot: return 1.0 - x;
    case Hedge::kSeldom: return tol.le(x, 0.5) ? std::sqrt(0.5 * x) : (1.0 - std::sqrt(0.5 * (1.0 - x)));
    case Hedge::kSomewhat: return std::sqrt(x);
    case Hedge::kVery: return x * x;
    case Hedge::kExtremely: return tol.le(x, 0.5) ? 2.0 * x * x : (1.0 - 2.0 * (1.0 - x) * (1.0 - x));
    case Hedge::kAny: return 1.0;
  }
  return x;
}

// A degree through a proposition's hedges, the last one (next to the term) first. With `any` as
// the last hedge the term is not looked at: the degree is 1 through the other hedges.
template <class Degree>
double hedged_degree(const std::vector<Hedge>& hedges, Degree&& term_degree, const Tolerance& tol,
                     Semantics semantics = Semantics::kFuzzylite) {
  size_t k = hedges.size();
  double degree;
  if (k > 0 && hedges[k - 1] == Hedge::kAny) {
    degree = 1.0;
    --k;
  } else {
    degree = term_degree();
  }
  while (k-- > 0) degree = apply_hedge(hedges[k], degree, tol, semantics);
  return degree;
}

}  // namespace flcgen
