// One closed-loop run of any plant with any controller:
//
//   for k = 0 .. N-1 (t_k = k T):
//     observe the plant (with the output disturbances at t_k)
//     stop if it diverged: non-finite state or output, a state out of its bound
//     u_k = controller(r_k, measured outputs, t_k)
//     metrics, trace; hold u_k (plus the input disturbances) and step the plant to t_k+1
//
// The controller is any callable (double reference, const OutputVector& measured, double t_s)
// returning the plant's inputs, as an InputVector or, for a one-input plant, a double. The loop
// is a template so the call inlines; the step allocates nothing (the trace, when asked for, is
// reserved for the whole run before it starts). Same arguments, same result, on any thread.
#pragma once

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "metrics/metrics.hpp"
#include "plant/plant.hpp"
#include "signal/signal.hpp"

namespace flcgen::sim {

struct Disturbance {
  enum class Target { kInput, kOutput };
  Target target = Target::kInput;
  int channel = 0;  // the plant input (a load after its actuator) or output (before its sensor)
  Signal signal;
};

struct OutputLimit {
  int output = 0;
  double min = -std::numeric_limits<double>::infinity(), max = std::numeric_limits<double>::infinity();
};

struct LoopOptions {
  double duration_s = 10.0;  // N = round(duration / T) samples
  int tracked_output = 0;    // the output the reference is for
  MetricOptions metrics;     // its step_time_s is taken from a step reference unless set here
  std::optional<double> step_time_s;
  std::vector<OutputLimit> output_limits;  // leaving them counts as a constraint violation
  bool record_trace = false;
  std::uint64_t seed = 1;  // the noise of the reference and the disturbances: streams of (seed, variant)
  int variant = 0;
  std::optional<StateVector> initial_state;  // else the plant's own
};

// Every sample of a run, column-wise per row: t, r, true outputs, measured outputs, commands,
// applied inputs (after dead time, limits and load).
class Trace {
 public:
  void start(int outputs, int inputs, long rows);
  void add(double t, double reference, const OutputVector& true_outputs, const OutputVector& measured,
           const InputVector& command, const InputVector& applied);

  long rows() const { return rows_; }
  double t_s(long k) const { return at(k, 0); }
  double reference(long k) const { return at(k, 1); }
  double output(long k, int i) const { return at(k, 2 + i); }
  double measured(long k, int i) const { return at(k, 2 + outputs_ + i); }
  double command(long k, int i) const { return at(k, 2 + 2 * outputs_ + i); }
  double applied(long k, int i) const { return at(k, 2 + 2 * outputs_ + inputs_ + i); }
  // t_s, reference, then <output>, <output>_measured, <input>, <input>_applied.
  std::vector<std::string> column_names(const PlantSignature& signature) const;

