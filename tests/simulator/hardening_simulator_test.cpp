// Issue 13 in the simulator: a run's step count is a number of steps or an error, never a
// converted overflow, and a scenario's size is bounded where it is read.
#include <gtest/gtest.h>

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

TEST(Hardening, F03_AScenarioWithMoreSegmentsThanTheLimitIsALocatedError) {
  TempDir dir;
  std::string text = "name: many\nsegments:\n";
  constexpr long kLimit = 100000;
  for (long k = 0; k <= kLimit; ++k) text += "  - line: {length_m: 1}\n";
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
