#include "loop/wired_controller.hpp"

namespace flcgen::sim {

LoopResult run_pid_loop(const LoopDescription& loop, double period_s, bool record_trace, const Variant& variant) {
  if (!loop.pid) throw std::invalid_argument("the loop file has no `pid:` baseline");
  const auto plant = instantiate(loop.plant, period_s, variant.perturbed ? variant : Variant::nominal(loop.seed, variant.index));
  LoopOptions options;
  options.duration_s = loop.duration_s;
  options.tracked_output = loop.tracked_output;
  options.metrics = loop.metrics;
  options.record_trace = record_trace;
  options.seed = loop.seed;
  options.variant = variant.index;
  DiscretePid pid(loop.pid->settings, period_s);
  pid.reset();
  InputVector command = InputVector::Zero(plant->input_count());
  for (int i = 0; i < plant->input_count() && i < static_cast<int>(loop.plant.options.initial_input.size()); ++i)
    command[i] = loop.plant.options.initial_input[static_cast<size_t>(i)];
  const int input = loop.pid->plant_input, tracked = loop.tracked_output;
  return run_loop(*plant, loop.reference, loop.disturbances,
                  [&](double r, const OutputVector& y, double) {
                    command[input] = pid.update(r, y[tracked]);
                    return command;
                  },
                  options);
}

}  // namespace flcgen::sim
