#include "simulator/simulator.hpp"

#include <stdexcept>

#include "common/number_format.hpp"
#include "spec/source_location.hpp"

namespace flcgen {

long checked_step_count(const ReferencePath& path, double speed_mps, double period_s) {
  const double steps = planned_step_count(path, speed_mps, period_s);
  const std::string run = "a run at " + format_number(speed_mps) + " m/s over " + format_number(path.length_m()) + " m";
  if (!(steps >= 1.0))
    throw std::invalid_argument(run + " takes less than one control period of " + format_number(period_s) + " s");
  if (!(steps <= kMaxStepsPerRun))
    throw std::invalid_argument(run + " takes " + format_number(steps) + " control periods of " +
                                format_number(period_s) + " s, more than " + format_number(kMaxStepsPerRun));
  return static_cast<long>(steps);
}

const char* plant_name(PlantKind plant) { return plant == PlantKind::kIdeal ? "ideal" : "realistic"; }

ControllerInputMap ControllerInputMap::from_spec(const Spec& spec) {
  ControllerInputMap map;
  map.input_count = static_cast<int>(spec.inputs.size());
  if (map.input_count > 8) throw SpecError(spec.inputs[8].where, "the simulator feeds at most 8 inputs");
  for (int i = 0; i < map.input_count; ++i) {
    const InputVariable& input = spec.inputs[static_cast<size_t>(i)];
    switch (input.role) {
      case InputRole::kHeadingError: map.heading_error_index = i; break;
      case InputRole::kVelocity: map.velocity_index = i; break;
      case InputRole::kNone:
        throw SpecError(input.where, "input '" + input.name +
                                         "' has no role the simulator can feed; expected role: heading_error or velocity");
    }
  }
  if (map.heading_error_index < 0)
    throw SpecError({spec.source_path, 1, 1}, "the simulator needs an input with role: heading_error");
  if (!spec.robot)
    throw SpecError({spec.source_path, 1, 1}, "the robot simulator needs the spec's 'robot:' section (wheel_radius_m, "
                                              "track_width_m, wheel_speed_limit_radps)");
  if (spec.steering_output() < 0)
    throw SpecError({spec.source_path, 1, 1}, "the robot simulator steers with the controller's one output; this spec has " +
                                                  std::to_string(spec.outputs.size()));
  for (const OutputVariable& output : spec.outputs)
    if (output.default_value != output.default_value)
      throw SpecError(output.where, "output '" + output.name + "' has the default NaN (no rule fired), which cannot "
                                    "steer a robot; set 'default:' to a number in its range");
  return map;
}

TrialStatistics summarize(const std::vector<TrackingMetrics>& runs) {
  TrialStatistics stats;
  stats.trials = static_cast<int>(runs.size());
  if (runs.empty()) return stats;
  const auto fields = [](TrackingMetrics& m) {
    return std::array<double*, 5>{&m.rmse_x_m, &m.rmse_y_m, &m.rmse_v_mps, &m.rmse_omega_radps, &m.max_position_error_m};
  };
  const double n = static_cast<double>(runs.size());
  for (TrackingMetrics run : runs) {  // a copy: fields() takes pointers to a mutable object
    const auto values = fields(run);
    const auto mean = fields(stats.mean);
    for (size_t f = 0; f < values.size(); ++f) *mean[f] += *values[f] / n;
    stats.mean.steps += run.steps;
    stats.diverged += run.diverged ? 1 : 0;
  }
  for (TrackingMetrics run : runs) {
    const auto values = fields(run);
    const auto mean = fields(stats.mean);
    const auto spread = fields(stats.spread);
    for (size_t f = 0; f < values.size(); ++f) *spread[f] += (*values[f] - *mean[f]) * (*values[f] - *mean[f]);
  }
  const auto spread = fields(stats.spread);
  for (double* f : spread) *f = runs.size() > 1 ? std::sqrt(*f / (n - 1.0)) : 0.0;
  stats.mean.diverged = stats.diverged > 0;
  stats.mean.steps /= static_cast<long>(runs.size());
  return stats;
}

}  // namespace flcgen
