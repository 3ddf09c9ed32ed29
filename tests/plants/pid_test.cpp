// The discrete PID, term by term and with its anti-windup.
#include <cmath>

#include <gtest/gtest.h>

#include "control/pid.hpp"

namespace flcgen::sim {
namespace {

TEST(Pid, ProportionalWithSetpointWeight) {
  DiscretePid pid({.kp = 2.0, .setpoint_weight = 0.5}, 0.1);
  EXPECT_DOUBLE_EQ(pid.update(4.0, 1.0), 2.0 * (0.5 * 4.0 - 1.0));
}

TEST(Pid, IntegralIsForwardEuler) {
  DiscretePid pid({.ki = 3.0}, 0.1);
  // u_k = Ki T e (0 + 1 + ... + k-1): the integral is updated after the output.
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(pid.update(1.0, 0.5), 3.0 * 0.1 * 0.5 * k, 1e-12) << k;
}

TEST(Pid, DerivativeActsOnTheMeasurementThroughItsFilter) {
  const double T = 0.01, kd = 0.4, tf = 0.05, slope = 2.0;
  DiscretePid plain({.kd = kd}, T), filtered({.kd = kd, .derivative_filter_s = tf}, T);
  const double beta = tf / (tf + T);
  for (int k = 0; k < 50; ++k) {
    const double y = slope * k * T;
    // The reference jumps at k = 10: no kick, the derivative sees only y.
    const double r = k < 10 ? 0.0 : 5.0;
    EXPECT_NEAR(plain.update(r, y), k == 0 ? 0.0 : -kd * slope, 1e-12) << k;
    // D_k = beta D_k-1 - Kd (1 - beta) slope: -Kd slope (1 - beta^k).
    EXPECT_NEAR(filtered.update(r, y), -kd * slope * (1.0 - std::pow(beta, k)), 1e-12) << k;
  }
}

TEST(Pid, ClampingStopsTheIntegralWhileSaturated) {
  DiscretePid pid({.kp = 1.0, .ki = 10.0, .output_max = 1.5, .anti_windup = AntiWindup::kClamping}, 0.1);
  // e = 1: u = 1 + I, I grows by 1 per step until u saturates at 1.5.
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 1.0);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0), 1.5);  // unsaturated 2: no more integration
  for (int k = 0; k < 20; ++k) pid.update(1.0, 0.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 1.0);
  // The error reverses: integration resumes at once, so the output leaves the limit at once.
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.5), -0.5 + 1.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 1.0 - 0.5);
  DiscretePid windup({.kp = 1.0, .ki = 10.0, .output_max = 1.5, .anti_windup = AntiWindup::kNone}, 0.1);
  for (int k = 0; k < 22; ++k) windup.update(1.0, 0.0);
  EXPECT_DOUBLE_EQ(windup.integral(), 22.0);
}

TEST(Pid, BackCalculationConvergesToItsFixedPoint) {
  // At saturation I* solves Ki T e + (T / Tt)(u_max - (Kp e + I*)) = 0: I* = u_max - Kp e + Ki Tt e.
  const double kp = 2.0, ki = 4.0, tt = 0.2, umax = 3.0, e = 1.0;
  DiscretePid pid({.kp = kp, .ki = ki, .output_max = umax, .anti_windup = AntiWindup::kBackCalculation, .tracking_time_s = tt}, 0.01);
  for (int k = 0; k < 5000; ++k) EXPECT_LE(pid.update(e, 0.0), umax);
  EXPECT_NEAR(pid.integral(), umax - kp * e + ki * tt * e, 1e-9);
}

TEST(Pid, BadSettingsAreRefused) {
  EXPECT_THROW(DiscretePid({}, 0.0), std::invalid_argument);
  EXPECT_THROW(DiscretePid({.output_min = 1.0, .output_max = 0.0}, 0.1), std::invalid_argument);
  EXPECT_THROW(DiscretePid({.derivative_filter_s = -1.0}, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace flcgen::sim
