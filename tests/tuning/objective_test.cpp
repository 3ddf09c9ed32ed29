// The tuning objective: each RMSE divided by the paper's Table 3 figure for its speed and plant,
// combined as a weighted mean or as the worst weighted cell, recomputed here from simulate() and
// a copy of Table 3 typed in by hand; and the penalty that keeps NaN away from the optimiser.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "optimizer/objective.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;

const Spec& paper_spec() {
  static const Spec spec = load_spec(test_support::paper_spec_path());
  return spec;
}

// 10 m along x from the origin: the robot starts on it with its heading and never leaves it.
constexpr const char* kLineScenario = R"(name: line_10m
start: {x_m: 0.0, y_m: 0.0, heading_deg: 0.0}
segments:
  - line: {length_m: 10.0}
)";

// 4 m along x, then a 90-degree corner and 12 m along y: a disturbance every controller sees.
constexpr const char* kCornerScenario = R"(name: corner_16m
start: {x_m: 0.0, y_m: 0.0, heading_deg: 0.0}
segments:
  - line: {length_m: 4.0}
  - line: {length_m: 12.0, heading_deg: 90.0}
)";

Scenario scenario_from(const char* text) {
  TempDir dir;
  return load_scenario(dir.write("scenario.yaml", text));
}

// Table 3 of Nguyen & Vu (2021), typed in again from the paper rather than read from
// simulator/paper_reference.hpp: x, y, v, omega at 0.3, 0.6, 1.2 m/s.
struct Table3Row {
  double speed_mps;
  double simulation[4], experiment[4];
};
constexpr Table3Row kTable3[] = {
    {0.3, {0.006, 0.006, 0.0, 0.05}, {0.009, 0.008, 0.006, 0.064}},
    {0.6, {0.014, 0.012, 0.0, 0.082}, {0.015, 0.013, 0.007, 0.085}},
    {1.2, {0.019, 0.013, 0.0, 0.11}, {0.025, 0.017, 0.009, 0.124}},
};

TuningSection objective_section(std::vector<double> speeds, ObjectiveCombination combine, double wx, double wy,
                                double wv, double womega, const std::string& plant = "ideal", int trials = 1) {
  TuningSection tuning;
  tuning.speeds_mps = std::move(speeds);
  tuning.combine = combine;
  tuning.weight_x = wx;
  tuning.weight_y = wy;
  tuning.weight_v = wv;
  tuning.weight_omega = womega;
  tuning.plant = plant;
  tuning.trials = trials;
  tuning.seed = 5;
  return tuning;
}

TEST(Objective, ZeroErrorIsZeroForBothCombinations) {
  const Scenario line = scenario_from(kLineScenario);
  for (ObjectiveCombination combine : {ObjectiveCombination::kWeightedSum, ObjectiveCombination::kMinimax}) {
    SCOPED_TRACE(combine == ObjectiveCombination::kMinimax ? "minimax" : "weighted_sum");
    // Along x nothing rounds off the line: y, v and omega are exactly 0, x is below 1e-12 m.
    const Objective exact(objective_section({0.3, 0.6, 1.2}, combine, 0, 1, 1, 1), {line}, 1);
    const ObjectiveResult zero = exact.evaluate(paper_spec());
    EXPECT_FALSE(zero.penalised);
    EXPECT_EQ(zero.value, 0.0);
    ASSERT_EQ(zero.cells.size(), 12u);  // 1 scenario x 3 speeds x 4 metrics

    const Objective with_x(objective_section({0.3, 0.6, 1.2}, combine, 1, 1, 0, 1), {line}, 1);
    const ObjectiveResult almost = with_x.evaluate(paper_spec());
    EXPECT_FALSE(almost.penalised);
    EXPECT_LT(almost.value, 1e-9);
    EXPECT_GE(almost.value, 0.0);
  }
}

