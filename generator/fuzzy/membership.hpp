// Membership functions of every shape, written once so the engine, the lint, the plots and the
// code generator all agree on what a breakpoint or a parameter means.
//
// The formulas are fuzzylite 6's (fl/term/*.cpp), including its comparisons within a tolerance
// (fuzzylite's macheps; Spec::tolerance), and its height, which scales every degree:
//   triangle (a, b, c):       0 for x < a or x > c; 1 at b; (x-a)/(b-a) on [a, b); (c-x)/(c-b) on (b, c]
//   trapezoid (a, b, c, d):   0 outside [a, d]; min(1, (x-a)/(b-a)) on [a, b); 1 on [b, c]; (d-x)/(d-c) on (c, d)
//   left_shoulder (a, b):     1 for x <= a; (b-x)/(b-a) on (a, b); 0 for x >= b
//   right_shoulder (a, b):    0 for x <= a; (x-a)/(b-a) on (a, b); 1 for x >= b
//   discrete (x_k, y_k):      y_0 for x <= x_0, y_n for x >= x_n, linear in between
//   gaussian (m, s):                exp(-(x-m)^2 / (2 s^2))
//   gaussian2 (m1, s1, m2, s2):     [x < m1 ? gaussian(m1, s1) : 1] * [x > m2 ? gaussian(m2, s2) : 1]
//   bell (c, w, s):                 1 / (1 + |(x-c)/w|^(2s))
//   sigmoid (c, a):                 1 / (1 + exp(-a (x-c)))
//   sigmoid_difference (l, r, f, R): |sigmoid(l, r) - sigmoid(R, f)|   (MATLAB semantics: no |.|, as dsigmf)
//   sigmoid_product (l, r, f, R):    1 / ((1 + exp(-r (x-l))) (1 + exp(-f (x-R))))
//   z_shape (a, b), s_shape (a, b): quadratic splines, 1 -> 0 (z) or 0 -> 1 (s) across [a, b]
//   pi_shape (a, b, c, d):          s_shape(a, b) * z_shape(c, d)
//   concave (i, e):                 increasing (i <= e): (e-i) / (2e-i-x) for x < e, else 1; mirrored
//   cosine (c, w):                  (1 + cos(2 pi (x-c) / w)) / 2 on [c - w/2, c + w/2], else 0
//   spike (c, w):                   exp(-|10 (x-c) / w|)
//   binary (s, d):                  1 for x >= s when d > s, for x <= s when d < s, else 0
//   constant (v):                   v
//   function:                       its formula, with x and the controller's variables
// A vertical edge (a == b, say) is a step: the formulas never divide by zero on it, and the edge
// point itself has degree 1 (it belongs to the top), for every shape alike. A NaN input gives NaN.
#pragma once

#include <cmath>

#include "fuzzy/norms.hpp"
#include "spec/spec.hpp"

namespace flcgen {

// The degree of membership of x in a term, comparisons within `tol`. `variables` is what a
// formula term reads, the array Spec::formula_variables() names, with x in front (it is written
// here): a formula term without it gives NaN.
double membership(const Term& term, double x, const Tolerance& tol, double* variables = nullptr);

// The same with exact comparisons, inline for the four breakpoint shapes of height 1, so that the
// engine's dense path stays as short as it was.
inline double membership(const Term& term, double x) {
  if (term.height != 1.0) [[unlikely]]
    return membership(term, x, Tolerance{});
  const auto& p = term.points;
  switch (term.shape) {
    case Shape::kTriangle:
      if (x < p[0] || x > p[2]) return 0.0;
      if (x < p[1]) return (x - p[0]) / (p[1] - p[0]);
      if (x == p[1]) return 1.0;
      return (p[2] - x) / (p[2] - p[1]);
    case Shape::kTrapezoid:
      if (x < p[0] || x > p[3]) return 0.0;
      if (x < p[1]) return (x - p[0]) / (p[1] - p[0]);
      if (x <= p[2]) return 1.0;
      return (p[3] - x) / (p[3] - p[2]);
    case Shape::kLeftShoulder:
      if (x <= p[0]) return 1.0;
      if (x >= p[1]) return 0.0;
      return (p[1] - x) / (p[1] - p[0]);
    case Shape::kRightShoulder:
      if (x >= p[1]) return 1.0;  // tested first: on a vertical edge (a == b) x = b is in the top
      if (x <= p[0]) return 0.0;
      return (x - p[0]) / (p[1] - p[0]);
    default: return membership(term, x, Tolerance{});  // out of line: the breakpoint shapes stay small
  }
}

// Tsukamoto: the output value at which a monotonic set reaches degree w, by fuzzylite 6's
// formulas (shoulders as its Ramp, sigmoid, s/z shapes, concave; any other set gives
// membership(w), as fuzzylite's Term::tsukamoto does).
double tsukamoto(const Term& term, double w, double output_min, double output_max, const Tolerance& tol);

// The interval on which a term's membership is positive: (lo, hi) open at a sloped edge, closed
// at a vertical one; used by the coverage lint.
struct Support {
  double lo, hi;
  bool lo_closed, hi_closed;
};
Support support(const Term& term, double input_min, double input_max);

}  // namespace flcgen
