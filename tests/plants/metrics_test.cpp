// Each metric on a case whose value is known exactly.
#include <cmath>

#include <gtest/gtest.h>

#include "metrics/metrics.hpp"

namespace flcgen::sim {
namespace {

const InputVector kNoCommand = InputVector::Zero(1);

// y = 1 - e^{-t/tau} sampled every T for `duration`, reference 1 from t = 0.
RunMetrics first_order(double tau, double T, double duration, double gain = 1.0) {
  const long n = std::lround(duration / T);
  MetricsAccumulator acc({}, T, n, 1.0);
  for (long k = 0; k < n; ++k) acc.add(1.0, gain * (1.0 - std::exp(-k * T / tau)), kNoCommand, false);
  return acc.finish();
}

TEST(Metrics, FirstOrderStepResponse) {
  const double tau = 0.5, T = 1e-4, duration = 10.0;
  const RunMetrics m = first_order(tau, T, duration);
  ASSERT_TRUE(m.step_defined);
  EXPECT_TRUE(m.risen);
  EXPECT_TRUE(m.settled);
  // Crossings are interpolated linearly: the error is O(T^2 / tau).
  EXPECT_NEAR(m.rise_time_s, tau * std::log(9.0), 1e-7);
  EXPECT_NEAR(m.settling_time_s, tau * std::log(50.0), 1e-7);
  EXPECT_DOUBLE_EQ(m.overshoot_pct, 0.0);
  // e_k = q^k with q = e^{-T/tau}: the sums are geometric series, exactly.
  const double q = std::exp(-T / tau);
  const long n = m.samples;
  const double geometric = (1 - std::pow(q, n)) / (1 - q), geometric_sq = (1 - std::pow(q, 2 * n)) / (1 - q * q);
  EXPECT_NEAR(m.iae, T * geometric, 1e-10);
  EXPECT_NEAR(m.ise, T * geometric_sq, 1e-10);
  EXPECT_NEAR(m.rmse, std::sqrt(geometric_sq / n), 1e-12);
  // sum k q^k = q (1 - (n+1) q^n + n q^{n+1}) / (1 - q)^2
  const double weighted = q * (1 - (n + 1) * std::pow(q, n) + n * std::pow(q, n + 1)) / ((1 - q) * (1 - q));
  EXPECT_NEAR(m.itae, T * T * weighted, 1e-10);
  // And the continuous values they approximate: tau, tau / 2, tau^2.
  EXPECT_NEAR(m.iae, tau, T);
  EXPECT_NEAR(m.ise, tau / 2, T);
  EXPECT_NEAR(m.itae, tau * tau, 1e-4);
  EXPECT_NEAR(m.steady_state_error, 0.0, 1e-8);
  EXPECT_EQ(m.samples, 100000);
}

TEST(Metrics, SteadyStateErrorOfALowGain) {
  const RunMetrics m = first_order(0.2, 1e-3, 10.0, 0.8);
  EXPECT_NEAR(m.steady_state_error, 0.2, 1e-12);
  // Relative to the set-point, a response that ends 20% short never rises to 90% nor settles.
  EXPECT_FALSE(m.risen);
  EXPECT_FALSE(m.settled);
  EXPECT_NEAR(m.settling_time_s, 10.0, 1e-12);
  EXPECT_NEAR(m.rise_time_s, 10.0 - 0.2 * std::log(0.8 / 0.7), 1e-6);  // from the 10% crossing to the end
}

TEST(Metrics, UnderdampedOvershoot) {
  // Second order: overshoot 100 e^{-zeta pi / sqrt(1 - zeta^2)}, peak at pi / wd.
  const double w = 5.0, zeta = 0.25, T = 1e-4;
  const double wd = w * std::sqrt(1 - zeta * zeta), phi = zeta / std::sqrt(1 - zeta * zeta);
  const long n = std::lround(8.0 / T);
  MetricsAccumulator acc({}, T, n, 1.0);
  for (long k = 0; k < n; ++k) {
    const double t = k * T;
    acc.add(1.0, 1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + phi * std::sin(wd * t)), kNoCommand, false);
  }
  const RunMetrics m = acc.finish();
  EXPECT_NEAR(m.overshoot_pct, 100 * std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)), 1e-4);
  EXPECT_TRUE(m.settled);
  // The 2% settling time: the last time the envelope-bounded response leaves the band, between
  // the classic estimate 4 / (zeta w) = 3.2 s and the envelope's own ln(50 / sqrt(1 - zeta^2)) / (zeta w).
  EXPECT_GT(m.settling_time_s, 2.5);
  EXPECT_LT(m.settling_time_s, std::log(50 / std::sqrt(1 - zeta * zeta)) / (zeta * w));
}

