#include "fuzzy/membership.hpp"

#include <algorithm>
#include <limits>

#include "fuzzy/formula.hpp"

namespace flcgen {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double logistic(double slope, double inflection, double x) { return 1.0 / (1.0 + std::exp(-slope * (x - inflection))); }
double gaussian(double mean, double sigma, double x) { return std::exp((-(x - mean) * (x - mean)) / (2.0 * sigma * sigma)); }

// The quadratic-spline S curve from 0 at `start` to 1 at `end` (MATLAB smf, fuzzylite SShape).
double s_curve(double start, double end, double x, const Tolerance& tol) {
  if (tol.le(x, start)) return 0.0;
  if (tol.le(x, 0.5 * (start + end))) {
    const double t = (x - start) / (end - start);
    return 2.0 * t * t;
  }
  if (tol.lt(x, end)) {
    const double t = (x - end) / (end - start);
    return 1.0 - 2.0 * t * t;
  }
  return 1.0;
}
// Its mirror, from 1 at `start` to 0 at `end` (MATLAB zmf, fuzzylite ZShape).
double z_curve(double start, double end, double x, const Tolerance& tol) {
  if (tol.le(x, start)) return 1.0;
  if (tol.le(x, 0.5 * (start + end))) {
    const double t = (x - start) / (end - start);
    return 1.0 - 2.0 * t * t;
  }
  if (tol.lt(x, end)) {
    const double t = (x - end) / (end - start);
    return 2.0 * t * t;
  }
  return 0.0;
}

double discrete(const std::vector<std::pair<double, double>>& xy, double x, const Tolerance& tol) {
  if (tol.le(x, xy.front().first)) return xy.front().second;
  if (tol.ge(x, xy.back().first)) return xy.back().second;
  const auto less_x = [](const std::pair<double, double>& point, double value) { return point.first < value; };
  auto upper = std::lower_bound(xy.begin(), xy.end(), x, less_x);  // first point with x_k >= x
  if (tol.eq(x, upper->first)) return upper->second;
  // fuzzylite interpolates towards the first point beyond x (its upper_bound), from the one before.
  upper = std::upper_bound(xy.begin(), xy.end(), x, [](double value, const std::pair<double, double>& point) {
    return value < point.first;
  });
  const auto lower = std::lower_bound(xy.begin(), xy.end(), x, less_x) - 1;
  return (upper->second - lower->second) / (upper->first - lower->first) * (x - lower->first) + lower->second;
}

// The shape's degree before the height.
double unscaled(const Term& term, double x, const Tolerance& tol, double* variables) {
  const auto& p = term.points;
  switch (term.shape) {
    case Shape::kTriangle:
      if (tol.lt(x, p[0]) || tol.gt(x, p[2])) return 0.0;
      if (tol.eq(x, p[1])) return 1.0;
      if (tol.lt(x, p[1])) return p[0] == -kInfinity ? 1.0 : (x - p[0]) / (p[1] - p[0]);
      return p[2] == kInfinity ? 1.0 : (p[2] - x) / (p[2] - p[1]);
    case Shape::kTrapezoid:
      if (tol.lt(x, p[0]) || tol.gt(x, p[3])) return 0.0;
      if (tol.lt(x, p[1])) return p[0] == -kInfinity ? 1.0 : fuzzy_min(1.0, (x - p[0]) / (p[1] - p[0]));
      if (tol.le(x, p[2])) return 1.0;
      if (tol.lt(x, p[3])) return p[3] == kInfinity ? 1.0 : (p[3] - x) / (p[3] - p[2]);
      return p[3] == kInfinity ? 1.0 : 0.0;
    case Shape::kLeftShoulder:
      if (tol.le(x, p[0])) return 1.0;
      if (tol.ge(x, p[1])) return 0.0;
      return (p[1] - x) / (p[1] - p[0]);
    case Shape::kRightShoulder:
      if (tol.ge(x, p[1])) return 1.0;
      if (tol.le(x, p[0])) return 0.0;
      return (x - p[0]) / (p[1] - p[0]);
    case Shape::kDiscrete: return discrete(term.xy, x, tol);
    case Shape::kGaussian: return gaussian(p[0], p[1], x);
    case Shape::kGaussian2: {
      const double left = tol.lt(x, p[0]) ? gaussian(p[0], p[1], x) : 1.0;
      const double right = tol.gt(x, p[2]) ? gaussian(p[2], p[3], x) : 1.0;
      return left * right;
    }
    case Shape::kBell: return 1.0 / (1.0 + std::pow(std::abs((x - p[0]) / p[1]), 2.0 * p[2]));
    case Shape::kSigmoid: return logistic(p[1], p[0], x);
    case Shape::kSigmoidDifference: {
      const double difference = logistic(p[1], p[0], x) - logistic(p[2], p[3], x);
      return tol.signed_sigmoid_difference ? difference : std::abs(difference);
    }
    case Shape::kSigmoidProduct: {
      const double a = 1.0 + std::exp(-p[1] * (x - p[0]));
      const double b = 1.0 + std::exp(-p[2] * (x - p[3]));
      return 1.0 / (a * b);
    }
    case Shape::kZShape: return z_curve(p[0], p[1], x, tol);
    case Shape::kSShape: return s_curve(p[0], p[1], x, tol);
    case Shape::kPiShape: return s_curve(p[0], p[1], x, tol) * z_curve(p[2], p[3], x, tol);
    case Shape::kConcave:
      if (tol.le(p[0], p[1])) {
        if (tol.lt(x, p[1])) return (p[1] - p[0]) / (2.0 * p[1] - p[0] - x);
      } else if (tol.gt(x, p[1])) {
        return (p[0] - p[1]) / (p[0] - 2.0 * p[1] + x);
      }
      return 1.0;
    case Shape::kCosine: {
      if (tol.lt(x, p[0] - 0.5 * p[1]) || tol.gt(x, p[0] + 0.5 * p[1])) return 0.0;
      const double pi = 4.0 * std::atan(1.0);
      return 0.5 * (1.0 + std::cos(2.0 / p[1] * pi * (x - p[0])));
    }
    case Shape::kSpike: return std::exp(-std::abs(10.0 / p[1] * (x - p[0])));
    case Shape::kBinary:
      if (p[1] > p[0] && tol.ge(x, p[0])) return 1.0;
      if (p[1] < p[0] && tol.le(x, p[0])) return 1.0;
      return 0.0;
    case Shape::kConstant: return p[0];
    case Shape::kFunction:
      if (!variables || !term.function.compiled) return std::nan("");
      variables[0] = x;
      return term.function.compiled->evaluate(variables);
  }
  return 0.0;
}

}  // namespace