TEST(Objective, CellsAreNormalisedByTable3AndVByTheExperimentColumn) {
  const Scenario line = scenario_from(kLineScenario);
  for (const std::string plant : {"ideal", "realistic"}) {
    SCOPED_TRACE(plant);
    const Objective objective(objective_section({1.2, 0.3, 0.6}, ObjectiveCombination::kWeightedSum, 1, 2, 3, 4, plant),
                              {line}, 1);
    const ObjectiveResult result = objective.evaluate(paper_spec());
    ASSERT_EQ(result.cells.size(), 12u);
    const std::vector<int> row_of_speed = {2, 0, 1};  // the order the speeds were given in
    const char* metrics[] = {"x", "y", "v", "omega"};
    const double weights[] = {1, 2, 3, 4};
    for (size_t s = 0; s < 3; ++s)
      for (size_t m = 0; m < 4; ++m) {
        const ObjectiveCell& cell = result.cells[4 * s + m];
        const Table3Row& row = kTable3[row_of_speed[s]];
        SCOPED_TRACE(testing::Message() << cell.speed_mps << " m/s " << cell.metric);
        EXPECT_EQ(cell.scenario, "line_10m");
        EXPECT_EQ(cell.speed_mps, row.speed_mps);
        EXPECT_STREQ(cell.metric, metrics[m]);
        EXPECT_EQ(cell.weight, weights[m]);
        // The simulation column has v = 0; v is always divided by the experiment's figure.
        const double expected = m == 2 || plant == "realistic" ? row.experiment[m] : row.simulation[m];
        EXPECT_EQ(cell.paper, expected);
        EXPECT_GT(cell.paper, 0.0);
        EXPECT_EQ(cell.ratio(), cell.value / expected);
      }
  }
}

TEST(Objective, CombinationsMatchSimulateByHand) {
  const Scenario corner = scenario_from(kCornerScenario);
  const Spec& spec = paper_spec();
  const Engine engine(spec);
  const auto controller = [&engine](const double* inputs) { return engine.evaluate(inputs); };

  const double weights[] = {1.0, 2.0, 0.0, 0.5};  // x, y, v, omega: v is 0 with the ideal plant anyway
  double sum = 0.0, weight_sum = 0.0, worst = 0.0, largest_ratio = 0.0;
  for (const Table3Row& row : kTable3) {
    SimulationOptions options;
    options.speed_mps = row.speed_mps;
    const TrackingMetrics m = simulate(spec, controller, corner.path, options);
    ASSERT_FALSE(m.diverged);
    const double values[] = {m.rmse_x_m, m.rmse_y_m, m.rmse_v_mps, m.rmse_omega_radps};
    for (int k = 0; k < 4; ++k) {
      if (weights[k] == 0.0) continue;
      const double ratio = values[k] / row.simulation[k];
      sum += weights[k] * ratio;
      weight_sum += weights[k];
      worst = std::max(worst, weights[k] * ratio);
      largest_ratio = std::max(largest_ratio, ratio);
    }
  }
  ASSERT_GT(worst, 0.1);  // the corner disturbs every speed: a case with real error

  const Objective weighted(objective_section({0.3, 0.6, 1.2}, ObjectiveCombination::kWeightedSum, 1, 2, 0, 0.5),
                           {corner}, 2);
  const ObjectiveResult mean = weighted.evaluate(spec);
  EXPECT_FALSE(mean.penalised);
  EXPECT_NEAR(mean.value, sum / weight_sum, 1e-12 * sum / weight_sum);
  EXPECT_NEAR(mean.worst()->ratio(), largest_ratio, 1e-12 * largest_ratio);

  const Objective minimax(objective_section({0.3, 0.6, 1.2}, ObjectiveCombination::kMinimax, 1, 2, 0, 0.5), {corner},
                          1);
  const ObjectiveResult max = minimax.evaluate(spec);
  EXPECT_FALSE(max.penalised);
  EXPECT_NEAR(max.value, worst, 1e-12 * worst);
  EXPECT_GT(max.value, mean.value);  // the worst weighted cell is above the weighted mean here
  EXPECT_NE(max.worst()->weight, 0.0);

  // Two scenarios: the same cells twice over, so the weighted mean is unchanged and so is the max.
  const Objective twice(objective_section({0.3, 0.6, 1.2}, ObjectiveCombination::kWeightedSum, 1, 2, 0, 0.5),
                        {corner, corner}, 2);
  const ObjectiveResult doubled = twice.evaluate(spec);
  EXPECT_EQ(doubled.cells.size(), 24u);
  EXPECT_NEAR(doubled.value, mean.value, 1e-12 * mean.value);
}

