// Issue 13 in the simulator: a run's step count is a number of steps or an error, never a
// converted overflow, and a scenario's size is bounded where it is read.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "fuzzy/engine.hpp"
#include "simulator/simulator.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;

TEST(Hardening, F02_AStepCountBeyondWhatALongHoldsIsAnErrorNotAnEmptyRun) {
  const Spec spec = load_spec(test_support::paper_spec_path());
  const Engine engine(spec);
  const auto controller = [&engine](const double* inputs) { return engine.evaluate(inputs); };
  const Scenario scenario = load_scenario(test_support::scenario_path("s_curve_40m"));
  for (double speed : {1e-300, 1e-30, 1e70}) {
    SCOPED_TRACE(speed);
    SimulationOptions options;
    options.speed_mps = speed;
    EXPECT_THROW(simulate(spec, controller, scenario.path, options), std::invalid_argument);
  }
}

// The count commands compare with --max-steps before any run starts, and the loop's own guard.
TEST(Hardening, F02_F03_ThePlannedStepCountIsTheLoopsAndBoundedWhereItIsConverted) {
  const Spec spec = load_spec(test_support::paper_spec_path());
  const Engine engine(spec);
  const auto controller = [&engine](const double* inputs) { return engine.evaluate(inputs); };
  const Scenario scenario = load_scenario(test_support::scenario_path("paper_60m"));
  for (double speed : {0.3, 0.6, 1.2}) {
    SimulationOptions options;
    options.speed_mps = speed;
    const TrackingMetrics metrics = simulate(spec, controller, scenario.path, options);
    EXPECT_EQ(static_cast<double>(metrics.steps), planned_step_count(scenario.path, speed, spec.control_period_s));
  }
  EXPECT_EQ(planned_step_count(scenario.path, 0.3, 0.01), 20000.0);
  EXPECT_EQ(planned_step_count(scenario.path, 1e-300, 1e-10), HUGE_VAL);
  EXPECT_EQ(checked_step_count(scenario.path, 1.2, 0.01), 5000);
  try {
    checked_step_count(scenario.path, 1e-300, 0.01);
    ADD_FAILURE() << "converted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "a run at 1e-300 m/s over 60 m takes 6e+303 control periods of 0.01 s, more than 1e+15");
  }
}

TEST(Hardening, F03_AScenarioWithMoreSegmentsThanTheLimitIsALocatedError) {
  TempDir dir;
  std::string text = "name: many\nsegments:\n";
  static_assert(kMaxScenarioSegments == 100000);
  for (long k = 0; k <= kMaxScenarioSegments; ++k) text += "  - line: {length_m: 1}\n";
  const std::string path = dir.write("many.yaml", text);
  try {
    load_scenario(path);
    ADD_FAILURE() << "loaded";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.where().str(), path + ":3:3");
    EXPECT_EQ(e.message(), "segments: 100001 segments, more than the limit of 100000 per scenario");
  }
}

}  // namespace
}  // namespace flcgen
