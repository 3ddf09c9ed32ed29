// The robot as a plant: tuning/simulator's ideal plant bit for bit, and its motor lag and
// encoder against closed forms.
#include <cmath>

#include <gtest/gtest.h>

#include "fuzzy/engine.hpp"
#include "plant/differential_drive.hpp"
#include "simulator/simulator.hpp"
#include "spec/spec_loader.hpp"

namespace flcgen::sim {
namespace {

TEST(DifferentialDrive, ReproducesTheIdealSimulatorBitForBit) {
  const Spec spec = load_spec(FLCGEN_SOURCE_DIR "/specs/nguyen_vu_2021.yaml");
  const Scenario scenario = load_scenario(FLCGEN_SOURCE_DIR "/specs/scenarios/paper_60m.yaml");
  const Engine engine(spec);
  SimulationOptions options;
  options.speed_mps = 0.6;
  std::vector<TraceSample> trace;
  (void)simulate(spec, [&](const double* in) { return engine.evaluate(in); }, scenario.path, options, &trace);
  ASSERT_GT(trace.size(), 9000u);

  DifferentialDriveModel model;
  model.wheel_radius_m = spec.robot->wheel_radius_m;
  model.track_width_m = spec.robot->track_width_m;
  const double limit = spec.robot->wheel_speed_limit_radps;
  PlantOptions plant_options;
  plant_options.actuators = {{-limit, limit}, {-limit, limit}};
  const Eigen::Vector3d start = trace.front().pose;
  plant_options.initial_state = {start.x(), start.y(), start.z(), 0, 0, 0, 0};
  DifferentialDrivePlant robot(model, plant_options, spec.control_period_s);
  robot.reset();
  size_t mismatches = 0;
  for (const TraceSample& sample : trace) {
    robot.observe();
    for (int i = 0; i < 3; ++i) mismatches += robot.outputs()[i] != sample.pose[i];
    InputVector wheels(2);
    wheels << sample.wheels.left_radps, sample.wheels.right_radps;
    robot.set_inputs(wheels);
    robot.step();
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_NEAR(robot.outputs()[3], 0.6, 0.05);  // still driving at about the reference speed
}

TEST(DifferentialDrive, MotorLagReachesTheSetPointExponentially) {
  DifferentialDriveModel model;
  model.motor_time_constant_s = 0.05;
  const double T = 0.01;
  DifferentialDrivePlant robot(model, {}, T);
  robot.reset();
  InputVector setpoint(2);
  setpoint << 10.0, 10.0;
  for (int k = 1; k <= 20; ++k) {
    robot.set_inputs(setpoint);
    robot.step();
    EXPECT_NEAR(robot.state()[3], 10.0 * (1.0 - std::exp(-k * T / 0.05)), 1e-12) << k;
  }
  // Straight ahead: the distance is the integral of the mean substep speeds times the radius.
  EXPECT_NEAR(robot.state()[0], 0.075 * robot.state()[5], 1e-12);
  EXPECT_DOUBLE_EQ(robot.state()[1], 0.0);
}

TEST(DifferentialDrive, EncoderSpeedIsQuantizedToOneCountPerPeriod) {
  DifferentialDriveModel model;
  model.encoder_counts_per_rev = 1000;
  const double T = 0.01;
  DifferentialDrivePlant robot(model, {}, T);
  robot.reset();
  InputVector wheels(2);
  wheels << 3.0, 3.0;  // 3 rad/s = 0.47746 counts per period
  double sum = 0.0;
  for (int k = 0; k < 100; ++k) {
    robot.set_inputs(wheels);
    robot.step();
    robot.observe();
    const double counts = robot.outputs()[3] / (0.5 * 0.075 * 2.0) * (T * 1000.0 / (2.0 * M_PI));
    EXPECT_NEAR(counts, std::round(counts), 1e-9);  // whole counts
    sum += robot.outputs()[3];
  }
  // Over 1 s the counts add up to floor(3 rad * 1000 / 2 pi) = 477 per wheel.
  EXPECT_NEAR(sum * T, 0.075 * 477.0 * 2.0 * M_PI / 1000.0, 1e-12);
}

TEST(DifferentialDrive, VariantsDrawTheSimulatorsRadii) {
  DifferentialDriveModel model;
  model.wheel_radius_tolerance = 0.01;
  const DifferentialDrivePlant robot(model, {}, 0.01, Variant::trial(1, 4));
  NormalNoise noise(mix_seed(1, 4));  // tuning/simulator's trial stream
  EXPECT_DOUBLE_EQ(robot.left_radius_m(), 0.075 * (1.0 + noise(0.01)));
  EXPECT_DOUBLE_EQ(robot.right_radius_m(), 0.075 * (1.0 + noise(0.01)));
  const DifferentialDrivePlant nominal(model, {}, 0.01, Variant::nominal(1, 4));
  EXPECT_EQ(nominal.left_radius_m(), 0.075);
}

}  // namespace
}  // namespace flcgen::sim
