// The paper's differential-drive robot as a plant: wheel-speed set-points in, the pose and the
// measured speed out. Its kinematics are tuning/simulator's (kinematics.hpp): the pose moves on
// the exact arc of constant (v, omega).
//
// inputs   wheel_left_radps, wheel_right_radps         (set-points)
// outputs  x_m, y_m, heading_rad, speed_mps
// states   x_m, y_m, heading_rad, wheel_left_radps, wheel_right_radps, angle_left_rad, angle_right_rad
//
// With motor_time_constant_s = 0 the wheels turn at their set-points at once and the pose moves
// on one arc per period: tuning/simulator's ideal plant, bit for bit. With a lag the wheel speeds
// follow their set-points through the first-order lag, exactly over each of `substeps`
// substeps, and the pose moves with each substep's mean speed, as tuning/simulator's realistic
// plant. speed_mps is the encoder estimate 0.5 R ((dn_left + dn_right) / (counts per rad)) / T
// from the counts floor(angle * counts per rad) at this and the last sample, taken with the
// nominal radius R, as the robot's firmware would; exact (the true speed) without encoders.
//
// A variant draws each real wheel radius as R (1 + wheel_radius_tolerance z), and every
// per-period noise, from one stream, mix_seed(seed, index), in tuning/simulator's order (left
// then right radius; per period the sensor noise on x, y, heading, then the wheel-speed noise on
// left, right), so trial k there and variant k here draw the same numbers. Sensor noise, dead
// time and speed limits are the generic plant options (sensors, dead_time, actuators).
#pragma once

#include "plant/plant.hpp"

namespace flcgen::sim {

struct DifferentialDriveModel {
  double wheel_radius_m = 0.075;
  double track_width_m = 0.40;
  double motor_time_constant_s = 0.0;
  int encoder_counts_per_rev = 0;       // 0: speed_mps is the true speed
  double wheel_speed_noise_radps = 0.0; // added to each wheel's speed once per period
  double wheel_radius_tolerance = 0.0;  // relative, 1 sigma, per perturbed variant
  int substeps = 4;                     // with a motor lag
};

PlantSignature differential_drive_signature();

class DifferentialDrivePlant final : public Plant {
 public:
  // Throws std::invalid_argument for a radius or track <= 0, a negative time constant, encoder
  // count or noise.
  DifferentialDrivePlant(const DifferentialDriveModel& model, const PlantOptions& options, double period_s,
                         const Variant& variant = {});

  double left_radius_m() const { return left_radius_m_; }
  double right_radius_m() const { return right_radius_m_; }

 private:
  void do_step(const InputVector& applied) override;
  void do_reset(const InputVector& applied) override;
  void compute_outputs(bool from_counts);

  DifferentialDriveModel model_;
  double left_radius_m_, right_radius_m_, counts_per_rad_, lag_;
  double counts_left_ = 0.0, counts_right_ = 0.0;
};

}  // namespace flcgen::sim
