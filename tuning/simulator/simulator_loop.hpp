// The simulation loop (a template, so the controller call inlines). Included by simulator.hpp.
#pragma once

#include <algorithm>
#include <array>

#include "common/random.hpp"

namespace flcgen {
namespace detail {

// Sums of squares for the RMSE, in one place for both plants.
struct ErrorAccumulator {
  double sum_x = 0, sum_y = 0, sum_v = 0, sum_omega = 0, max_position = 0;
  long steps = 0;
  bool diverged = false;

  // Returns false when the run must stop (diverged).
  bool add(const PathSample& reference, const Eigen::Vector3d& pose, BodyVelocity body, double speed) {
    const double ex = pose.x() - reference.position.x(), ey = pose.y() - reference.position.y();
    const double ev = body.v_mps - speed, eo = body.omega_radps - speed * reference.curvature_per_m;
    sum_x += ex * ex;
    sum_y += ey * ey;
    sum_v += ev * ev;
    sum_omega += eo * eo;
    ++steps;
    const double position_error = std::sqrt(ex * ex + ey * ey);
    max_position = std::max(max_position, position_error);
    if (!(position_error < kDivergedPositionErrorM) || !std::isfinite(pose.z())) diverged = true;
    return !diverged;
  }

  TrackingMetrics result() const {
    TrackingMetrics m;
    const double n = static_cast<double>(std::max(steps, 1L));
    m.rmse_x_m = std::sqrt(sum_x / n);
    m.rmse_y_m = std::sqrt(sum_y / n);
    m.rmse_v_mps = std::sqrt(sum_v / n);
    m.rmse_omega_radps = std::sqrt(sum_omega / n);
    m.max_position_error_m = max_position;
    m.steps = steps;
    m.diverged = diverged;
    return m;
  }
};

// The noise and the seed mixing of the plant library (simulation/common/random.hpp), so a trial
// here and a variant there draw the same numbers.
using sim::mix_seed;
using sim::NormalNoise;

// wrap_angle(radians), that is std::remainder(radians, 2 pi), bit for bit, without the library
// call when |radians| < 1.25 * 2 pi, where the heading error almost always is (the unwrapped
// heading minus a bearing in [-pi, pi]). There the quotient is 0 or +-1, and |radians| - 2 pi is
// exact (Sterbenz: |radians| lies within [pi, 4 pi]); negating the reduced magnitude keeps
// remainder's sign of zero. The library call was 6% of a closed-loop step (docs/benchmarks.md).
inline double wrap_angle_fast(double radians) {
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;  // wrap_angle's modulus
  const double magnitude = std::abs(radians);
  if (magnitude <= 0.5 * kTwoPi) return radians;
  if (magnitude < 1.25 * kTwoPi) {
    const double reduced = magnitude - kTwoPi;
    return radians > 0.0 ? reduced : -reduced;
  }
  return wrap_angle(radians);  // larger angles, NaN and infinities
}

inline WheelSpeeds saturate(WheelSpeeds w, double limit) {
  return {std::clamp(w.left_radps, -limit, limit), std::clamp(w.right_radps, -limit, limit)};
}

}  // namespace detail

template <class Controller>
TrackingMetrics simulate(const Spec& spec, const Controller& controller, const ReferencePath& path,
                         const SimulationOptions& options, std::vector<TraceSample>* trace) {
  const ControllerInputMap map = ControllerInputMap::from_spec(spec);
  const double speed = options.speed_mps, period = spec.control_period_s;
  const double radius = spec.robot->wheel_radius_m, track = spec.robot->track_width_m;
  const double limit = spec.robot->wheel_speed_limit_radps;
  const double lookahead_m = spec.guidance.lookahead_m(speed);
  const double error_sign = spec.heading_error_sign == HeadingErrorSign::kRobotMinusTarget ? 1.0 : -1.0;
  const double omega_sign = spec.omega_sign == OmegaSign::kCounterclockwisePositive ? 1.0 : -1.0;
  const long steps = checked_step_count(path, speed, period);

  ReferencePath::Cursor reference_cursor(path), lookahead_cursor(path);
  const PathSample start = path.sample(0.0);
  Eigen::Vector3d pose(start.position.x(), start.position.y(), start.heading_rad);
  std::array<double, 8> inputs{};
  detail::ErrorAccumulator errors;

  // Heading error to the look-ahead point, and the wheel set-points the controller asks for.
  const auto control = [&](const PathSample& target, const Eigen::Vector3d& measured, double measured_speed,
                           double* heading_error) {
    const double bearing = std::atan2(target.position.y() - measured.y(), target.position.x() - measured.x());
    *heading_error = error_sign * detail::wrap_angle_fast(measured.z() - bearing);
    if (map.heading_error_index >= 0) inputs[map.heading_error_index] = *heading_error;
    if (map.velocity_index >= 0) inputs[map.velocity_index] = measured_speed;
    const double omega = omega_sign * controller(inputs.data());
    return detail::saturate(inverse_kinematics({speed, omega}, radius, track), limit);
  };
  const auto record = [&](long k, const PathSample& reference, BodyVelocity body, WheelSpeeds wheels,
                          double heading_error) {
    if (trace)
      trace->push_back({k * period, Eigen::Vector3d(reference.position.x(), reference.position.y(), reference.heading_rad),
                        pose, body.v_mps, body.omega_radps, speed * reference.curvature_per_m, wheels, heading_error});
  };
  if (trace) trace->reserve(static_cast<size_t>(steps));

  if (options.plant == PlantKind::kIdeal) {
    // The path samples do not depend on the pose: taking step k+1's before step k's pose update
    // lets the processor overlap them with the pose -> bearing -> controller -> pose chain.
    PathSample reference = reference_cursor.sample(0.0), target = lookahead_cursor.sample(lookahead_m);
    for (long k = 0; k < steps; ++k) {
      double heading_error;
      const WheelSpeeds wheels = control(target, pose, speed, &heading_error);
      const double s_next = speed * period * static_cast<double>(k + 1);
      const PathSample next_reference = reference_cursor.sample(s_next);
      const PathSample next_target = lookahead_cursor.sample(s_next + lookahead_m);
      const BodyVelocity body = forward_kinematics(wheels, radius, radius, track);
      record(k, reference, body, wheels, heading_error);
      if (!errors.add(reference, pose, body, speed)) break;
      pose = integrate_arc(pose, body, period);
      reference = next_reference;
      target = next_target;
    }
    return errors.result();
  }

  // Realistic plant: measurement noise, encoder-derived speed, latency, motor lag, saturation,
  // wheel-speed disturbance and wheel radii that differ from the nominal one.
  const RealisticPlant& plant = spec.robot->realistic;
  detail::NormalNoise noise(detail::mix_seed(options.seed, static_cast<std::uint64_t>(options.trial)));
  const double left_radius = radius * (1.0 + noise(plant.wheel_radius_tolerance));
  const double right_radius = radius * (1.0 + noise(plant.wheel_radius_tolerance));
  const double counts_per_rad = plant.encoder_counts_per_rev / 6.283185307179586;
  constexpr int kSubsteps = 4;
  const double substep = period / kSubsteps;
  const double lag = plant.motor_time_constant_s > 0 ? std::exp(-substep / plant.motor_time_constant_s) : 0.0;

  WheelSpeeds wheels = inverse_kinematics({speed, 0.0}, radius, track);  // a running start
  std::vector<WheelSpeeds> pending(static_cast<size_t>(plant.latency_periods) + 1, wheels);
  double angle_left = 0, angle_right = 0;
  double counts_left = 0, counts_right = 0;  // floor(angle * counts_per_rad) at the last sample
  double measured_speed = speed;
  for (long k = 0; k < steps; ++k) {
    const double s = speed * period * static_cast<double>(k);
    const PathSample reference = reference_cursor.sample(s);
    const Eigen::Vector3d measured(pose.x() + noise(plant.position_noise_m), pose.y() + noise(plant.position_noise_m),
                                   pose.z() + noise(plant.heading_noise_rad));
    const double new_left = std::floor(angle_left * counts_per_rad), new_right = std::floor(angle_right * counts_per_rad);
    if (k > 0)
      measured_speed = 0.5 * radius * ((new_left - counts_left) + (new_right - counts_right)) / (counts_per_rad * period);
    counts_left = new_left;
    counts_right = new_right;

    double heading_error;
    std::rotate(pending.begin(), pending.begin() + 1, pending.end());
    pending.back() = control(lookahead_cursor.sample(s + lookahead_m), measured, measured_speed, &heading_error);
    const WheelSpeeds setpoint = pending.front();

    const BodyVelocity body = forward_kinematics(wheels, left_radius, right_radius, track);
    record(k, reference, body, wheels, heading_error);
    if (!errors.add(reference, pose, body, speed)) break;

    wheels.left_radps += noise(plant.wheel_speed_noise_radps);
    wheels.right_radps += noise(plant.wheel_speed_noise_radps);
    for (int j = 0; j < kSubsteps; ++j) {
      // First-order lag, exact over the substep; the pose moves with the substep's mean speed.
      const WheelSpeeds next{setpoint.left_radps + (wheels.left_radps - setpoint.left_radps) * lag,
                             setpoint.right_radps + (wheels.right_radps - setpoint.right_radps) * lag};
      const WheelSpeeds mean{0.5 * (wheels.left_radps + next.left_radps), 0.5 * (wheels.right_radps + next.right_radps)};
      pose = integrate_arc(pose, forward_kinematics(mean, left_radius, right_radius, track), substep);
      angle_left += mean.left_radps * substep;
      angle_right += mean.right_radps * substep;
      wheels = next;
    }
  }
  return errors.result();
}

}  // namespace flcgen
