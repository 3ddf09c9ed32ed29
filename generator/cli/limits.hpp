// What a command checks before it starts: every run has a bounded cost, refused up front with the
// figure, the limit and the flag that raises it (docs/hardening.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace flcgen {

struct Scenario;

inline constexpr long kDefaultMaxSteps = 1'000'000;       // control periods per simulated run: --max-steps
inline constexpr long kDefaultMaxGridPoints = 1'000'000;  // points of `eval --grid`: --max-points

// Throws std::invalid_argument when a speed is not a positive finite number of m/s.
void check_speeds(const std::vector<double>& speeds_mps);

// Throws std::invalid_argument, naming the scenario file, the speed, the path's length, the run's
// control periods and the limit, when a run of a scenario at a speed would take less than one
// period or more than max_steps.
void check_run_lengths(const std::vector<Scenario>& scenarios, const std::vector<double>& speeds_mps, double period_s,
                       long max_steps);

// Throws std::invalid_argument, naming the loop file, the duration, the run's control periods
// and the limit, when a loop file's run would take more than max_steps periods.
void check_loop_length(const std::string& loop_path, double duration_s, double period_s, long max_steps);

// Throws std::invalid_argument when `--grid points_per_input` over `inputs` inputs is more than
// max_points points.
void check_grid_size(int points_per_input, size_t inputs, long max_points);

}  // namespace flcgen
