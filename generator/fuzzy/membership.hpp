// Membership functions of every shape, written once so the engine, the lint, the plots and the
// code generator all agree on what a breakpoint or a parameter means.
#pragma once

#include <cmath>

#include "spec/spec.hpp"

namespace flcgen {

namespace membership_detail {

inline double logistic(double slope, double inflection, double x) {
  return 1.0 / (1.0 + std::exp(-slope * (x - inflection)));
}
inline double gaussian(double mean, double sigma, double x) {
  const double d = x - mean;
  return std::exp(-(d * d) / (2.0 * sigma * sigma));
}
// The quadratic-spline S curve from 0 at `start` to 1 at `end` (MATLAB smf, fuzzylite SShape).
inline double s_curve(double start, double end, double x) {
  if (x <= start) return 0.0;
  if (x <= 0.5 * (start + end)) {
    const double t = (x - start) / (end - start);
    return 2.0 * t * t;
  }
  if (x < end) {
    const double t = (x - end) / (end - start);
    return 1.0 - 2.0 * t * t;
  }
  return 1.0;
}
// Its mirror, from 1 at `start` to 0 at `end` (MATLAB zmf, fuzzylite ZShape).
inline double z_curve(double start, double end, double x) {
  if (x <= start) return 1.0;
  if (x <= 0.5 * (start + end)) {
    const double t = (x - start) / (end - start);
    return 1.0 - 2.0 * t * t;
  }
  if (x < end) {
    const double t = (x - end) / (end - start);
    return 2.0 * t * t;
  }
  return 0.0;
}

}  // namespace membership_detail

// The smooth shapes' membership (below), kept out of line so the engine's inner loop inlines only
// the four breakpoint shapes.
double smooth_membership(const Term& term, double x);

// The degree of membership of x in a term, in [0, 1].
//   triangle (a, b, c):       0 for x < a or x > c; (x-a)/(b-a) on [a, b); 1 at b; (c-x)/(c-b) on (b, c]
//   trapezoid (a, b, c, d):   0 outside [a, d]; (x-a)/(b-a) on [a, b); 1 on [b, c]; (d-x)/(d-c) on (c, d]
//   left_shoulder (a, b):     1 for x <= a; (b-x)/(b-a) on (a, b); 0 for x >= b
//   right_shoulder (a, b):    0 for x <= a; (x-a)/(b-a) on (a, b); 1 for x >= b
// A vertical edge (a == b, say) is a step: the formulas never divide by zero on it, and the edge
// point itself has degree 1 (it belongs to the top), for every shape alike.
// The smooth shapes follow fuzzylite 6 and MATLAB (parameters in Term::points, in the order of
// shape_parameter_names):
//   gaussian (m, s):                exp(-(x-m)^2 / (2 s^2))
//   gaussian2 (m1, s1, m2, s2):     [x < m1 ? gaussian(m1, s1) : 1] * [x > m2 ? gaussian(m2, s2) : 1]
//   bell (c, w, s):                 1 / (1 + |(x-c)/w|^(2s))
//   sigmoid (c, a):                 1 / (1 + exp(-a (x-c)))
//   sigmoid_difference (l, r, f, R): |sigmoid(l, r) - sigmoid(R, f)|   (MATLAB dsigmf has no |.|)
//   sigmoid_product (l, r, f, R):    sigmoid(l, r) * sigmoid(R, f)
//   z_shape (a, b), s_shape (a, b): quadratic splines, 1 -> 0 (z) or 0 -> 1 (s) across [a, b]
//   pi_shape (a, b, c, d):          s_shape(a, b) * z_shape(c, d)
// A NaN input gives NaN for every shape.
inline double membership(const Term& term, double x) {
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
    default: return smooth_membership(term, x);  // out of line: the breakpoint shapes stay small
  }
  return 0.0;
}

// The interval on which a term's membership is positive: (lo, hi) open at a sloped edge, closed
// at a vertical one; used by the coverage lint.
struct Support {
  double lo, hi;
  bool lo_closed, hi_closed;
};
Support support(const Term& term, double input_min, double input_max);

}  // namespace flcgen