TEST(Objective, RealisticTrialsAreAveragedAndThreadCountDoesNotMatter) {
  const Scenario corner = scenario_from(kCornerScenario);
  const Spec& spec = paper_spec();
  const Engine engine(spec);
  const auto controller = [&engine](const double* inputs) { return engine.evaluate(inputs); };

  const TuningSection tuning = objective_section({0.6}, ObjectiveCombination::kWeightedSum, 0, 0, 1, 0, "realistic", 3);
  double v_sum = 0.0;
  for (int trial = 0; trial < 3; ++trial) {
    SimulationOptions options;
    options.speed_mps = 0.6;
    options.plant = PlantKind::kRealistic;
    options.seed = tuning.seed;
    options.trial = trial;
    v_sum += simulate(spec, controller, corner.path, options).rmse_v_mps;
  }
  const ObjectiveResult one = Objective(tuning, {corner}, 1).evaluate(spec);
  const ObjectiveResult two = Objective(tuning, {corner}, 2).evaluate(spec);
  EXPECT_FALSE(one.penalised);
  // Only v is weighted: the objective is its mean over trials divided by 0.007 (experiment, 0.6 m/s).
  EXPECT_NEAR(one.value, v_sum / 3.0 / 0.007, 1e-12 * one.value);
  EXPECT_GT(one.value, 0.0);
  EXPECT_EQ(one.value, two.value);
  for (size_t k = 0; k < one.cells.size(); ++k) EXPECT_EQ(one.cells[k].value, two.cells[k].value) << k;
}

TEST(Objective, SpeedsWithoutATable3FigureAreSpecErrors) {
  for (double speed : {0.5, 0.9, 1.5, 0.31}) {
    SCOPED_TRACE(speed);
    TuningSection tuning = objective_section({0.3, speed}, ObjectiveCombination::kWeightedSum, 1, 1, 0, 1);
    tuning.where = {"specs/x.yaml", 88, 3};
    try {
      const Objective objective(tuning, {}, 1);
      ADD_FAILURE() << "expected a SpecError";
    } catch (const SpecError& e) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", speed);
      EXPECT_EQ(e.message(), std::string("tuning.objective.speeds_mps: ") + text +
                                 " m/s has no figure in the paper's Table 3 to normalise by (0.3, 0.6 or 1.2)");
      EXPECT_EQ(e.where().str(), "specs/x.yaml:88:3");
    }
  }
  // From a spec file, the error points at its tuning section.
  TempDir dir;
  const std::string text = test_support::replace_once(test_support::read_text(test_support::paper_spec_path()),
                                                      "speeds_mps: [0.3, 0.6, 1.2]", "speeds_mps: [0.3, 0.45]");
  const std::string path = dir.write("spec.yaml", text);
  const Spec spec = load_spec(path);
  try {
    const Objective objective(*spec.tuning, {}, 1);
    ADD_FAILURE() << "expected a SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.message(), "tuning.objective.speeds_mps: 0.45 m/s has no figure in the paper's Table 3 to normalise by "
                           "(0.3, 0.6 or 1.2)");
    const auto [line, column] = test_support::locate(text, "  breakpoints:", "breakpoints");
    EXPECT_EQ(e.where().str(), path + ":" + std::to_string(line) + ":" + std::to_string(column));
  }
}

// Unstable variants of the paper controller: on the corner they turn away from the path until
// the position error passes 5 m, and the objective must score exactly the penalty.
TEST(Objective, DivergenceScoresThePenaltyNeverNaN) {
  const Scenario corner = scenario_from(kCornerScenario);
  Spec flipped_convention = paper_spec();
  flipped_convention.heading_error_sign = HeadingErrorSign::kTargetMinusRobot;
  Spec wrong_sign = paper_spec();
  for (OutputTerm& term : wrong_sign.outputs[0].terms) term.value = -term.value;
  Spec not_a_number = paper_spec();
  for (OutputTerm& term : not_a_number.outputs[0].terms)
    if (term.value != 0.0) term.value = std::nan("");

  for (ObjectiveCombination combine : {ObjectiveCombination::kWeightedSum, ObjectiveCombination::kMinimax}) {
    const Objective objective(objective_section({0.3, 0.6, 1.2}, combine, 1, 1, 0, 1), {corner}, 2);
    for (const auto& [what, spec] : {std::pair<const char*, const Spec*>{"heading error target - robot", &flipped_convention},
                                     {"output constants negated", &wrong_sign},
                                     {"NaN output constants", &not_a_number}}) {
      SCOPED_TRACE(what);
      const ObjectiveResult result = objective.evaluate(*spec);
      EXPECT_TRUE(result.penalised);
      EXPECT_EQ(result.value, kDivergencePenalty);
      EXPECT_FALSE(std::isnan(result.value));
      EXPECT_EQ(result.cells.size(), 12u);  // the cells are still reported
    }
    // The paper controller itself does not diverge on the corner.
    EXPECT_FALSE(objective.evaluate(paper_spec()).penalised);
    EXPECT_LT(objective.evaluate(paper_spec()).value, kDivergencePenalty / 10);
  }
}

}  // namespace
}  // namespace flcgen
