// Performance of one closed-loop run, computed as the run goes (no trace needed).
//
// The samples are t_k = k T, k = 0 .. N-1, with the error e_k = r_k - y_k of the tracked output
// (the plant's true output, noise-free, with any output disturbance) against the reference.
// Integrals are rectangle sums over the samples, each standing for its period [t_k, t_k + T):
//
//   rmse = sqrt(sum e_k^2 / N)      iae = sum |e_k| T      ise = sum e_k^2 T
//   itae = sum t_k |e_k| T          control_effort = sum_{k >= 1} sum_i |u_k,i - u_k-1,i|
//
// The step-response figures compare the output with the step from its value y_s at the step
// time t_s (the first sample at or after it) to the reference's final value r_f (its value at
// the last sample), Delta = r_f - y_s; crossings are interpolated linearly between samples:
//
//   overshoot_pct       100 * max(0, max_k sign(Delta) (y_k - r_f)) / |Delta|
//   rise_time_s         from the first crossing of y_s + 10% Delta to the first of y_s + 90% Delta
//   settling_time_s     from t_s to the last entry into the band |y - r_f| <= 2% |Delta|
//   steady_state_error  |mean of e_k over the last 10% of the samples| (at least one sample)
//
// They are NaN when there is no step (|Delta| <= 1e-12 (1 + |r_f|)). A response that never
// reaches 90% or never stays in the band reports the time to the end of the run instead, and
// `risen` or `settled` false: a finite figure an optimiser can still improve on.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "plant/plant.hpp"

namespace flcgen::sim {

// The figure an objective takes for a run that diverged or a metric that is not defined; the
// same value as the tuner's kDivergencePenalty, so the two kinds of objective compare.
inline constexpr double kMetricPenalty = 1000.0;

enum class MetricId {
  kRmse, kIae, kIse, kItae, kOvershootPct, kRiseTimeS, kSettlingTimeS, kSteadyStateError, kControlEffort,
  kConstraintViolations, kConstraintViolationTimeS,
};
inline constexpr int kMetricCount = 11;

// The snake_case names of the CLI contract ("rmse", "overshoot_pct", ...).
const char* metric_name(MetricId id);
std::optional<MetricId> metric_from_name(const std::string& name);

struct MetricOptions {
  double step_time_s = 0.0;
  double settling_band = 0.02;  // fraction of |Delta|
  double rise_low = 0.1, rise_high = 0.9;
  double steady_state_fraction = 0.1;  // of the samples, at the end of the run
};

struct RunMetrics {
  double rmse = 0, iae = 0, ise = 0, itae = 0;
  double overshoot_pct = std::numeric_limits<double>::quiet_NaN();
  double rise_time_s = std::numeric_limits<double>::quiet_NaN();
  double settling_time_s = std::numeric_limits<double>::quiet_NaN();
  double steady_state_error = 0;
  double control_effort = 0;
  long constraint_violations = 0;  // samples at which an input command or a tracked output is out of its limits
  double constraint_violation_time_s = 0;

  bool step_defined = false, risen = false, settled = false;
  long samples = 0;
  double duration_s = 0;  // samples * T

  bool diverged = false;
  double divergence_time_s = std::numeric_limits<double>::quiet_NaN();
  Divergence divergence;
  std::string divergence_reason;  // e.g. "state 'theta' = 1.62 left its bound"

  double value(MetricId id) const;
  // What an objective should use: value(id), or kMetricPenalty when the run diverged or the
  // metric is not defined (NaN), so an optimiser never sees NaN or infinity.
  double objective_value(MetricId id) const;
};

class MetricsAccumulator {
 public:
  // planned_samples: how many samples the run will have if it does not diverge (the steady-state
  // window is the last part of them); final_reference: r_f.
  MetricsAccumulator(const MetricOptions& options, double period_s, long planned_samples, double final_reference);

  // Sample k (consecutive from 0): reference, tracked output, the commands given at it and
  // whether any constraint was violated there.
  void add(double reference, double output, const InputVector& command, bool violation) {
    add(reference, output, command.data(), static_cast<int>(command.size()), violation);
  }
  void add(double reference, double output, const double* command, int inputs, bool violation) {
    const double t = static_cast<double>(samples_) * period_s_;
    const double e = reference - output, abs_e = std::abs(e);
    sum_abs_ += abs_e;
    sum_sq_ += e * e;
    sum_t_abs_ += t * abs_e;
    if (samples_ > 0)
      for (int i = 0; i < inputs; ++i) effort_ += std::abs(command[i] - previous_command_[i]);
    for (int i = 0; i < inputs; ++i) previous_command_[i] = command[i];
    if (violation) ++violations_;
    if (samples_ >= steady_state_start_) {
      steady_sum_ += e;
      ++steady_count_;
    }
    if (t + kTimeTolerance >= step_time_s_) add_step_sample(t, output);
    ++samples_;
  }

  RunMetrics finish() const;
  // The same, for a run that stopped at the present sample because the plant diverged.
  RunMetrics finish_diverged(const Divergence& divergence, std::string reason) const;

 private:
  static constexpr double kTimeTolerance = 1e-9;
  void add_step_sample(double t, double y);

  MetricOptions options_;
  double period_s_, final_reference_, step_time_s_;
  long steady_state_start_;
  long samples_ = 0, violations_ = 0, steady_count_ = 0;
  double sum_abs_ = 0, sum_sq_ = 0, sum_t_abs_ = 0, effort_ = 0, steady_sum_ = 0;
  double previous_command_[kMaxInputs] = {};

  // Step response, from the first sample at or after the step time.
  bool have_start_ = false;
  double start_value_ = 0, delta_ = 0, direction_ = 0;
  double max_excursion_ = 0;  // sign(Delta) (y - r_f), at most
  double previous_t_ = 0, previous_progress_ = 0, previous_offset_ = 0;
  double t_low_ = -1, t_high_ = -1;  // first crossings, -1 until crossed
  bool outside_band_ = true;
  double band_entry_t_ = 0;  // the last entry into the band (valid when !outside_band_)
};

}  // namespace flcgen::sim
