// What every plant has around its dynamics: actuator limits, dead time, sensors, variants.
#include <cmath>
#include <limits>
#include <numeric>

#include <gtest/gtest.h>

#include "common/parallel.hpp"
#include "plant/ode.hpp"
#include "plant/state_space.hpp"

namespace flcgen::sim {
namespace {

// y = x, x' = u: the integrator shows exactly what the actuator applied.
std::unique_ptr<StateSpacePlant> integrator(const PlantOptions& options, double T = 0.1, const Variant& v = {}) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 1), B = Eigen::MatrixXd::Ones(1, 1), C = Eigen::MatrixXd::Ones(1, 1),
                  D = Eigen::MatrixXd::Zero(1, 1);
  return std::make_unique<StateSpacePlant>(ContinuousStateSpace{A, B, C, D}, default_signature(1, 1, 1), options, T, v);
}

std::vector<double> applied(Plant& plant, const std::vector<double>& commands) {
  plant.reset();
  std::vector<double> out;
  for (double u : commands) {
    plant.set_input(0, u);
    plant.step();
    out.push_back(plant.applied_inputs()[0]);
  }
  return out;
}

TEST(Actuator, SaturationClampsTheCommand) {
  auto plant = integrator({.actuators = {{-1.0, 2.0}}});
  EXPECT_EQ(applied(*plant, {5.0, -3.0, 0.5}), (std::vector<double>{2.0, -1.0, 0.5}));
  EXPECT_NEAR(plant->state()[0], 0.1 * (2.0 - 1.0 + 0.5), 1e-15);
}

TEST(Actuator, RateLimitSlewsAfterSaturation) {
  // At most 5 units/s * 0.1 s = 0.5 per step, towards the clamped command.
  auto plant = integrator({.actuators = {{-1.0, 1.2, 5.0}}});
  const std::vector<double> u = applied(*plant, {10.0, 10.0, 10.0, -10.0});
  ASSERT_EQ(u.size(), 4u);
  EXPECT_DOUBLE_EQ(u[0], 0.5);
  EXPECT_DOUBLE_EQ(u[1], 1.0);
  EXPECT_DOUBLE_EQ(u[2], 1.2);
  EXPECT_DOUBLE_EQ(u[3], 0.7);
}

TEST(Actuator, DeadTimeDelaysByWholePeriodsFromTheInitialInput) {
  auto plant = integrator({.dead_time = {3, 0.0, false}, .initial_input = {0.25}});
  EXPECT_EQ(applied(*plant, {1, 2, 3, 4, 5}), (std::vector<double>{0.25, 0.25, 0.25, 1, 2}));
  // A reset refills the line: the same sequence again.
  EXPECT_EQ(applied(*plant, {1, 2, 3, 4, 5}), (std::vector<double>{0.25, 0.25, 0.25, 1, 2}));
}

TEST(Actuator, DeadTimeInSecondsRoundsToTheNearestPeriodHalvesUp) {
  EXPECT_EQ((DeadTime{0, 0.05, true}.resolve(0.01)), 5);
  EXPECT_EQ((DeadTime{0, 0.044, true}.resolve(0.01)), 4);
  EXPECT_EQ((DeadTime{0, 0.045, true}.resolve(0.01)), 5);
  EXPECT_EQ((DeadTime{0, 0.3, true}.resolve(0.1)), 3);  // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ((DeadTime{0, 0.0, true}.resolve(0.1)), 0);
  EXPECT_EQ((DeadTime{7, 0.0, false}.resolve(0.1)), 7);
}

TEST(Actuator, LoadIsAddedAfterTheLimits) {
  auto plant = integrator({.actuators = {{-1.0, 1.0}}});
  plant->reset();
  plant->set_input(0, 3.0);
  plant->set_input_disturbance(InputVector::Constant(1, 0.5));
  plant->step();
  EXPECT_DOUBLE_EQ(plant->applied_inputs()[0], 1.5);
  plant->step();  // the load is held
  EXPECT_DOUBLE_EQ(plant->applied_inputs()[0], 1.5);
  plant->reset();  // and cleared by a reset
  plant->set_input(0, 0.0);
  plant->step();
  EXPECT_DOUBLE_EQ(plant->applied_inputs()[0], 0.0);
}

TEST(Sensor, QuantizationRoundsToTheNearestStep) {
  auto plant = integrator({.sensors = {{0.0, 0.25}}, .initial_state = {0.0}});
  struct Row {
    double x, measured;
  };
  for (const Row row : {Row{0.1, 0.0}, Row{0.13, 0.25}, Row{0.374, 0.25}, Row{0.376, 0.5}, Row{-0.13, -0.25}}) {
    plant->reset(StateVector::Constant(1, row.x));
    plant->observe();
    EXPECT_DOUBLE_EQ(plant->outputs()[0], row.measured) << row.x;
    EXPECT_DOUBLE_EQ(plant->true_outputs()[0], row.x);
  }
}

