// Closed-loop simulation of the differential-drive robot following a reference path with a
// fuzzy heading controller, and the tracking metrics of the paper's Table 3.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "simulator/kinematics.hpp"
#include "simulator/path.hpp"
#include "spec/spec.hpp"

namespace flcgen {

enum class PlantKind { kIdeal, kRealistic };
const char* plant_name(PlantKind plant);

struct SimulationOptions {
  double speed_mps = 0.6;
  PlantKind plant = PlantKind::kIdeal;
  std::uint64_t seed = 1;  // realistic plant: the trial's random stream is derived from (seed, trial)
  int trial = 0;
};

// Root mean square over every control period of the run.
struct TrackingMetrics {
  double rmse_x_m = 0, rmse_y_m = 0, rmse_v_mps = 0, rmse_omega_radps = 0;
  double max_position_error_m = 0;
  long steps = 0;
  bool diverged = false;  // position error beyond kDivergedPositionErrorM, or a non-finite state
};

inline constexpr double kDivergedPositionErrorM = 5.0;

// One control period of a run, for --csv and --plot.
struct TraceSample {
  double t_s;
  Eigen::Vector3d reference;  // x, y, heading
  Eigen::Vector3d pose;
  double v_mps, omega_radps, reference_omega_radps;
  WheelSpeeds wheels;
  double heading_error_rad;
};

// The signals the simulator can feed a controller, mapped onto the spec's inputs by their roles.
// Throws SpecError when an input has no role the simulator knows.
struct ControllerInputMap {
  int heading_error_index = -1, velocity_index = -1, input_count = 0;
  static ControllerInputMap from_spec(const Spec& spec);
};

// The control periods a run takes: the path's length over speed * period, rounded up (a period
// ending within 1e-9 of the end starts no other). A double, so that a command can compare it with
// its limit (--max-steps) before any run starts.
inline double planned_step_count(const ReferencePath& path, double speed_mps, double period_s) {
  return std::ceil(path.length_m() / (speed_mps * period_s) - 1e-9);
}
// The same as a count the loop can run: throws std::invalid_argument when it is less than one
// period (nothing would be measured) or more than kMaxStepsPerRun, where converting it was
// undefined (a 1e-300 m/s run took 0 steps and reported every RMSE as 0).
inline constexpr double kMaxStepsPerRun = 1e15;
long checked_step_count(const ReferencePath& path, double speed_mps, double period_s);

// Runs one closed loop. `controller(const double* inputs)` returns the output in the spec's
// units; it is called once per control period.
template <class Controller>
TrackingMetrics simulate(const Spec& spec, const Controller& controller, const ReferencePath& path,
                         const SimulationOptions& options, std::vector<TraceSample>* trace = nullptr);

// Mean and standard deviation of each metric over trials.
struct TrialStatistics {
  TrackingMetrics mean, spread;
  int trials = 0, diverged = 0;
};
TrialStatistics summarize(const std::vector<TrackingMetrics>& runs);

}  // namespace flcgen

#include "simulator/simulator_loop.hpp"
