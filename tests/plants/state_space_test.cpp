// Exact zero-order-hold discretisation and the state-space plant, against closed forms.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "plant/state_space.hpp"

namespace flcgen::sim {
namespace {

ContinuousStateSpace model(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D) {
  return {std::move(A), std::move(B), std::move(C), std::move(D)};
}

Eigen::MatrixXd m(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index r = 0;
  for (const auto& row : rows) {
    Eigen::Index c = 0;
    for (double v : row) out(r, c++) = v;
    ++r;
  }
  return out;
}

TEST(ZeroOrderHold, ScalarSystemMatchesClosedForm) {
  const double a = -3.0, b = 2.0, T = 0.05;
  const DiscreteStateSpace d = discretize_zoh(model(m({{a}}), m({{b}}), m({{1}}), m({{0}})), T);
  EXPECT_NEAR(d.Ad(0, 0), std::exp(a * T), 1e-15);
  EXPECT_NEAR(d.Bd(0, 0), (std::exp(a * T) - 1.0) / a * b, 1e-15);
}

TEST(ZeroOrderHold, DoubleIntegratorIsExact) {
  const double T = 0.1;
  const DiscreteStateSpace d = discretize_zoh(model(m({{0, 1}, {0, 0}}), m({{0}, {1}}), m({{1, 0}}), m({{0}})), T);
  EXPECT_DOUBLE_EQ(d.Ad(0, 0), 1.0);
  EXPECT_NEAR(d.Ad(0, 1), T, 1e-16);
  EXPECT_DOUBLE_EQ(d.Ad(1, 0), 0.0);
  EXPECT_DOUBLE_EQ(d.Ad(1, 1), 1.0);
  EXPECT_NEAR(d.Bd(0, 0), T * T / 2.0, 1e-17);
  EXPECT_NEAR(d.Bd(1, 0), T, 1e-16);
}

TEST(ZeroOrderHold, HarmonicOscillatorRotates) {
  const double w = 7.0, T = 0.02;
  const DiscreteStateSpace d = discretize_zoh(model(m({{0, 1}, {-w * w, 0}}), m({{0}, {1}}), m({{1, 0}}), m({{0}})), T);
  EXPECT_NEAR(d.Ad(0, 0), std::cos(w * T), 1e-15);
  EXPECT_NEAR(d.Ad(0, 1), std::sin(w * T) / w, 1e-15);
  EXPECT_NEAR(d.Ad(1, 0), -w * std::sin(w * T), 1e-14);
  EXPECT_NEAR(d.Ad(1, 1), std::cos(w * T), 1e-15);
  EXPECT_NEAR(d.Bd(0, 0), (1.0 - std::cos(w * T)) / (w * w), 1e-16);
  EXPECT_NEAR(d.Bd(1, 0), std::sin(w * T) / w, 1e-15);
}

TEST(ZeroOrderHold, OverflowIsAnError) {
  EXPECT_THROW(discretize_zoh(model(m({{1000}}), m({{1}}), m({{1}}), m({{0}})), 1.0), std::domain_error);
  // Unstable but finite over one period is fine: the pendulum's kind of plant.
  const DiscreteStateSpace d = discretize_zoh(model(m({{5}}), m({{1}}), m({{1}}), m({{0}})), 0.01);
  EXPECT_NEAR(d.Ad(0, 0), std::exp(0.05), 1e-15);
}

TEST(StateSpaceCheck, NamesTheFirstMismatch) {
  const auto message = [](const ContinuousStateSpace& s) {
    try {
      check_state_space(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(model(m({{0, 1}}), m({{1}}), m({{1}}), m({{0}}))), "A must be square; it has 1 row and 2 columns");
  EXPECT_EQ(message(model(m({{0, 1}, {0, 0}}), m({{1}}), m({{1, 0}}), m({{0}}))), "B has 1 row; A has 2 rows");
  EXPECT_EQ(message(model(m({{0, 1}, {0, 0}}), m({{0}, {1}}), m({{1}}), m({{0}}))), "C has 1 column; A has 2 columns");
  EXPECT_EQ(message(model(m({{-1}}), m({{1}}), m({{1}}), m({{0, 0}}))), "D has 2 columns; B has 1 column");
  EXPECT_EQ(message(model(m({{-1}}), m({{std::numeric_limits<double>::quiet_NaN()}}), m({{1}}), m({{0}}))), "B[0][0] is not a finite number");
  EXPECT_EQ(message(model(m({{-1}}), m({{1}}), m({{1}}), m({{0}}))), "");
}

TEST(StateSpaceCheck, SpectralAbscissaFindsTheUnstablePole) {
  EXPECT_NEAR(spectral_abscissa(m({{0, 1}, {4, 0}})), 2.0, 1e-12);    // poles +-2
  EXPECT_NEAR(spectral_abscissa(m({{-1, 5}, {-5, -1}})), -1.0, 1e-12); // -1 +- 5j
}

TEST(StateSpacePlant, FirstOrderStepResponseIsExactAtTheSamples) {
  const double K = 2.5, tau = 0.4, T = 0.01;
  StateSpacePlant plant(model(m({{-1 / tau}}), m({{K / tau}}), m({{1}}), m({{0}})), default_signature(1, 1, 1), {}, T);
  plant.reset();
  InputVector u = InputVector::Constant(1, 1.0);
  double worst = 0.0;
  for (int k = 0; k <= 300; ++k) {
    plant.observe();
    worst = std::max(worst, std::abs(plant.outputs()[0] - K * (1.0 - std::exp(-k * T / tau))));
    plant.set_inputs(u);
    plant.step();
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_NEAR(plant.time_s(), 301 * T, 1e-12);
}

TEST(StateSpacePlant, FeedthroughShowsTheHeldInput) {
  // y = x + 3 u with x' = -x + u: after one period of u = 1, y = (1 - e^-T) + 3.
  const double T = 0.1;
  StateSpacePlant plant(model(m({{-1}}), m({{1}}), m({{1}}), m({{3}})), default_signature(1, 1, 1), {}, T);
  plant.reset();
  plant.observe();
  EXPECT_DOUBLE_EQ(plant.outputs()[0], 0.0);
  plant.set_input(0, 1.0);
  plant.step();
  plant.observe();
  EXPECT_NEAR(plant.outputs()[0], 1.0 - std::exp(-T) + 3.0, 1e-15);
}

TEST(StateSpacePlant, TwoInputsTwoOutputs) {
  // Two decoupled integrators, the outputs swapped by C.
  const double T = 0.5;
  StateSpacePlant plant(model(m({{0, 0}, {0, 0}}), m({{1, 0}, {0, 1}}), m({{0, 1}, {1, 0}}), m({{0, 0}, {0, 0}})),
                        default_signature(2, 2, 2), {}, T);
  plant.reset();
  InputVector u(2);
  u << 2.0, -4.0;
  plant.set_inputs(u);
  plant.step();
  plant.observe();
  EXPECT_NEAR(plant.outputs()[0], -2.0, 1e-15);
  EXPECT_NEAR(plant.outputs()[1], 1.0, 1e-15);
}

}  // namespace
}  // namespace flcgen::sim
