#include "metrics/metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace flcgen::sim {
namespace {

constexpr std::array<const char*, kMetricCount> kNames = {
    "rmse", "iae", "ise", "itae", "overshoot_pct", "rise_time_s", "settling_time_s", "steady_state_error",
    "control_effort", "constraint_violations", "constraint_violation_time_s"};

// The time at which a quantity going from a (at ta) to b (at tb) reaches level, linearly.
double crossing(double ta, double a, double tb, double b, double level) {
  if (b == a) return tb;
  return ta + (level - a) / (b - a) * (tb - ta);
}

}  // namespace

const char* metric_name(MetricId id) { return kNames[static_cast<size_t>(id)]; }

std::optional<MetricId> metric_from_name(const std::string& name) {
  for (size_t i = 0; i < kNames.size(); ++i)
    if (name == kNames[i]) return static_cast<MetricId>(i);
  return std::nullopt;
}

double RunMetrics::value(MetricId id) const {
  switch (id) {
    case MetricId::kRmse: return rmse;
    case MetricId::kIae: return iae;
    case MetricId::kIse: return ise;
    case MetricId::kItae: return itae;
    case MetricId::kOvershootPct: return overshoot_pct;
    case MetricId::kRiseTimeS: return rise_time_s;
    case MetricId::kSettlingTimeS: return settling_time_s;
    case MetricId::kSteadyStateError: return steady_state_error;
    case MetricId::kControlEffort: return control_effort;
    case MetricId::kConstraintViolations: return static_cast<double>(constraint_violations);
    case MetricId::kConstraintViolationTimeS: return constraint_violation_time_s;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double RunMetrics::objective_value(MetricId id) const {
  const double v = value(id);
  return diverged || !std::isfinite(v) ? kMetricPenalty : v;
}

MetricsAccumulator::MetricsAccumulator(const MetricOptions& options, double period_s, long planned_samples,
                                       double final_reference)
    : options_(options),
      period_s_(period_s),
      final_reference_(final_reference),
      step_time_s_(options.step_time_s) {
  const long window = std::max(1L, std::lround(options.steady_state_fraction * static_cast<double>(planned_samples)));
  steady_state_start_ = std::max(0L, planned_samples - window);
}

void MetricsAccumulator::add_step_sample(double t, double y) {
  if (!have_start_) {
    have_start_ = true;
    start_value_ = y;
    delta_ = final_reference_ - y;
    direction_ = delta_ > 0 ? 1.0 : -1.0;
    if (!(std::abs(delta_) > 1e-12 * (1.0 + std::abs(final_reference_)))) delta_ = 0.0;
    previous_t_ = t;
    previous_progress_ = 0.0;
    previous_offset_ = 1.0;
    max_excursion_ = direction_ * (y - final_reference_);
    outside_band_ = true;
    return;
  }
  if (delta_ == 0.0) return;
  const double magnitude = std::abs(delta_);
  const double progress = direction_ * (y - start_value_) / magnitude;
  const double offset = std::abs(y - final_reference_) / magnitude;
  max_excursion_ = std::max(max_excursion_, direction_ * (y - final_reference_));
  if (t_low_ < 0 && progress >= options_.rise_low)
    t_low_ = crossing(previous_t_, previous_progress_, t, progress, options_.rise_low);
  if (t_high_ < 0 && progress >= options_.rise_high)
    t_high_ = crossing(previous_t_, previous_progress_, t, progress, options_.rise_high);
  const bool inside = offset <= options_.settling_band;
  if (inside && outside_band_) band_entry_t_ = crossing(previous_t_, previous_offset_, t, offset, options_.settling_band);
  outside_band_ = !inside;
  previous_t_ = t;
  previous_progress_ = progress;
  previous_offset_ = offset;
}

RunMetrics MetricsAccumulator::finish() const {
  RunMetrics m;
  const double n = static_cast<double>(std::max(samples_, 1L));
  m.samples = samples_;
  m.duration_s = static_cast<double>(samples_) * period_s_;
  m.rmse = std::sqrt(sum_sq_ / n);
  m.iae = sum_abs_ * period_s_;
  m.ise = sum_sq_ * period_s_;
  m.itae = sum_t_abs_ * period_s_;
  m.control_effort = effort_;
  m.constraint_violations = violations_;
  m.constraint_violation_time_s = static_cast<double>(violations_) * period_s_;
  m.steady_state_error = steady_count_ > 0 ? std::abs(steady_sum_ / static_cast<double>(steady_count_))
                                           : std::numeric_limits<double>::quiet_NaN();
  m.step_defined = have_start_ && delta_ != 0.0;
  if (m.step_defined) {
    const double t_s = step_time_s_;
    m.overshoot_pct = 100.0 * std::max(0.0, max_excursion_) / std::abs(delta_);
    m.risen = t_high_ >= 0;
    m.rise_time_s = m.risen ? t_high_ - t_low_ : m.duration_s - (t_low_ >= 0 ? t_low_ : t_s);
    m.settled = !outside_band_;
    m.settling_time_s = m.settled ? std::max(0.0, band_entry_t_ - t_s) : m.duration_s - t_s;
  }
  return m;
}

RunMetrics MetricsAccumulator::finish_diverged(const Divergence& divergence, std::string reason) const {
  RunMetrics m = finish();
  m.diverged = true;
  m.divergence_time_s = static_cast<double>(samples_) * period_s_;
  m.divergence = divergence;
  m.divergence_reason = std::move(reason);
  return m;
}

}  // namespace flcgen::sim
