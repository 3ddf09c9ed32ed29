// Reference and disturbance signals.
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "signal/signal.hpp"

namespace flcgen::sim {
namespace {

double sample(const Signal& s, double t) {
  Signal::Sampler sampler(s, 1);
  return sampler(t);
}

TEST(Signal, StepActsFromItsTimeEvenWhenTheSampleTimeRoundsBelow) {
  const Signal s = Signal::step(0.3, 1.0, 5.0);
  EXPECT_EQ(sample(s, 0.0), 1.0);
  EXPECT_EQ(sample(s, 0.29), 1.0);
  EXPECT_EQ(sample(s, 3 * 0.1), 5.0);  // 0.30000000000000004
  EXPECT_EQ(sample(s, 0.29999999999999999), 5.0);
  EXPECT_EQ(sample(s, 0.2999999), 1.0);
  EXPECT_TRUE(s.is_step());
}

TEST(Signal, RampSineConstant) {
  const Signal ramp = Signal::ramp(1.0, 2.0, 0.5);
  EXPECT_EQ(sample(ramp, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(sample(ramp, 2.25), 0.5 + 2.0 * 1.25);
  const Signal sine = Signal::sine(3.0, 0.25, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(sample(sine, 0.7), 1.0 + 3.0 * std::sin(2 * M_PI * 0.25 * 0.7 + 0.5));
  EXPECT_EQ(sample(Signal::constant(-2.0), 99.0), -2.0);
  EXPECT_EQ(sample(Signal(), 1.0), 0.0);
}

TEST(Signal, PiecewiseLinearInterpolatesHoldsAndJumps) {
  const Signal s = Signal::piecewise_linear({{1.0, 0.0}, {3.0, 4.0}, {3.0, 10.0}, {5.0, 6.0}});
  struct Row {
    double t, value;
  };
  const Row rows[] = {{0.0, 0.0}, {1.0, 0.0}, {1.5, 1.0}, {2.999, 3.998}, {3.0, 10.0}, {4.0, 8.0}, {5.0, 6.0}, {9.0, 6.0}};
  Signal::Sampler forward(s, 1);
  for (const Row& r : rows) {
    EXPECT_NEAR(forward(r.t), r.value, 1e-12) << r.t;  // the cursor moving forward
    EXPECT_NEAR(s.mean_at(r.t), r.value, 1e-12) << r.t;  // a fresh lookup
  }
  // Backwards too (a second run through one sampler is not the loop's pattern, but works).
  EXPECT_NEAR(forward(1.5), 1.0, 1e-12);
  EXPECT_THROW(Signal::piecewise_linear({{1.0, 0.0}, {0.5, 1.0}}), std::invalid_argument);
}

TEST(Signal, NoiseIsSeededAndSumsAdd) {
  const Signal s = Signal::step(1.0, 0.0, 2.0) + Signal::noise(0.5, 0.1);
  EXPECT_FALSE(s.is_step());
  EXPECT_TRUE(s.is_random());
  Signal::Sampler a(s, 42), b(s, 42), c(s, 43);
  std::vector<double> va, vc;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * 0.001;
    const double x = a(t);
    EXPECT_EQ(x, b(t));
    va.push_back(x - (t >= 1.0 ? 2.0 : 0.0));
    vc.push_back(c(t));
  }
  EXPECT_NE(va[0], vc[0]);
  const double mean = std::accumulate(va.begin(), va.end(), 0.0) / 10000.0;
  EXPECT_NEAR(mean, 0.1, 4 * 0.5 / 100.0);
  NormalNoise by_hand(42);
  EXPECT_DOUBLE_EQ(va[0], 0.1 + by_hand(0.5));
  EXPECT_DOUBLE_EQ(s.mean_at(2.0), 2.1);
}

}  // namespace
}  // namespace flcgen::sim