 private:
  double at(long k, int column) const { return data_[static_cast<size_t>(k * width_ + column)]; }
  int outputs_ = 0, inputs_ = 0;
  long width_ = 0, rows_ = 0;
  std::vector<double> data_;
};

struct LoopResult {
  RunMetrics metrics;
  Trace trace;
};

inline long sample_count(double duration_s, double period_s) {
  return std::max(0L, std::lround(duration_s / period_s));
}

namespace detail {
void check_loop(const Plant& plant, const std::vector<Disturbance>& disturbances, const LoopOptions& options);
bool outputs_violate(const OutputVector& y, const std::vector<OutputLimit>& limits);
bool commands_violate(const InputVector& u, const std::vector<ActuatorLimits>& actuators);
std::string describe_command(const InputVector& u, const PlantSignature& signature);
// A plain loop: Eigen's vectorised sum over a vector of runtime size below its maximum makes GCC
// 12 warn (-Warray-bounds) about packet loads it never executes.
inline bool all_finite(const InputVector& u) {
  double sum = 0.0;
  for (int i = 0; i < u.size(); ++i) sum += u[i];
  return std::isfinite(sum);
}
}  // namespace detail

template <class Controller>
LoopResult run_loop(Plant& plant, const Signal& reference, const std::vector<Disturbance>& disturbances,
                    Controller&& controller, const LoopOptions& options) {
  detail::check_loop(plant, disturbances, options);
  const double period = plant.period_s();
  const long samples = sample_count(options.duration_s, period);
  const int tracked = options.tracked_output;

  MetricOptions metric_options = options.metrics;
  if (options.step_time_s) metric_options.step_time_s = *options.step_time_s;
  else if (reference.is_step()) metric_options.step_time_s = reference.components()[0].at_s;
  const double final_reference = reference.mean_at(static_cast<double>(std::max(samples - 1, 0L)) * period);
  MetricsAccumulator metrics(metric_options, period, samples, final_reference);

  // Every allocation of the run happens here, before the first step.
  Signal::Sampler reference_sampler(reference, stream_seed(options.seed, options.variant, Stream::kSignalNoise));
  std::vector<Signal::Sampler> samplers;
  samplers.reserve(disturbances.size());
  bool any_input = false, any_output = false;
  for (size_t i = 0; i < disturbances.size(); ++i) {
    samplers.emplace_back(disturbances[i].signal,
                          stream_seed(options.seed, options.variant, Stream::kSignalNoise, static_cast<int>(i) + 1));
    (disturbances[i].target == Disturbance::Target::kInput ? any_input : any_output) = true;
  }
  OutputVector output_disturbance = OutputVector::Zero(plant.output_count());
  OutputVector true_outputs, measured_outputs;
  InputVector command = InputVector::Zero(plant.input_count());
  using Returned = std::decay_t<decltype(controller(0.0, plant.outputs(), 0.0))>;
  if constexpr (std::is_convertible_v<Returned, double>)
    if (plant.input_count() != 1)
      throw std::invalid_argument("the controller returns one value; the plant has " +
                                  std::to_string(plant.input_count()) + " inputs");
  InputVector load = InputVector::Zero(plant.input_count());
  LoopResult result;
  if (options.record_trace) result.trace.start(plant.output_count(), plant.input_count(), samples);
  const bool check_commands = [&] {
    for (const ActuatorLimits& a : plant.actuators())
      if (std::isfinite(a.min) || std::isfinite(a.max)) return true;
    return false;
  }();

  if (options.initial_state) plant.reset(*options.initial_state);
  else plant.reset();

  for (long k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * period;
    if (any_output) {
      output_disturbance.setZero();
      for (size_t i = 0; i < disturbances.size(); ++i)
        if (disturbances[i].target == Disturbance::Target::kOutput)
          output_disturbance[disturbances[i].channel] += samplers[i](t);
    }
    plant.observe(any_output ? &output_disturbance : nullptr);
    if (const Divergence divergence = plant.check_divergence()) {
      result.metrics = metrics.finish_diverged(divergence, describe(divergence, plant.signature()));
      return result;
    }
    const double r = reference_sampler(t);
    if constexpr (std::is_convertible_v<Returned, double>) {
      command[0] = controller(r, plant.outputs(), t);
    } else {
      command = controller(r, plant.outputs(), t);
      if (command.size() != plant.input_count())
        throw std::invalid_argument("the controller returned " + std::to_string(command.size()) +
                                    " inputs; the plant has " + std::to_string(plant.input_count()));
    }
    if (!detail::all_finite(command)) {
      Divergence divergence{DivergenceKind::kNonFiniteCommand, -1, std::numeric_limits<double>::quiet_NaN()};
      result.metrics = metrics.finish_diverged(divergence, detail::describe_command(command, plant.signature()));
      return result;
    }
    const bool violation = (check_commands && detail::commands_violate(command, plant.actuators())) ||
                           (!options.output_limits.empty() && detail::outputs_violate(plant.true_outputs(), options.output_limits));
    metrics.add(r, plant.true_outputs()[tracked], command, violation);
    if (options.record_trace) {  // the outputs are valid until the step
      true_outputs = plant.true_outputs();
      measured_outputs = plant.outputs();
    }
    plant.set_inputs(command);
    if (any_input) {
      load.setZero();
      for (size_t i = 0; i < disturbances.size(); ++i)
        if (disturbances[i].target == Disturbance::Target::kInput) load[disturbances[i].channel] += samplers[i](t);
      plant.set_input_disturbance(load);
    }
    plant.step();
    if (options.record_trace) result.trace.add(t, r, true_outputs, measured_outputs, command, plant.applied_inputs());
  }
  result.metrics = metrics.finish();
  return result;
}

}  // namespace flcgen::sim
