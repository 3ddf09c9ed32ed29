#include "fuzzy/membership.hpp"

namespace flcgen {

double smooth_membership(const Term& term, double x) {
  namespace d = membership_detail;
  const auto& p = term.points;
  switch (term.shape) {
    case Shape::kGaussian: return d::gaussian(p[0], p[1], x);
    case Shape::kGaussian2: {
      if (x != x) return x;
      const double left = x < p[0] ? d::gaussian(p[0], p[1], x) : 1.0;
      const double right = x > p[2] ? d::gaussian(p[2], p[3], x) : 1.0;
      return left * right;
    }
    case Shape::kBell: return 1.0 / (1.0 + std::pow(std::fabs((x - p[0]) / p[1]), 2.0 * p[2]));
    case Shape::kSigmoid: return d::logistic(p[1], p[0], x);
    case Shape::kSigmoidDifference: return std::fabs(d::logistic(p[1], p[0], x) - d::logistic(p[2], p[3], x));
    case Shape::kSigmoidProduct: return d::logistic(p[1], p[0], x) * d::logistic(p[2], p[3], x);
    case Shape::kZShape: return x != x ? x : d::z_curve(p[0], p[1], x);
    case Shape::kSShape: return x != x ? x : d::s_curve(p[0], p[1], x);
    case Shape::kPiShape: return x != x ? x : d::s_curve(p[0], p[1], x) * d::z_curve(p[2], p[3], x);
    default: return 0.0;  // the breakpoint shapes are membership()'s
  }
}

Support support(const Term& term, double input_min, double input_max) {
  const auto& p = term.points;
  switch (term.shape) {
    case Shape::kTriangle: return {p[0], p[2], p[0] == p[1], p[1] == p[2]};
    case Shape::kTrapezoid: return {p[0], p[3], p[0] == p[1], p[2] == p[3]};
    case Shape::kLeftShoulder: return {input_min, p[1], true, p[0] == p[1]};
    case Shape::kRightShoulder: return {p[0], input_max, p[0] == p[1], true};
    // Smooth shapes: positive wherever their formula is (tails that underflow to 0 are ignored).
    case Shape::kZShape: return {input_min, p[1], true, false};
    case Shape::kSShape: return {p[0], input_max, false, true};
    case Shape::kPiShape: return {p[0], p[3], false, false};
    case Shape::kGaussian:
    case Shape::kGaussian2:
    case Shape::kBell:
    case Shape::kSigmoid:
    case Shape::kSigmoidDifference:
    case Shape::kSigmoidProduct: return {input_min, input_max, true, true};
  }
  return {0, 0, false, false};
}

}  // namespace flcgen
