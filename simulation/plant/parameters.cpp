#include "plant/parameters.hpp"

#include <algorithm>

namespace flcgen::sim {

std::vector<double> parameter_values(const std::vector<Parameter>& parameters, const Variant& variant) {
  std::vector<double> values;
  values.reserve(parameters.size());
  NormalNoise noise(stream_seed(variant.seed, variant.index, Stream::kParameters));
  for (const Parameter& p : parameters) {
    if (!variant.perturbed) {
      values.push_back(p.value);
      continue;
    }
    const double z = std::clamp(noise(1.0), -3.0, 3.0);
    values.push_back(p.value * (1.0 + p.relative_sigma * z));
  }
  return values;
}

}  // namespace flcgen::sim
