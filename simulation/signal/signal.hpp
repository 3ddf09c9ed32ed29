// Time signals for references and disturbances: constant, step, ramp, sine, piecewise-linear
// (also what a CSV file becomes), white noise, and sums of them.
//
// A Signal is an immutable description, shared between threads; a run samples it through a
// Signal::Sampler of its own, which keeps the table cursor and the noise stream, so sampling
// allocates nothing and a run's noise depends only on the seed it was given.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/random.hpp"

namespace flcgen::sim {

// Times are compared with this tolerance so that a step at 0.3 s acts on sample 30 of a 0.01 s
// period although 30 * 0.01 rounds to 0.30000000000000004 or, for other periods, just below.
inline constexpr double kSignalTimeToleranceS = 1e-9;

struct SignalPoint {
  double t_s, value;
};

class Signal {
 public:
  enum class Kind { kConstant, kStep, kRamp, kSine, kPiecewiseLinear, kNoise };

  // One term of the sum. Which fields count depends on the kind.
  struct Component {
    Kind kind = Kind::kConstant;
    double value = 0.0;       // constant; step: value before; ramp: value before the start
    double final_value = 0.0; // step: value from at_s on
    double at_s = 0.0;        // step time; ramp start
    double slope_per_s = 0.0; // ramp
    double amplitude = 0.0, frequency_hz = 0.0, phase_rad = 0.0;  // sine: offset is `value`
    double sigma = 0.0;       // noise: N(value, sigma^2), one draw per sample
    std::vector<SignalPoint> points;  // piecewise-linear: t non-decreasing; equal times make a jump
  };

  Signal() = default;  // zero

  static Signal constant(double value);
  // `before` for t < at_s, `after` from at_s on.
  static Signal step(double at_s, double before, double after);
  // `before` up to start_s, then before + slope_per_s * (t - start_s).
  static Signal ramp(double start_s, double slope_per_s, double before = 0.0);
  // offset + amplitude * sin(2 pi frequency_hz t + phase_rad).
  static Signal sine(double amplitude, double frequency_hz, double phase_rad = 0.0, double offset = 0.0);
  // Linear between points, the first value before the first point, the last after the last.
  // Throws std::invalid_argument for no points or decreasing times.
  static Signal piecewise_linear(std::vector<SignalPoint> points);
  static Signal noise(double sigma, double mean = 0.0);

  Signal operator+(const Signal& other) const;

  const std::vector<Component>& components() const { return components_; }
  bool is_random() const;
  bool is_step() const { return components_.size() == 1 && components_[0].kind == Kind::kStep; }

  // The value at t without the noise terms' random part (their mean); what the metrics take as
  // the set-point.
  double mean_at(double t_s) const;

  class Sampler {
   public:
    Sampler(const Signal& signal, std::uint64_t noise_seed);
    // For non-decreasing t the table lookups move a cursor forward: O(1) per sample.
    double operator()(double t_s);

   private:
    const Signal* signal_;
    std::vector<size_t> cursors_;  // one per component; allocated once, here
    NormalNoise noise_;
  };

 private:
  std::vector<Component> components_;
};

// The value of a piecewise-linear table at t; `cursor` is a hint (the segment last used), moved.
double interpolate(const std::vector<SignalPoint>& points, double t_s, size_t& cursor);

}  // namespace flcgen::sim
