// Named plant parameters and their seeded perturbation for robustness trials.
#pragma once

#include <string>
#include <vector>

#include "common/random.hpp"

namespace flcgen::sim {

// A perturbed variant multiplies the value by (1 + relative_sigma * z), z ~ N(0, 1) clipped to
// [-3, 3]; relative_sigma < 1/3 therefore keeps every value's sign.
struct Parameter {
  std::string name;
  double value = 0.0;
  double relative_sigma = 0.0;
};

inline constexpr double kMaxRelativeSigma = 1.0 / 3.0;

// The values of a variant, in the parameters' order. A nominal variant returns them as written;
// a perturbed one draws one z per parameter, in order, from the stream (seed, index,
// kParameters), also for a parameter whose sigma is 0, so that perturbing one parameter more or
// less never changes what the others get.
std::vector<double> parameter_values(const std::vector<Parameter>& parameters, const Variant& variant);

}  // namespace flcgen::sim
