// Verify steps 3 and 4: how far the fixed-point controller is from the float one, open loop (a
// dense grid of input codes) and closed loop (the simulator with each controller).
#pragma once

#include <vector>

#include "fixed_point/resolved_model.hpp"
#include "simulator/experiment.hpp"
#include "simulator/path.hpp"

namespace flcgen {

struct ErrorFigures {
  double max_abs = 0, rmse = 0;  // physical units
  double max_lsb = 0, rmse_lsb = 0;
};

struct OpenLoopAccuracy {
  long points = 0;
  // Against the float engine on the quantized spec at the quantized inputs: the table and the
  // arithmetic alone ("beyond quantization").
  ErrorFigures omega, wheel_left, wheel_right;
  // Against the spec as written, at the same points: adds the quantization of breakpoints.
  ErrorFigures omega_vs_spec;
};

// Every knot and its neighbours, plus a uniform grid of about grid_points per axis.
OpenLoopAccuracy open_loop_accuracy(const ResolvedModel& model, const Spec& spec, int grid_points = 1001);

// One output of a controller without kinematics: against the float engine on that output's
// quantized controller, and against the spec as written.
struct OutputAccuracy {
  std::string name, unit;
  long points = 0;
  ErrorFigures error, error_vs_spec;
};

// Every output, on the grid of open_loop_accuracy.
std::vector<OutputAccuracy> output_accuracy(const ResolvedModel& model, const Spec& spec, int grid_points = 1001);

struct ClosedLoopRow {
  std::string scenario;
  double speed_mps;
  TrackingMetrics float_metrics, fixed_metrics;
  double worst_relative_difference;  // over x, y, omega RMSE
  double worst_absolute_difference_m;  // position RMSE difference
  bool within_goal;  // each RMSE within 1% relative or 0.5 mm (0.5 mrad/s for omega), whichever is larger
};

std::vector<ClosedLoopRow> closed_loop_comparison(const ResolvedModel& model, const Spec& spec,
                                                  const std::vector<Scenario>& scenarios,
                                                  const std::vector<double>& speeds, int threads);

// The fixed-point controller as the simulator's controller: inputs rounded to their codes, the
// omega code converted back to the output's unit.
class FixedSimulationController {
 public:
  explicit FixedSimulationController(const ResolvedModel& model);
  double operator()(const double* inputs) const;

 private:
  const ResolvedModel& model_;
  FixedController fixed_;
};

}  // namespace flcgen