double membership(const Term& term, double x, const Tolerance& tol, double* variables) {
  if (x != x && term.shape != Shape::kConstant && term.shape != Shape::kFunction) return x;
  return term.height * unscaled(term, x, tol, variables);
}

double tsukamoto(const Term& term, double w, double output_min, double output_max, const Tolerance& tol) {
  const auto& p = term.points;
  switch (term.shape) {
    // A shoulder is fuzzylite's Ramp: rising from a to b (right) or falling from b to a (left).
    case Shape::kRightShoulder: return (p[1] - p[0]) / (1.0 - 0.0) * (w - 0.0) + p[0];
    case Shape::kLeftShoulder: return (p[0] - p[1]) / (1.0 - 0.0) * (w - 0.0) + p[1];
    case Shape::kSigmoid:
      if (tol.eq(w, 1.0)) return tol.ge(p[1], 0.0) ? output_max : output_min;
      if (tol.eq(w, 0.0)) return tol.ge(p[1], 0.0) ? output_min : output_max;
      return p[0] + (std::log(1.0 / w - 1.0) / -p[1]);
    case Shape::kSShape:
    case Shape::kZShape: {
      const double difference = p[1] - p[0];
      const bool s = term.shape == Shape::kSShape;
      const double a = p[0] + std::sqrt((s ? 0.5 * w : -0.5 * (w - 1.0)) * difference * difference);
      const double b = p[1] + std::sqrt((s ? -0.5 * (w - 1.0) : 0.5 * w) * difference * difference);
      return std::abs(w - membership(term, a, tol)) < std::abs(w - membership(term, b, tol)) ? a : b;
    }
    // fuzzylite 6 inverts its Concave with the membership at w, not with w itself; kept so a
    // controller means what fuzzylite computes.
    case Shape::kConcave: return (p[0] - p[1]) / membership(term, w, tol) + 2.0 * p[1] - p[0];
    default: return membership(term, w, tol);
  }
}

Support support(const Term& term, double input_min, double input_max) {
  const auto& p = term.points;
  const Support everywhere{input_min, input_max, true, true};
  switch (term.shape) {
    case Shape::kTriangle: return {p[0], p[2], p[0] == p[1], p[1] == p[2]};
    case Shape::kTrapezoid: return {p[0], p[3], p[0] == p[1], p[2] == p[3]};
    case Shape::kLeftShoulder: return {input_min, p[1], true, p[0] == p[1]};
    case Shape::kRightShoulder: return {p[0], input_max, p[0] == p[1], true};
    case Shape::kDiscrete: {
      // Flat beyond the ends: positive out to the range limit when the end point is.
      double lo = input_min, hi = input_max;
      bool lo_closed = true, hi_closed = true;
      const auto& xy = term.xy;
      if (!(xy.front().second > 0.0)) {
        size_t k = 0;
        while (k + 1 < xy.size() && !(xy[k + 1].second > 0.0)) ++k;
        lo = xy[k].first;
        lo_closed = false;
      }
      if (!(xy.back().second > 0.0)) {
        size_t k = xy.size() - 1;
        while (k > 0 && !(xy[k - 1].second > 0.0)) --k;
        hi = xy[k].first;
        hi_closed = false;
      }
      return {lo, hi, lo_closed, hi_closed};
    }
    // Smooth shapes: positive wherever their formula is (tails that underflow to 0 are ignored).
    case Shape::kZShape: return {input_min, p[1], true, false};
    case Shape::kSShape: return {p[0], input_max, false, true};
    case Shape::kPiShape: return {p[0], p[3], false, false};
    case Shape::kCosine: return {p[0] - 0.5 * p[1], p[0] + 0.5 * p[1], false, false};
    case Shape::kBinary:
      if (p[1] > p[0]) return {p[0], input_max, true, true};
      if (p[1] < p[0]) return {input_min, p[0], true, true};
      return {0, 0, false, false};
    case Shape::kConstant:
      if (p[0] > 0.0) return everywhere;
      return {0, 0, false, false};
    case Shape::kGaussian:
    case Shape::kGaussian2:
    case Shape::kBell:
    case Shape::kSigmoid:
    case Shape::kSigmoidDifference:
    case Shape::kSigmoidProduct:
    case Shape::kConcave:
    case Shape::kSpike:
    case Shape::kFunction: return everywhere;
  }
  return {0, 0, false, false};
}

}  // namespace flcgen
