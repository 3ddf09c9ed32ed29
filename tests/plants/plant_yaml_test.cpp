// The plant and signal sections of a spec: the shipped examples, and every kind of mistake
// with its file:line:col.
#include <cmath>

#include <gtest/gtest.h>

#include "loop/closed_loop.hpp"
#include "plant/plant_yaml.hpp"
#include "plant_test_util.hpp"
#include "signal/signal_yaml.hpp"

namespace flcgen::sim {
namespace {

using testing::load_plant;
using testing::plant_error;
using testing::TempYaml;

// The true output of a plant after `steps` periods of a constant input.
OutputVector hold(Plant& plant, double input, int steps) {
  plant.reset();
  for (int k = 0; k < steps; ++k) {
    plant.set_input(0, input);
    plant.step();
  }
  plant.observe();
  return plant.true_outputs();
}

TEST(PlantYaml, DcMotorStateSpace) {
  const PlantDescription d = load_plant("dc_motor_state_space.yaml");
  EXPECT_EQ(d.kind, PlantDescription::Kind::kStateSpace);
  const PlantSignature s = d.signature();
  EXPECT_EQ(s.states, (std::vector<std::string>{"omega", "current"}));
  EXPECT_EQ(s.inputs, std::vector<std::string>{"voltage"});
  ASSERT_EQ(d.options.actuators.size(), 1u);
  EXPECT_EQ(d.options.actuators[0].min, -12.0);
  EXPECT_EQ(d.options.actuators[0].rate_per_s, 1000.0);
  EXPECT_EQ(d.options.sensors[0].quantum, 0.001);
  const auto plant = instantiate(d, 0.01);
  // DC gain K / (b R + K^2) rad/s per volt.
  EXPECT_NEAR(hold(*plant, 1.0, 1000)[0], 0.01 / (0.1 * 1.0 + 0.01 * 0.01), 1e-9);
  // A variant perturbs J and b (10%): another gain, the same for the same variant.
  const auto v1 = instantiate(d, 0.01, Variant::trial(1, 1)), v1b = instantiate(d, 0.01, Variant::trial(1, 1));
  const std::vector<double> p = parameter_values(d.parameters, Variant::trial(1, 1));
  EXPECT_NEAR(hold(*v1, 1.0, 3000)[0], 0.01 / (p[1] * 1.0 + 0.01 * 0.01), 1e-9);
  EXPECT_EQ(hold(*v1, 1.0, 100)[0], hold(*v1b, 1.0, 100)[0]);
}

TEST(PlantYaml, DcMotorTransferFunctionEqualsTheStateSpace) {
  const auto ss = instantiate(load_plant("dc_motor_state_space.yaml"), 0.01);
  const auto tf = instantiate(load_plant("dc_motor_transfer_function.yaml"), 0.01);
  EXPECT_EQ(tf->state_count(), 2);
  ss->reset();
  tf->reset();
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    ss->observe();
    tf->observe();
    worst = std::max(worst, std::abs(ss->true_outputs()[0] - tf->true_outputs()[0]));
    const double u = (k / 37) % 2 ? 6.0 : -3.0;
    ss->set_input(0, u);
    tf->set_input(0, u);
    ss->step();
    tf->step();
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(PlantYaml, WaterTankSettlesAtTorricellisLevelAndDrainsToZero) {
  const PlantDescription d = load_plant("water_tank.yaml");
  const auto tank = instantiate(d, 0.1);
  EXPECT_EQ(tank->signature().outputs, std::vector<std::string>{"level_m"});
  // q = a sqrt(2 g h): h = (q / a)^2 / (2 g).
  EXPECT_NEAR(hold(*tank, 0.02, 6000)[0], (0.02 / 0.01) * (0.02 / 0.01) / (2 * 9.81), 1e-9);
  EXPECT_EQ(hold(*tank, 0.0, 1000)[0], 0.0);
  EXPECT_NEAR(tank->state()[0], 0.0, 0.0);
}

TEST(PlantYaml, CartPendulumFallsWithoutControl) {
  const auto pendulum = instantiate(load_plant("cart_pendulum.yaml"), 0.01);
  EXPECT_EQ(pendulum->state_count(), 4);
  LoopOptions options;
  options.duration_s = 5.0;
  options.tracked_output = 1;
  const RunMetrics m =
      run_loop(*pendulum, Signal::constant(0.0), {}, [](double, const OutputVector&, double) { return 0.0; }, options).metrics;
  EXPECT_TRUE(m.diverged);
  EXPECT_GT(m.divergence_time_s, 0.3);
  EXPECT_LT(m.divergence_time_s, 1.5);
  EXPECT_EQ(m.divergence.kind, DivergenceKind::kStateBound);
  EXPECT_EQ(m.divergence.index, 2);
}

TEST(PlantYaml, ThermalDeadTimeRoundsToPeriods) {
  const PlantDescription d = load_plant("thermal_dead_time.yaml");
  EXPECT_EQ(instantiate(d, 1.0)->dead_time_periods(), 15);
  EXPECT_EQ(instantiate(d, 0.4)->dead_time_periods(), 38);  // 37.5 rounds up
  const auto plant = instantiate(d, 1.0);
  // 50% heater from t = 0: 0.5 * 50 (1 - e^{-(t - 15) / 120}) from 15 s on, measured in 1/16 K.
  plant->reset();
  for (int k = 0; k <= 200; ++k) {
    plant->observe();
    const double t = k * 1.0;
    const double expected = t <= 15 ? 0.0 : 25.0 * (1 - std::exp(-(t - 15) / 120.0));
    EXPECT_NEAR(plant->true_outputs()[0], expected, 1e-9) << t;
    EXPECT_EQ(plant->outputs()[0], 0.0625 * std::round(expected / 0.0625)) << t;
    plant->set_input(0, 50.0);
    plant->step();
  }
}

struct ErrorCase {
  const char* name;
  const char* yaml;
  const char* error;  // line:col: message
};

class PlantYamlErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(PlantYamlErrors, AreLocatedAndSayWhatWasExpected) { EXPECT_EQ(plant_error(GetParam().yaml), GetParam().error); }

const ErrorCase kErrors[] = {
    {"unknown_type", "plant:\n  type: statespace\n",
     "2:9: plant.type: expected one of state_space, transfer_function, ode, differential_drive, got 'statespace'"},
    {"key_typo", "plant:\n  type: state_space\n  A: [[-1]]\n  Bb: [[1]]\n  C: [[1]]\n",
     "4:3: plant: unknown key 'Bb' (did you mean 'B'?); expected one of type, parameters, actuators, sensors, "
     "dead_time_s, dead_time_periods, initial_state, initial_input, divergence_bounds, A, B, C, D, states, inputs, outputs"},
    {"key_of_another_type", "plant:\n  type: transfer_function\n  numerator: [1]\n  denominator: [1, 1]\n  A: [[1]]\n",
     "5:3: plant: unknown key 'A'; expected one of type, parameters, actuators, sensors, dead_time_s, dead_time_periods, "
     "initial_state, initial_input, divergence_bounds, numerator, denominator, states, inputs, outputs"},
    {"b_rows", "plant:\n  type: state_space\n  A: [[0, 1], [-2, -3]]\n  B: [[1]]\n  C: [[1, 0]]\n",
     "4:6: plant.B: B has 1 row; A has 2 rows"},
    {"c_columns", "plant:\n  type: state_space\n  A: [[0, 1], [-2, -3]]\n  B: [[0], [1]]\n  C: [[1, 0, 0]]\n",
     "5:6: plant.C: C has 3 columns; A has 2 columns"},
    {"d_shape", "plant:\n  type: state_space\n  A: [[-1]]\n  B: [[1]]\n  C: [[1]]\n  D: [[0, 0]]\n",
     "6:6: plant.D: D has 2 columns; B has 1 column"},
    {"ragged", "plant:\n  type: state_space\n  A: [[0, 1], [-2]]\n  B: [[0], [1]]\n  C: [[1, 0]]\n",
     "3:15: plant.A[1]: A row 1 has 1 entries, row 0 has 2; expected a rectangular matrix"},
    {"not_square", "plant:\n  type: state_space\n  A: [[0, 1]]\n  B: [[0]]\n  C: [[1, 0]]\n",
     "3:6: plant.A: A must be square; it has 1 row and 2 columns"},
    {"improper", "plant:\n  type: transfer_function\n  numerator: [1, 0, 0]\n  denominator: [1, 1]\n",
     "3:14: plant.numerator: the transfer function is improper: the numerator has degree 2, the denominator 1; "
     "expected a numerator of degree at most the denominator's"},
    {"zero_denominator", "plant:\n  type: transfer_function\n  numerator: [1]\n  denominator: [0, 0]\n",
     "4:16: plant.denominator: the denominator is zero"},
    {"unknown_symbol", "plant:\n  type: state_space\n  parameters: {J: 0.01, b: 0.1}\n  A: [[-b/Jm]]\n  B: [[1]]\n  C: [[1]]\n",
     "4:11: plant.A[0][0]: in '-b/Jm': unknown name 'Jm'; expected a function, a number or one of: parameter J, parameter b"},
    {"syntax_quoted", "plant:\n  type: state_space\n  parameters: {J: 0.01}\n  A: [[\"-(1/J\"]]\n  B: [[1]]\n  C: [[1]]\n",
     "4:14: plant.A[0][0]: in '-(1/J': Missing parenthesis"},
    {"not_finite", "plant:\n  type: state_space\n  parameters: {z: 0}\n  A: [[1/z]]\n  B: [[1]]\n  C: [[1]]\n",
     "4:8: plant.A[0][0]: '1/z' is inf for the parameters' values; expected a finite number"},
    {"sigma_too_large", "plant:\n  type: transfer_function\n  parameters: {K: {value: 1, relative_sigma: 0.5}}\n  numerator: [K]\n  denominator: [1, 1]\n",
     "3:46: plant.parameters.K.relative_sigma: expected a relative sigma from 0 to below 1/3 (a perturbation of up to 3 "
     "sigma keeps the sign), got 0.5"},
    {"reserved_name", "plant:\n  type: ode\n  states: [sin]\n  inputs: [u]\n  derivatives: {sin: u}\n",
     "3:12: plant.states[0]: 'sin' cannot be used: 'sin' is a function or constant of the expression language"},
    {"missing_derivative", "plant:\n  type: ode\n  states: [x, v]\n  inputs: [u]\n  derivatives: {x: v}\n",
     "5:16: plant.derivatives: missing the derivative of state 'v'"},
    {"derivative_of_unknown_state", "plant:\n  type: ode\n  states: [x]\n  inputs: [u]\n  derivatives: {x: u, y: 1}\n",
     "5:23: plant.derivatives: unknown state 'y'; expected one of x"},
    {"ode_unknown_symbol", "plant:\n  type: ode\n  states: [h]\n  inputs: [q]\n  parameters: {a: 0.1}\n  derivatives:\n    h: q - a*sqrt(2*g*h)\n",
     "7:21: plant.derivatives.h: in 'q - a*sqrt(2*g*h)': unknown name 'g'; expected a function, a number or one of: "
     "state h, input q, parameter a, time t"},
    {"ode_syntax", "plant:\n  type: ode\n  states: [h]\n  inputs: [q]\n  derivatives:\n    h: \"q - * 2\"\n",
     "6:13: plant.derivatives.h: in 'q - * 2': Unexpected operator \"*\" found"},
    {"dead_time_twice", "plant:\n  type: transfer_function\n  numerator: [1]\n  denominator: [1, 1]\n  dead_time_s: 1\n  dead_time_periods: 3\n",
     "6:22: plant.dead_time_periods: give the dead time in seconds or in periods, not both"},
    {"actuator_of_unknown_input", "plant:\n  type: transfer_function\n  numerator: [1]\n  denominator: [1, 1]\n  inputs: [u]\n  actuators: {v: {min: 0, max: 1}}\n",
     "6:15: plant.actuators: unknown input 'v'; expected one of u"},
    {"actuator_limits_inverted", "plant:\n  type: transfer_function\n  numerator: [1]\n  denominator: [1, 1]\n  actuators: {u1: {min: 1, max: 0}}\n",
     "5:19: plant.actuators.u1: expected min < max, got 1 and 0"},
    {"initial_state_length", "plant:\n  type: transfer_function\n  numerator: [1]\n  denominator: [1, 1]\n  initial_state: [1, 2]\n",
     "5:18: plant.initial_state: expected a list of 1 values, got 2"},
    {"drive_radius", "plant:\n  type: differential_drive\n  wheel_radius_m: 0\n  track_width_m: 0.4\n",
     "3:19: plant.wheel_radius_m: expected a number > 0, got 0"},
};

INSTANTIATE_TEST_SUITE_P(Plants, PlantYamlErrors, ::testing::ValuesIn(kErrors),
                         [](const ::testing::TestParamInfo<ErrorCase>& param_info) { return std::string(param_info.param.name); });

TEST(PlantYaml, ZeroOrderHoldOverflowIsFoundWithThePeriod) {
  const TempYaml file("plant:\n  type: state_space\n  A: [[800]]\n  B: [[1]]\n  C: [[1]]\n");
  const PlantDescription d = parse_plant(testing::plant_section(file.path()));
  check_plant(d, 0.5);  // e^400 is finite
  try {
    check_plant(d, 1.0);
    FAIL() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(std::string(e.message()).rfind("plant: the zero-order-hold discretisation overflows", 0), 0u) << e.message();
  }
}

// Signals ---------------------------------------------------------------------------------------

Signal signal_from(const std::string& yaml, bool allow_noise = true) {
  const TempYaml file("reference: " + yaml + "\n");
  const YamlValue root = YamlValue::load_file(file.path());
  return parse_signal(MapReader(root, {"reference"}).required("reference"), allow_noise);
}

std::string signal_error(const std::string& yaml, bool allow_noise = true) {
  try {
    (void)signal_from(yaml, allow_noise);
  } catch (const SpecError& e) {
    return std::to_string(e.where().line) + ":" + std::to_string(e.where().column) + ": " + e.message();
  }
  return "";
}

TEST(SignalYaml, EachKind) {
  EXPECT_EQ(signal_from("2.5").mean_at(3.0), 2.5);
  EXPECT_EQ(signal_from("{type: constant, value: -1}").mean_at(0.0), -1.0);
  const Signal step = signal_from("{type: step, at_s: 0.5, from: 1, to: 3}");
  EXPECT_EQ(step.mean_at(0.4), 1.0);
  EXPECT_EQ(step.mean_at(0.5), 3.0);
  EXPECT_DOUBLE_EQ(signal_from("{type: ramp, start_s: 1, slope_per_s: 2}").mean_at(1.5), 1.0);
  EXPECT_DOUBLE_EQ(signal_from("{type: sine, amplitude: 2, frequency_hz: 0.5, offset: 1}").mean_at(0.5), 3.0);
  EXPECT_DOUBLE_EQ(signal_from("{type: piecewise_linear, points: [[0, 0], [2, 4]]}").mean_at(0.5), 1.0);
  const Signal sum = signal_from("[{type: step, to: 1}, {type: noise, sigma: 0.1, mean: 0.5}]");
  EXPECT_TRUE(sum.is_random());
  EXPECT_DOUBLE_EQ(sum.mean_at(1.0), 1.5);
}

TEST(SignalYaml, CsvTableRelativeToTheYamlFile) {
  const std::string csv_name = "flcgen_plants_reference.csv";
  const std::string csv_path = (std::filesystem::temp_directory_path() / csv_name).string();
  std::ofstream(csv_path) << "# set-point profile\nt_s, speed_radps\n0, 0\n1.0, 10\n\n3.0, 10\n4, -5\n";
  const Signal s = signal_from("{type: csv, file: " + csv_name + ", time_column: t_s, value_column: speed_radps}");
  EXPECT_DOUBLE_EQ(s.mean_at(0.25), 2.5);
  EXPECT_DOUBLE_EQ(s.mean_at(2.0), 10.0);
  EXPECT_DOUBLE_EQ(s.mean_at(3.5), 2.5);
  EXPECT_DOUBLE_EQ(s.mean_at(9.0), -5.0);
  std::ofstream(csv_path) << "t_s,speed\n0,0\n1,x\n";
  try {
    (void)signal_from("{type: csv, file: " + csv_name + ", time_column: t_s, value_column: speed}");
    FAIL() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()), csv_path + ":3:3: expected a number, got 'x'");
  }
  std::ofstream(csv_path) << "0,0\n2,1\n1.5,3\n";
  try {
    (void)signal_from("{type: csv, file: " + csv_name + "}");
    FAIL() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()), csv_path + ":3:1: time 1.5 is before the previous row's 2; expected non-decreasing times");
  }
  std::ofstream(csv_path) << "time,value\n0,0\n";
  EXPECT_EQ(signal_error("{type: csv, file: " + csv_name + ", value_column: level}"),
            "1:1: no value column 'level'; the header names time, value");
  std::filesystem::remove(csv_path);
}

