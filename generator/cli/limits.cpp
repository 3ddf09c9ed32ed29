#include "cli/limits.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/number_format.hpp"
#include "simulator/path.hpp"
#include "simulator/simulator.hpp"

namespace flcgen {
namespace {

// Six significant digits: a path's length, not the bits of its double.
std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// A count in full while it reads as one, else in three digits ("4.04e+303").
std::string count_text(double count) {
  char text[48];
  std::snprintf(text, sizeof text, count < 1e15 ? "%.0f" : "%.3g", count);
  return text;
}

}  // namespace

void check_speeds(const std::vector<double>& speeds_mps) {
  for (double v : speeds_mps)
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument("--speeds: expected positive speeds in m/s, got " + format_number(v));
}

void check_run_lengths(const std::vector<Scenario>& scenarios, const std::vector<double>& speeds_mps, double period_s,
                       long max_steps) {
  for (const Scenario& scenario : scenarios)
    for (double speed : speeds_mps) {
      const double steps = planned_step_count(scenario.path, speed, period_s);
      const std::string run = scenario.source_path + ": a run at " + format_number(speed) + " m/s over the path's " +
                              short_number(scenario.path.length_m()) + " m takes ";
      if (!(steps >= 1.0))
        throw std::invalid_argument(run + "less than one control period of " + format_number(period_s) +
                                    " s; nothing would be measured");
      if (!(steps <= static_cast<double>(max_steps)))
        throw std::invalid_argument(run + count_text(steps) + " control periods of " + format_number(period_s) +
                                    " s, more than the limit of " + std::to_string(max_steps) +
                                    " (raise it with --max-steps)");
    }
}

void check_loop_length(const std::string& loop_path, double duration_s, double period_s, long max_steps) {
  const double steps = std::round(duration_s / period_s);
  if (!(steps <= static_cast<double>(max_steps)))
    throw std::invalid_argument(loop_path + ": a run of " + short_number(duration_s) + " s takes " + count_text(steps) +
                                " control periods of " + format_number(period_s) + " s, more than the limit of " +
                                std::to_string(max_steps) + " (raise it with --max-steps)");
}

void check_grid_size(int points_per_input, size_t inputs, long max_points) {
  const double points = std::pow(static_cast<double>(points_per_input), static_cast<double>(inputs));
  if (points > static_cast<double>(max_points))
    throw std::invalid_argument("eval: --grid " + std::to_string(points_per_input) + " on " + std::to_string(inputs) +
                                " inputs is " + count_text(points) + " points, more than the limit of " +
                                std::to_string(max_points) + " (raise it with --max-points)");
}

}  // namespace flcgen