TEST(Metrics, StepTimeShiftsTheStepFigures) {
  // Output 0 until 2 s, then a first-order rise: the same rise and settling as from 0.
  const double tau = 0.5, T = 1e-3;
  const long n = 10000;
  MetricOptions options;
  options.step_time_s = 2.0;
  MetricsAccumulator acc(options, T, n, 1.0);
  for (long k = 0; k < n; ++k) {
    const double t = k * T;
    acc.add(t >= 2.0 ? 1.0 : 0.0, t >= 2.0 ? 1 - std::exp(-(t - 2.0) / tau) : 0.0, kNoCommand, false);
  }
  const RunMetrics m = acc.finish();
  EXPECT_NEAR(m.rise_time_s, tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(m.settling_time_s, tau * std::log(50.0), 1e-6);
}

TEST(Metrics, DownwardStep) {
  const double T = 1e-3;
  const long n = 5000;
  MetricsAccumulator acc({}, T, n, -2.0);
  for (long k = 0; k < n; ++k) acc.add(-2.0, 3.0 - 5.0 * (1 - std::exp(-k * T / 0.25)), kNoCommand, false);
  const RunMetrics m = acc.finish();
  EXPECT_NEAR(m.rise_time_s, 0.25 * std::log(9.0), 1e-6);
  EXPECT_NEAR(m.settling_time_s, 0.25 * std::log(50.0), 1e-6);
}

TEST(Metrics, NoStepMeansNoStepFigures) {
  MetricsAccumulator acc({}, 0.01, 100, 0.0);
  for (int k = 0; k < 100; ++k) acc.add(0.0, 0.01 * std::sin(k), kNoCommand, false);
  const RunMetrics m = acc.finish();
  EXPECT_FALSE(m.step_defined);
  EXPECT_TRUE(std::isnan(m.rise_time_s));
  EXPECT_EQ(m.objective_value(MetricId::kRiseTimeS), kMetricPenalty);
  EXPECT_GT(m.rmse, 0.0);
}

TEST(Metrics, ControlEffortAndViolations) {
  const double T = 0.1;
  MetricsAccumulator acc({}, T, 5, 0.0);
  const double commands[][2] = {{1, 0}, {3, -1}, {3, -1}, {-2, 4}, {0, 0}};
  const bool violations[] = {false, true, false, true, true};
  for (int k = 0; k < 5; ++k) {
    InputVector u(2);
    u << commands[k][0], commands[k][1];
    acc.add(0.0, 0.0, u, violations[k]);
  }
  const RunMetrics m = acc.finish();
  // |3-1| + |-1-0| + 0 + |-2-3| + |4+1| + |0+2| + |0-4| = 2 + 1 + 5 + 5 + 2 + 4
  EXPECT_DOUBLE_EQ(m.control_effort, 19.0);
  EXPECT_EQ(m.constraint_violations, 3);
  EXPECT_NEAR(m.constraint_violation_time_s, 0.3, 1e-15);
}

TEST(Metrics, DivergenceGivesThePenaltyAndItsTime) {
  MetricsAccumulator acc({}, 0.01, 1000, 1.0);
  for (int k = 0; k < 250; ++k) acc.add(1.0, 0.5, kNoCommand, false);
  const RunMetrics m = acc.finish_diverged({DivergenceKind::kStateBound, 0, 9.0}, "state 'x' = 9 left its bound");
  EXPECT_TRUE(m.diverged);
  EXPECT_NEAR(m.divergence_time_s, 2.5, 1e-12);
  EXPECT_EQ(m.objective_value(MetricId::kRmse), kMetricPenalty);
  EXPECT_DOUBLE_EQ(m.value(MetricId::kRmse), 0.5);
  EXPECT_EQ(m.divergence_reason, "state 'x' = 9 left its bound");
}

TEST(Metrics, NamesAreTheCliContract) {
  const char* expected[] = {"rmse", "iae", "ise", "itae", "overshoot_pct", "rise_time_s", "settling_time_s",
                            "steady_state_error", "control_effort", "constraint_violations",
                            "constraint_violation_time_s"};
  for (int i = 0; i < kMetricCount; ++i) {
    EXPECT_STREQ(metric_name(static_cast<MetricId>(i)), expected[i]);
    EXPECT_EQ(metric_from_name(expected[i]), static_cast<MetricId>(i));
  }
  EXPECT_FALSE(metric_from_name("RMSE").has_value());
}

}  // namespace
}  // namespace flcgen::sim
