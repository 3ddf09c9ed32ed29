// The generic closed loop: PID on linear and nonlinear plants, disturbances, divergence,
// determinism.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/parallel.hpp"
#include "control/pid.hpp"
#include "loop/closed_loop.hpp"
#include "plant/ode.hpp"
#include "plant/state_space.hpp"

namespace flcgen::sim {
namespace {

std::unique_ptr<StateSpacePlant> first_order(double K, double tau, double T, const PlantOptions& options = {}) {
  Eigen::MatrixXd A(1, 1), B(1, 1), C(1, 1), D = Eigen::MatrixXd::Zero(1, 1);
  A << -1.0 / tau;
  B << K / tau;
  C << 1.0;
  return std::make_unique<StateSpacePlant>(ContinuousStateSpace{A, B, C, D}, default_signature(1, 1, 1), options, T);
}

TEST(ClosedLoop, OpenLoopFirstOrderGivesTheAnalyticMetrics) {
  // A "controller" that applies the reference: the plant's own step response.
  const double tau = 0.5, T = 1e-3;
  auto plant = first_order(1.0, tau, T);
  LoopOptions options;
  options.duration_s = 10.0;
  const LoopResult result = run_loop(*plant, Signal::step(0.0, 0.0, 1.0), {},
                                     [](double r, const OutputVector&, double) { return r; }, options);
  EXPECT_EQ(result.metrics.samples, 10000);
  EXPECT_NEAR(result.metrics.rise_time_s, tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(result.metrics.settling_time_s, tau * std::log(50.0), 1e-6);
  // e_k = q^k, q = e^{-T/tau}: IAE = T (1 - q^N) / (1 - q).
  const double q = std::exp(-T / tau);
  EXPECT_NEAR(result.metrics.iae, T * (1.0 - std::pow(q, 10000)) / (1.0 - q), 1e-12);
}

TEST(ClosedLoop, PiRemovesTheSteadyStateErrorAndAStepLoad) {
  const double T = 0.01;
  auto plant = first_order(2.0, 0.3, T, {.actuators = {{-5.0, 5.0}}});
  DiscretePid pid({.kp = 1.0, .ki = 4.0, .output_min = -5.0, .output_max = 5.0}, T);
  const std::vector<Disturbance> load = {{Disturbance::Target::kInput, 0, Signal::step(5.0, 0.0, -0.5)}};
  LoopOptions options;
  options.duration_s = 10.0;
  options.record_trace = true;
  const LoopResult result = run_loop(
      *plant, Signal::step(0.5, 0.0, 1.0), load,
      [&](double r, const OutputVector& y, double) { return pid.update(r, y[0]); }, options);
  EXPECT_FALSE(result.metrics.diverged);
  EXPECT_LT(result.metrics.steady_state_error, 1e-4);
  ASSERT_EQ(result.trace.rows(), 1000);
  EXPECT_NEAR(result.trace.output(999, 0), 1.0, 1e-4);
  // The load shows in the applied input from 5 s on: command + (-0.5).
  EXPECT_DOUBLE_EQ(result.trace.applied(600, 0), result.trace.command(600, 0) - 0.5);
  EXPECT_DOUBLE_EQ(result.trace.applied(400, 0), result.trace.command(400, 0));
  // Settled again after the load at 5 s knocked it out of the 2% band; measured from the step
  // at 0.5 s.
  EXPECT_TRUE(result.metrics.settled);
  EXPECT_GT(result.metrics.settling_time_s, 5.0 - 0.5);
  EXPECT_LT(result.metrics.settling_time_s, 9.0);
  EXPECT_EQ(result.trace.column_names(plant->signature()),
            (std::vector<std::string>{"t_s", "reference", "y1", "y1_measured", "u1", "u1_applied"}));
}

TEST(ClosedLoop, DeadTimeShiftsTheResponseByWholePeriods) {
  const double T = 0.01;
  auto fast = first_order(1.0, 0.2, T);
  auto late = first_order(1.0, 0.2, T, {.dead_time = {0, 0.07, true}});
  LoopOptions options;
  options.duration_s = 2.0;
  options.record_trace = true;
  const auto open = [](double r, const OutputVector&, double) { return r; };
  const LoopResult a = run_loop(*fast, Signal::step(0.0, 0.0, 1.0), {}, open, options);
  const LoopResult b = run_loop(*late, Signal::step(0.0, 0.0, 1.0), {}, open, options);
  for (long k = 7; k < 200; ++k) EXPECT_EQ(b.trace.output(k, 0), a.trace.output(k - 7, 0)) << k;
  EXPECT_NEAR(b.metrics.rise_time_s, a.metrics.rise_time_s, 1e-12);
}

TEST(ClosedLoop, OutputDisturbanceIsSeenByTheControllerAndTheMetrics) {
  auto plant = first_order(1.0, 0.2, 0.01);
  const std::vector<Disturbance> offset = {{Disturbance::Target::kOutput, 0, Signal::constant(0.25)}};
  LoopOptions options;
  options.duration_s = 1.0;
  double seen = 0.0;
  const LoopResult r = run_loop(*plant, Signal::constant(0.0), offset,
                                [&](double, const OutputVector& y, double) {
                                  seen = y[0];
                                  return 0.0;
                                },
                                options);
  EXPECT_DOUBLE_EQ(seen, 0.25);
  EXPECT_NEAR(r.metrics.rmse, 0.25, 1e-15);
  EXPECT_NEAR(r.metrics.iae, 0.25, 1e-12);
}

TEST(ClosedLoop, DivergenceIsReportedWithItsTime) {
  // x' = x from 1 in open loop, bound 10: diverges at the first sample with e^{kT} > 10.
  Eigen::MatrixXd A(1, 1), B(1, 1), C(1, 1), D = Eigen::MatrixXd::Zero(1, 1);
  A << 1.0;
  B << 1.0;
  C << 1.0;
  const double T = 0.01;
  StateSpacePlant plant({A, B, C, D}, default_signature(1, 1, 1), {.initial_state = {1.0}, .divergence_bounds = {{0, -10, 10}}}, T);
  LoopOptions options;
  options.duration_s = 5.0;
  const LoopResult r = run_loop(plant, Signal::constant(0.0), {}, [](double, const OutputVector&, double) { return 0.0; }, options);
  EXPECT_TRUE(r.metrics.diverged);
  const long k = static_cast<long>(std::ceil(std::log(10.0) / T));
  EXPECT_NEAR(r.metrics.divergence_time_s, k * T, 1e-12);
  EXPECT_EQ(r.metrics.samples, k);
  EXPECT_EQ(r.metrics.divergence_reason.rfind("state 'x1' = 10.0", 0), 0u) << r.metrics.divergence_reason;
  EXPECT_EQ(r.metrics.objective_value(MetricId::kIae), kMetricPenalty);
}

TEST(ClosedLoop, NanCommandIsDivergenceAtItsSample) {
  auto plant = first_order(1.0, 0.2, 0.01);
  LoopOptions options;
  options.duration_s = 1.0;
  const LoopResult r = run_loop(*plant, Signal::constant(1.0), {},
                                [](double, const OutputVector&, double t) { return t > 0.305 ? std::numeric_limits<double>::quiet_NaN() : 1.0; }, options);
  EXPECT_TRUE(r.metrics.diverged);
  EXPECT_NEAR(r.metrics.divergence_time_s, 0.31, 1e-12);
  EXPECT_EQ(r.metrics.divergence_reason, "the controller's command for input 'u1' is nan");
}

TEST(ClosedLoop, ConstraintViolationsCountCommandsAndOutputs) {
  auto plant = first_order(1.0, 0.1, 0.01, {.actuators = {{-1.0, 1.0}}});
  LoopOptions options;
  options.duration_s = 1.0;
  options.output_limits = {{0, -std::numeric_limits<double>::infinity(), 0.5}};
  // Commands of 2 (out of [-1, 1], applied as 1) at samples 0-2, then 0.8: y_3 = 1 - e^{-0.3},
  // then y_k = 0.8 - (0.8 - y_3) e^{-0.1 (k - 3)}, above the limit 0.5 from sample 9 on.
  const LoopResult r = run_loop(*plant, Signal::constant(0.0), {},
                                [](double, const OutputVector&, double t) { return t < 0.025 ? 2.0 : 0.8; }, options);
  EXPECT_EQ(r.metrics.constraint_violations, 3 + 91);
  EXPECT_NEAR(r.metrics.constraint_violation_time_s, 0.94, 1e-12);
}

TEST(ClosedLoop, PendulumStabilisedByPdOnTheAngleAndRepeatable) {
  OdeModel m;
  m.states = {"x", "v", "theta", "omega"};
  m.inputs = {"F"};
  m.parameters = {{"M", 0.5, 0.05}, {"m", 0.2, 0.05}, {"l", 0.3, 0.05}, {"g", 9.81, 0}};
  m.definitions = {{"s", "sin(theta)"}, {"c", "cos(theta)"}, {"xdd", "(F + m*s*(l*omega^2 - g*c)) / (M + m*s^2)"}};
  m.derivatives = {"v", "xdd", "omega", "(g*s - xdd*c) / l"};
  m.outputs = {{"angle", "theta"}, {"rate", "omega"}};
  const auto run = [&](size_t variant) {
    OdePlant plant(m, {.initial_state = {0, 0, 0.2, 0}, .divergence_bounds = {{2, -1.2, 1.2}}}, 0.01,
                   Variant::trial(3, static_cast<int>(variant)));
    LoopOptions options;
    options.duration_s = 5.0;
    const auto pd = [](double r, const OutputVector& y, double) { return 40.0 * (y[0] - r) + 6.0 * y[1]; };
    return run_loop(plant, Signal::constant(0.0), {}, pd, options).metrics;
  };
  const RunMetrics nominal = run(0);
  EXPECT_FALSE(nominal.diverged);
  EXPECT_LT(nominal.steady_state_error, 1e-3);
  // Without control it falls over, and the run says when.
  OdePlant falling(m, {.initial_state = {0, 0, 0.2, 0}, .divergence_bounds = {{2, -1.2, 1.2}}}, 0.01);
  LoopOptions options;
  options.duration_s = 5.0;
  const RunMetrics fell = run_loop(falling, Signal::constant(0.0), {}, [](double, const OutputVector&, double) { return 0.0; }, options).metrics;
  EXPECT_TRUE(fell.diverged);
  EXPECT_GT(fell.divergence_time_s, 0.3);
  EXPECT_LT(fell.divergence_time_s, 1.5);
  // Eight variants on one and on two threads: identical figures.
  std::vector<double> one(8), two(8);
  parallel_for(8, 1, [&](size_t i) { one[i] = run(i).itae; });
  parallel_for(8, 2, [&](size_t i) { two[i] = run(i).itae; });
  EXPECT_EQ(one, two);
  EXPECT_NE(one[0], one[1]);
}

}  // namespace
}  // namespace flcgen::sim
