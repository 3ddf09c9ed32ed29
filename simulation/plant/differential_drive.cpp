#include "plant/differential_drive.hpp"

#include <cmath>
#include <stdexcept>

#include "simulator/kinematics.hpp"

namespace flcgen::sim {
namespace {

enum State { kX, kY, kHeading, kWheelLeft, kWheelRight, kAngleLeft, kAngleRight };
enum Output { kOutX, kOutY, kOutHeading, kOutSpeed };

}  // namespace

PlantSignature differential_drive_signature() {
  PlantSignature s;
  s.inputs = {"wheel_left_radps", "wheel_right_radps"};
  s.outputs = {"x_m", "y_m", "heading_rad", "speed_mps"};
  s.states = {"x_m", "y_m", "heading_rad", "wheel_left_radps", "wheel_right_radps", "angle_left_rad", "angle_right_rad"};
  return s;
}

DifferentialDrivePlant::DifferentialDrivePlant(const DifferentialDriveModel& model, const PlantOptions& options,
                                               double period_s, const Variant& variant)
    : Plant(differential_drive_signature(), options, period_s, variant), model_(model) {
  if (!(model.wheel_radius_m > 0.0) || !(model.track_width_m > 0.0))
    throw std::invalid_argument("the wheel radius and the track width must be > 0");
  if (!(model.motor_time_constant_s >= 0.0) || model.encoder_counts_per_rev < 0 || !(model.wheel_speed_noise_radps >= 0.0) ||
      !(model.wheel_radius_tolerance >= 0.0) || model.substeps < 1)
    throw std::invalid_argument("the motor time constant, encoder counts, noise and tolerance must be >= 0, substeps >= 1");
  reseed_sensor_noise(mix_seed(variant.seed, static_cast<std::uint64_t>(variant.index)));
  left_radius_m_ = right_radius_m_ = model.wheel_radius_m;
  if (variant.perturbed) {
    left_radius_m_ = model.wheel_radius_m * (1.0 + sensor_noise()(model.wheel_radius_tolerance));
    right_radius_m_ = model.wheel_radius_m * (1.0 + sensor_noise()(model.wheel_radius_tolerance));
  }
  keep_noise_state_as_origin();
  counts_per_rad_ = model.encoder_counts_per_rev / 6.283185307179586;
  const double substep = period_s / model.substeps;
  lag_ = model.motor_time_constant_s > 0.0 ? std::exp(-substep / model.motor_time_constant_s) : 0.0;
  do_reset(applied_inputs());
}

void DifferentialDrivePlant::compute_outputs(bool from_counts) {
  y_[kOutX] = state_[kX];
  y_[kOutY] = state_[kY];
  y_[kOutHeading] = state_[kHeading];
  if (model_.encoder_counts_per_rev == 0) {
    y_[kOutSpeed] = 0.5 * (left_radius_m_ * state_[kWheelLeft] + right_radius_m_ * state_[kWheelRight]);
    return;
  }
  const double left = std::floor(state_[kAngleLeft] * counts_per_rad_);
  const double right = std::floor(state_[kAngleRight] * counts_per_rad_);
  // Before the first period there is no count difference yet: the firmware's estimate from the
  // wheel speeds it believes it runs at.
  y_[kOutSpeed] = from_counts ? 0.5 * model_.wheel_radius_m * ((left - counts_left_) + (right - counts_right_)) /
                                    (counts_per_rad_ * period_s())
                              : 0.5 * model_.wheel_radius_m * (state_[kWheelLeft] + state_[kWheelRight]);
  counts_left_ = left;
  counts_right_ = right;
}

void DifferentialDrivePlant::do_reset(const InputVector&) { compute_outputs(false); }

void DifferentialDrivePlant::do_step(const InputVector& setpoint) {
  const double track = model_.track_width_m;
  Eigen::Vector3d pose(state_[kX], state_[kY], state_[kHeading]);
  if (model_.motor_time_constant_s == 0.0) {
    const WheelSpeeds wheels{setpoint[0] + sensor_noise()(model_.wheel_speed_noise_radps),
                             setpoint[1] + sensor_noise()(model_.wheel_speed_noise_radps)};
    pose = integrate_arc(pose, forward_kinematics(wheels, left_radius_m_, right_radius_m_, track), period_s());
    state_[kWheelLeft] = wheels.left_radps;
    state_[kWheelRight] = wheels.right_radps;
    state_[kAngleLeft] += wheels.left_radps * period_s();
    state_[kAngleRight] += wheels.right_radps * period_s();
  } else {
    WheelSpeeds wheels{state_[kWheelLeft] + sensor_noise()(model_.wheel_speed_noise_radps),
                       state_[kWheelRight] + sensor_noise()(model_.wheel_speed_noise_radps)};
    const double substep = period_s() / model_.substeps;
    for (int j = 0; j < model_.substeps; ++j) {
      const WheelSpeeds next{setpoint[0] + (wheels.left_radps - setpoint[0]) * lag_,
                             setpoint[1] + (wheels.right_radps - setpoint[1]) * lag_};
      const WheelSpeeds mean{0.5 * (wheels.left_radps + next.left_radps), 0.5 * (wheels.right_radps + next.right_radps)};
      pose = integrate_arc(pose, forward_kinematics(mean, left_radius_m_, right_radius_m_, track), substep);
      state_[kAngleLeft] += mean.left_radps * substep;
      state_[kAngleRight] += mean.right_radps * substep;
      wheels = next;
    }
    state_[kWheelLeft] = wheels.left_radps;
    state_[kWheelRight] = wheels.right_radps;
  }
  state_[kX] = pose.x();
  state_[kY] = pose.y();
  state_[kHeading] = pose.z();
  compute_outputs(true);
}

}  // namespace flcgen::sim
