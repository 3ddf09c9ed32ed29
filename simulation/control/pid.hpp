// A discrete PID controller, the baseline a fuzzy controller is compared with: same period,
// same output limits, the usual protections.
//
//   P_k = Kp (b r_k - y_k)
//   I_k+1 = I_k + Ki T e_k  (+ (T / Tt) (u_k - v_k) with back-calculation)
//   D_k = Tf / (Tf + T) D_k-1 - Kd / (Tf + T) (y_k - y_k-1)
//   v_k = P_k + I_k + D_k,   u_k = clamp(v_k, min, max)
//
// e = r - y. The derivative acts on the measurement, not the error, so a set-point step does not
// kick the output; it is Kd s / (1 + Tf s) discretised by backward differences (stable for every
// Tf >= 0; Tf = 0 is the plain difference), and 0 at the first sample, which has no previous
// measurement. Anti-windup: clamping stops integrating while the output is saturated and the
// error would drive it further; back-calculation bleeds the integral towards the limit with the
// tracking time constant Tt (default Ti = Kp / Ki, or T when Kp or Ki is 0).
#pragma once

#include <limits>

namespace flcgen::sim {

enum class AntiWindup { kNone, kClamping, kBackCalculation };

struct PidSettings {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  double derivative_filter_s = 0.0;  // Tf
  double setpoint_weight = 1.0;      // b
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_time_s = 0.0;  // Tt; 0: the default above
};

class DiscretePid {
 public:
  // Throws std::invalid_argument for a period <= 0, min > max, or negative Tf or Tt.
  DiscretePid(const PidSettings& settings, double period_s);

  void reset(double integral = 0.0);
  // One period: the output u_k for reference r_k and measurement y_k.
  double update(double reference, double measurement);

  double integral() const { return integral_; }
  const PidSettings& settings() const { return settings_; }

 private:
  PidSettings settings_;
  double period_s_, derivative_pole_, derivative_gain_, tracking_gain_;
  double integral_ = 0.0, derivative_ = 0.0, previous_measurement_ = 0.0;
  bool first_ = true;
};

}  // namespace flcgen::sim
