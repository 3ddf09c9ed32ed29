#include "fuzzy/membership.hpp"

namespace flcgen {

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