TEST(Sensor, NoiseHasItsSigmaAndRepeatsAfterReset) {
  auto plant = integrator({.sensors = {{0.2, 0.0}}});
  const auto draw = [&] {
    plant->reset();
    std::vector<double> v;
    for (int k = 0; k < 20000; ++k) {
      plant->observe();
      v.push_back(plant->outputs()[0]);
    }
    return v;
  };
  const std::vector<double> a = draw(), b = draw();
  EXPECT_EQ(a, b);
  const double mean = std::accumulate(a.begin(), a.end(), 0.0) / static_cast<double>(a.size());
  double var = 0;
  for (double x : a) var += (x - mean) * (x - mean);
  const double sigma = std::sqrt(var / static_cast<double>(a.size() - 1));
  EXPECT_NEAR(mean, 0.0, 4 * 0.2 / std::sqrt(20000.0));
  EXPECT_NEAR(sigma, 0.2, 0.005);
  // The first draw of variant (1, 0)'s sensor stream, by hand.
  NormalNoise noise(stream_seed(1, 0, Stream::kSensorNoise));
  EXPECT_DOUBLE_EQ(a[0], noise(0.2));
}

TEST(Divergence, StateBoundsAndNonFiniteValues) {
  auto plant = integrator({.divergence_bounds = {{0, -1.0, 1.0}}});
  plant->reset(StateVector::Constant(1, 0.5));
  EXPECT_FALSE(plant->check_divergence());
  plant->reset(StateVector::Constant(1, 1.5));
  const Divergence out = plant->check_divergence();
  EXPECT_EQ(out.kind, DivergenceKind::kStateBound);
  EXPECT_EQ(out.value, 1.5);
  EXPECT_EQ(describe(out, plant->signature()), "state 'x1' = 1.5 left its bound [-1, 1]");
  plant->reset(StateVector::Constant(1, 0.0));
  plant->set_input(0, std::numeric_limits<double>::quiet_NaN());
  plant->step();
  EXPECT_EQ(plant->check_divergence().kind, DivergenceKind::kNonFiniteState);
}

TEST(Variants, TheSameWhateverTheThreadCount) {
  // 64 perturbed first-order ODE plants with sensor noise, each run for 100 steps, on 1 and on
  // 2 threads: every variant's figures are bit-identical, and the variants differ.
  OdeModel m;
  m.states = {"y"};
  m.inputs = {"u"};
  m.parameters = {{"tau", 0.5, 0.2}, {"K", 2.0, 0.1}};
  m.derivatives = {"(K * u - y) / tau"};
  const auto run = [&](size_t i) {
    OdePlant plant(m, {.sensors = {{0.01, 0.0}}}, 0.01, Variant::trial(11, static_cast<int>(i)));
    plant.reset();
    double sum = 0.0;
    for (int k = 0; k < 100; ++k) {
      plant.observe();
      sum += plant.outputs()[0];
      plant.set_input(0, 1.0);
      plant.step();
    }
    return sum;
  };
  std::vector<double> one(64), two(64);
  parallel_for(one.size(), 1, [&](size_t i) { one[i] = run(i); });
  parallel_for(two.size(), 2, [&](size_t i) { two[i] = run(i); });
  EXPECT_EQ(one, two);
  std::sort(one.begin(), one.end());
  EXPECT_EQ(std::unique(one.begin(), one.end()), one.end());
}

TEST(Variants, PerturbationsFollowTheirFormula) {
  const std::vector<Parameter> p = {{"a", 2.0, 0.1}, {"b", -3.0, 0.0}, {"c", 1.0, 0.3}};
  const std::vector<double> v = parameter_values(p, Variant::trial(3, 9));
  NormalNoise z(stream_seed(3, 9, Stream::kParameters));
  const double z0 = std::clamp(z(1.0), -3.0, 3.0);
  (void)z(1.0);  // b's draw, although its sigma is 0
  const double z2 = std::clamp(z(1.0), -3.0, 3.0);
  EXPECT_DOUBLE_EQ(v[0], 2.0 * (1.0 + 0.1 * z0));
  EXPECT_DOUBLE_EQ(v[1], -3.0);
  EXPECT_DOUBLE_EQ(v[2], 1.0 * (1.0 + 0.3 * z2));
  EXPECT_EQ(parameter_values(p, Variant::nominal(3, 9)), (std::vector<double>{2.0, -3.0, 1.0}));
}

}  // namespace
}  // namespace flcgen::sim
