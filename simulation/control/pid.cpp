#include "control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flcgen::sim {

DiscretePid::DiscretePid(const PidSettings& settings, double period_s) : settings_(settings), period_s_(period_s) {
  if (!(period_s > 0.0)) throw std::invalid_argument("PID: the period must be > 0");
  if (!(settings.output_min <= settings.output_max)) throw std::invalid_argument("PID: output_min must be <= output_max");
  if (!(settings.derivative_filter_s >= 0.0)) throw std::invalid_argument("PID: the derivative filter must be >= 0");
  if (!(settings.tracking_time_s >= 0.0)) throw std::invalid_argument("PID: the tracking time must be >= 0");
  const double tf = settings.derivative_filter_s;
  derivative_pole_ = tf / (tf + period_s);
  derivative_gain_ = settings.kd / (tf + period_s);
  double tracking = settings.tracking_time_s;
  if (tracking == 0.0) tracking = settings.kp != 0.0 && settings.ki != 0.0 ? std::abs(settings.kp / settings.ki) : period_s;
  tracking_gain_ = period_s / tracking;
}

void DiscretePid::reset(double integral) {
  integral_ = integral;
  derivative_ = 0.0;
  previous_measurement_ = 0.0;
  first_ = true;
}

double DiscretePid::update(double reference, double y) {
  const double error = reference - y;
  const double proportional = settings_.kp * (settings_.setpoint_weight * reference - y);
  if (first_) {
    first_ = false;
  } else {
    derivative_ = derivative_pole_ * derivative_ - derivative_gain_ * (y - previous_measurement_);
  }
  previous_measurement_ = y;
  const double unsaturated = proportional + integral_ + derivative_;
  const double u = std::clamp(unsaturated, settings_.output_min, settings_.output_max);
  const double increment = settings_.ki * period_s_ * error;
  switch (settings_.anti_windup) {
    case AntiWindup::kNone: integral_ += increment; break;
    case AntiWindup::kClamping:
      // Integrate unless saturated with the increment pushing further out.
      if (u == unsaturated || (unsaturated > u) != (increment > 0.0)) integral_ += increment;
      break;
    case AntiWindup::kBackCalculation: integral_ += increment + tracking_gain_ * (u - unsaturated); break;
  }
  return u;
}

}  // namespace flcgen::sim