TEST(SignalYaml, Errors) {
  EXPECT_EQ(signal_error("{type: step, at_s: 1}"), "1:12: reference: missing required field 'to'");
  EXPECT_EQ(signal_error("{type: step, to: 1, slope_per_s: 2}"),
            "1:32: reference: unknown key 'slope_per_s'; expected one of type, at_s, from, to");
  EXPECT_EQ(signal_error("{type: noise, sigma: 1}", false),
            "1:19: reference.type: expected one of constant, step, ramp, sine, piecewise_linear, csv, got 'noise'");
  EXPECT_EQ(signal_error("{type: piecewise_linear, points: [[0, 1], [2, 3], [1, 4]]}"),
            "1:62: reference.points[2]: time 1 is before the previous point's 2; expected [t_s, value] pairs with "
            "non-decreasing times");
  EXPECT_EQ(signal_error("{type: sine, amplitude: 1, frequency_hz: -2}"),
            "1:53: reference.frequency_hz: expected a frequency >= 0, got -2");
}

TEST(SignalYaml, DisturbancesNameThePlantsChannels) {
  const PlantSignature s = load_plant("dc_motor_state_space.yaml").signature();
  const TempYaml file(
      "disturbances:\n  - {input: voltage, signal: {type: step, at_s: 2, to: -1}}\n  - {output: speed, signal: {type: noise, sigma: 0.01}}\n");
  const YamlValue root = YamlValue::load_file(file.path());
  const std::vector<Disturbance> d = parse_disturbances(MapReader(root, {"disturbances"}).required("disturbances"), s);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].target, Disturbance::Target::kInput);
  EXPECT_EQ(d[0].signal.mean_at(3.0), -1.0);
  EXPECT_EQ(d[1].target, Disturbance::Target::kOutput);
  const TempYaml bad("disturbances:\n  - {input: current, signal: 1}\n");
  try {
    const YamlValue r = YamlValue::load_file(bad.path());
    (void)parse_disturbances(MapReader(r, {"disturbances"}).required("disturbances"), s);
    FAIL() << "no error";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 13);
    EXPECT_EQ(e.message(), "disturbances[0].input: the plant has no input 'current'; expected one of voltage");
  }
}

}  // namespace
}  // namespace flcgen::sim
