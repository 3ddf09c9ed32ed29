// The NLopt driver: a global stage over the whole box, then a local polish from the best point.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "optimizer/objective.hpp"
#include "optimizer/parameter_coding.hpp"

namespace flcgen {

struct TunerOptions {
  std::string algorithm;  // "GLOBAL+LOCAL", "GLOBAL" or "LOCAL"
  int max_evals = 3000;
  double max_time_s = 0.0;  // 0: none. A wall-time budget makes the result depend on the machine.
  double local_fraction = 0.3;
  unsigned seed = 1;
  const std::atomic<bool>* stop_requested = nullptr;  // set by a SIGINT handler
  // Called after every evaluation (for the progress line); not part of the result.
  std::function<void(int evaluations, double best)> on_evaluation;
};

struct TunerResult {
  std::vector<double> best_x;
  double best_value = 0.0;
  double initial_value = 0.0;
  int evaluations = 0;
  std::string stopped_by;  // "max_evals", "max_time", "converged", "interrupted"
  // (evaluation number, best value so far) at every improvement.
  std::vector<std::pair<int, double>> history;
};

TunerResult run_tuner(const ParameterCoding& coding, const Objective& objective, const TunerOptions& options);

// The same driver over any box-bounded objective (a loop file's gains: simulation/loop): the
// sequence of points it tries depends only on the box, the values it is given and the options.
struct TuningBox {
  std::vector<double> lower, upper, initial;
};
TunerResult run_tuner(const TuningBox& box, const std::function<double(const std::vector<double>&)>& objective,
                      const TunerOptions& options);

}  // namespace flcgen
