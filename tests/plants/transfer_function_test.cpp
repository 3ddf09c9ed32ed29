// Transfer functions to controllable canonical state space, against their step responses.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "plant/transfer_function.hpp"

namespace flcgen::sim {
namespace {

std::string error_of(const TransferFunction& tf) {
  try {
    (void)to_state_space(tf);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The plant's output at the samples for a unit step held from t = 0.
std::vector<double> step_response(const TransferFunction& tf, double T, int samples) {
  StateSpacePlant plant(to_state_space(tf), default_signature(static_cast<int>(tf.denominator.size()) - 1, 1, 1), {}, T);
  plant.reset();
  std::vector<double> y;
  for (int k = 0; k < samples; ++k) {
    plant.observe();
    y.push_back(plant.outputs()[0]);
    plant.set_input(0, 1.0);
    plant.step();
  }
  return y;
}

TEST(TransferFunction, FirstOrderCanonicalForm) {
  const ContinuousStateSpace ss = to_state_space({{3.0}, {0.5, 1.0}});  // 3 / (0.5 s + 1) = 6 / (s + 2)
  ASSERT_EQ(ss.states(), 1);
  EXPECT_DOUBLE_EQ(ss.A(0, 0), -2.0);
  EXPECT_DOUBLE_EQ(ss.B(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(ss.C(0, 0), 6.0);
  EXPECT_DOUBLE_EQ(ss.D(0, 0), 0.0);
}

TEST(TransferFunction, SecondOrderCanonicalForm) {
  // (s + 3) / (2 s^2 + 4 s + 8) = (0.5 s + 1.5) / (s^2 + 2 s + 4)
  const ContinuousStateSpace ss = to_state_space({{1.0, 3.0}, {2.0, 4.0, 8.0}});
  ASSERT_EQ(ss.states(), 2);
  EXPECT_DOUBLE_EQ(ss.A(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(ss.A(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(ss.A(1, 0), -4.0);
  EXPECT_DOUBLE_EQ(ss.A(1, 1), -2.0);
  EXPECT_DOUBLE_EQ(ss.B(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(ss.C(0, 0), 1.5);
  EXPECT_DOUBLE_EQ(ss.C(0, 1), 0.5);
}

TEST(TransferFunction, BiproperHasFeedthroughAndTheRightStepResponse) {
  // (2 s + 1) / (0.5 s + 1): D = 4, step response 1 + 3 e^{-2 t} for t > 0.
  const ContinuousStateSpace ss = to_state_space({{2.0, 1.0}, {0.5, 1.0}});
  EXPECT_DOUBLE_EQ(ss.D(0, 0), 4.0);
  const double T = 0.01;
  const std::vector<double> y = step_response({{2.0, 1.0}, {0.5, 1.0}}, T, 200);
  EXPECT_DOUBLE_EQ(y[0], 0.0);  // nothing applied before t = 0
  for (int k = 1; k < 200; ++k) EXPECT_NEAR(y[static_cast<size_t>(k)], 1.0 + 3.0 * std::exp(-2.0 * k * T), 1e-12) << k;
}

TEST(TransferFunction, UnderdampedSecondOrderStepResponse) {
  // w^2 / (s^2 + 2 zeta w s + w^2): 1 - e^{-zeta w t} (cos(wd t) + zeta / sqrt(1 - zeta^2) sin(wd t))
  const double w = 4.0, zeta = 0.3, T = 0.005;
  const double wd = w * std::sqrt(1 - zeta * zeta);
  const std::vector<double> y = step_response({{w * w}, {1.0, 2 * zeta * w, w * w}}, T, 1000);
  for (int k = 0; k < 1000; k += 7) {
    const double t = k * T;
    const double exact = 1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
    EXPECT_NEAR(y[static_cast<size_t>(k)], exact, 1e-12) << t;
  }
}

TEST(TransferFunction, LeadingZerosAreDropped) {
  const ContinuousStateSpace a = to_state_space({{0.0, 0.0, 1.0}, {0.0, 1.0, 1.0}});
  ASSERT_EQ(a.states(), 1);
  EXPECT_DOUBLE_EQ(a.A(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(a.C(0, 0), 1.0);
}

TEST(TransferFunction, StaticGainHasNoState) {
  const ContinuousStateSpace ss = to_state_space({{6.0}, {2.0}});
  EXPECT_EQ(ss.states(), 0);
  EXPECT_DOUBLE_EQ(ss.D(0, 0), 3.0);
}

TEST(TransferFunction, ImproperZeroAndNonFiniteAreErrors) {
  EXPECT_EQ(error_of({{1.0, 0.0, 0.0}, {1.0, 1.0}}),
            "the transfer function is improper: the numerator has degree 2, the denominator 1; expected a numerator of "
            "degree at most the denominator's");
  EXPECT_EQ(error_of({{1.0}, {0.0, 0.0}}), "the denominator is zero");
  EXPECT_EQ(error_of({{std::numeric_limits<double>::infinity()}, {1.0, 1.0}}), "the numerator has a coefficient that is not finite");
  EXPECT_EQ(error_of({{1.0}, std::vector<double>(14, 1.0)}), "the denominator has degree 13; at most 12 is supported");
}

}  // namespace
}  // namespace flcgen::sim
