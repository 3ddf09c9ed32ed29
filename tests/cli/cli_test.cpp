// The flcgen binary end to end: exit codes, what goes to stdout and stderr, and that every
// number it prints is the number the library computes in-process.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzzy/engine.hpp"
#include "simulator/experiment.hpp"
#include "simulator/report.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;
using test_support::read_text;

using CommandResult = test_support::FlcgenRun;
using test_support::lines_of;
const auto& quoted = test_support::shell_quoted;

std::vector<double> csv_numbers(const std::string& line) {
  std::vector<double> values;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) {
    char* end = nullptr;
    values.push_back(std::strtod(cell.c_str(), &end));
    if (*end != '\0') throw std::runtime_error("not a number: '" + cell + "' in '" + line + "'");
  }
  return values;
}

const std::string& paper() { return test_support::paper_spec_path(); }
const std::string kPaperScenario = test_support::scenario_path("paper_60m");

TEST(CliCheck, PaperSpecExitsZeroAndPrintsTheWarning) {
  TempDir dir;
  const CommandResult run = test_support::run_flcgen(dir, "check " + quoted(paper()));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const auto [line, column] = test_support::locate(read_text(paper()), "VBL: [BR, VBR, VBR, VBR, VBL]", "VBL]");
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_EQ(lines.size(), 2u) << run.out;
  EXPECT_EQ(lines[0], paper() + ":" + std::to_string(line) + ":" + std::to_string(column) +
                          ": warning: rule (heading_error VBL, velocity VF) -> VBL (-5) breaks the monotone pattern of "
                          "the rule table: along heading_error, the other 8 cells of velocity VF are non-increasing; "
                          "every other cell of heading_error VBL turns the other way (positive omega)");
  EXPECT_EQ(lines[1], paper() + ": 2 inputs, 45 rules: 0 errors, 1 warnings");

  const CommandResult strict = test_support::run_flcgen(dir, "check --werror " + quoted(paper()));
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_EQ(strict.out, run.out);
}

TEST(CliCheck, CoverageGapExitsOne) {
  TempDir dir;
  const std::string spec = test_support::data_path("coverage_gap.yaml");
  const CommandResult run = test_support::run_flcgen(dir, "check " + quoted(spec));
  EXPECT_EQ(run.exit_code, 1);
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_EQ(lines.size(), 2u) << run.out;
  EXPECT_EQ(lines[0], spec + ": error: no rule fires at heading_error = 1.5, velocity = 0 (9 of 33 probe points; the "
                             "output falls back to the default 0.25)");
  EXPECT_EQ(lines[1], spec + ": 2 inputs, 4 rules: 1 errors, 0 warnings");
}

// A spec that does not load is exit 2 for every command, with the location on stderr and
// nothing at all on stdout (a script piping stdout gets no half result).
TEST(CliErrors, MalformedSpecExitsTwoWithNothingOnStdout) {
  TempDir dir;
  const std::string spec = test_support::data_path("malformed.yaml");
  const auto [line, column] = test_support::locate(read_text(spec), "rnage:", "rnage");
  const std::string where = spec + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  for (const std::string& command : {"check " + quoted(spec), "eval " + quoted(spec) + " --grid 3",
                                     "simulate " + quoted(spec) + " --scenario " + quoted(kPaperScenario) + " --json"}) {
    SCOPED_TRACE(command);
    const CommandResult run = test_support::run_flcgen(dir, command);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(run.err.rfind(where, 0), 0u) << run.err;
    EXPECT_NE(run.err.find("unknown key 'rnage' (did you mean 'range'?)"), std::string::npos) << run.err;
  }
}

TEST(CliEval, GridOfFiveIsTwentySixLinesOfTheEnginesValues) {
  TempDir dir;
  const CommandResult run = test_support::run_flcgen(dir, "eval " + quoted(paper()) + " --grid 5");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_EQ(lines.size(), 26u) << run.out;
  EXPECT_EQ(lines[0], "heading_error,velocity,omega");

  const Spec spec = load_spec(paper());
  const Engine engine(spec);
  const InputVariable& h = spec.inputs[0];
  const InputVariable& v = spec.inputs[1];
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {  // the last input varies fastest
      const std::vector<double> row = csv_numbers(lines[static_cast<size_t>(1 + 5 * i + j)]);
      ASSERT_EQ(row.size(), 3u);
      EXPECT_EQ(row[0], h.min + (h.max - h.min) * i / 4);
      EXPECT_EQ(row[1], v.min + (v.max - v.min) * j / 4);
      EXPECT_EQ(row[2], engine.evaluate(row[0], row[1])) << lines[static_cast<size_t>(1 + 5 * i + j)];
    }
  // Two cells by hand: (-pi, 0) is (VBL, VS) -> BR; (0, 0.75) is the Z row.
  EXPECT_EQ(csv_numbers(lines[1])[2], 3.0);
  EXPECT_EQ(csv_numbers(lines[13])[2], 0.0);

  const CommandResult to_file = test_support::run_flcgen(dir, "eval " + quoted(paper()) + " --grid 5 -o surface.csv");
  EXPECT_EQ(to_file.exit_code, 0) << to_file.err;
  EXPECT_EQ(to_file.out, "");
  EXPECT_EQ(read_text(dir.file("surface.csv")), run.out);
}

TEST(CliEval, PointsFileValuesAreTheEngines) {
  TempDir dir;
  // Columns in the other order than the spec's inputs.
  const std::string points = dir.write("points.csv", "velocity,heading_error\n0.4,-0.1\n1.1,-2.0\n0.6,0.0\r\n\n9,-9\n");
  const CommandResult run = test_support::run_flcgen(dir, "eval " + quoted(paper()) + " --points " + quoted(points));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_EQ(lines.size(), 5u) << run.out;
  EXPECT_EQ(lines[0], "heading_error,velocity,omega");
  const Engine engine(load_spec(paper()));
  const std::vector<std::array<double, 2>> expected_inputs = {{-0.1, 0.4}, {-2.0, 1.1}, {0.0, 0.6}, {-9.0, 9.0}};
  for (size_t k = 0; k < expected_inputs.size(); ++k) {
    const std::vector<double> row = csv_numbers(lines[k + 1]);
    EXPECT_EQ(row[0], expected_inputs[k][0]);
    EXPECT_EQ(row[1], expected_inputs[k][1]);
    EXPECT_EQ(row[2], engine.evaluate(expected_inputs[k][0], expected_inputs[k][1])) << lines[k + 1];
  }
}

TEST(CliEval, BadPointsFileNamesFileLineAndColumn) {
  TempDir dir;
  struct BadRow {
    const char* what;
    std::string path;
    int line, column;  // 1-based, of the offending cell
    std::string message;
  };
  const std::vector<BadRow> rows = {
      {"a word in a number cell (0.25,fast)", test_support::data_path("bad_points.csv"), 4, 6,
       "expected a finite number, got 'fast'"},
      {"an empty cell", dir.write("empty_cell.csv", "heading_error,velocity\n0.1,0.2\n0.3,\n"), 3, 5,
       "expected a finite number, got ''"},
      {"an infinite value", dir.write("infinite.csv", "heading_error,velocity\n0.1,inf\n"), 2, 5,
       "expected a finite number, got 'inf'"},
      {"an unknown column", dir.write("unknown.csv", "heading_error,speed\n0.1,0.2\n"), 1, 15,
       "column 'speed' is not an input of the spec"},
      {"a column named twice", dir.write("twice.csv", "velocity,velocity\n0.3,0.6\n"), 1, 10,
       "column 'velocity' appears twice"},
      {"a row too short", dir.write("short.csv", "heading_error,velocity\n0.1\n"), 2, 1, "expected 2 values, got 1"},
  };
  for (const BadRow& row : rows) {
    SCOPED_TRACE(row.what);
    const CommandResult run = test_support::run_flcgen(dir, "eval " + quoted(paper()) + " --points " + quoted(row.path));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(run.err, row.path + ":" + std::to_string(row.line) + ":" + std::to_string(row.column) + ": " +
                           row.message + "\n");
  }
}

std::string simulate_args(const std::string& extra) {
  return "simulate " + quoted(paper()) + " --scenario " + quoted(kPaperScenario) + " " + extra;
}

TEST(CliSimulate, JsonFiguresAreTheInProcessSimulation) {
  TempDir dir;
  const CommandResult run = test_support::run_flcgen(dir, simulate_args("--json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json.at("spec"), "nguyen_vu_2021");
  EXPECT_EQ(json.at("scenario"), "paper_60m");
  EXPECT_EQ(json.at("plant"), "ideal");
  EXPECT_EQ(json.at("trials"), 1);
  EXPECT_NEAR(json.at("path_length_m").get<double>(), 60.0, 1e-9);

  const Spec spec = load_spec(paper());
  const Engine engine(spec);
  const Scenario scenario = load_scenario(kPaperScenario);
  const auto controller = [&engine](const double* inputs) { return engine.evaluate(inputs); };
  const std::vector<SpeedResult> expected = run_experiment(spec, controller, scenario.path, ExperimentOptions{});

  const nlohmann::json& speeds = json.at("speeds");
  ASSERT_EQ(speeds.size(), expected.size());
  ASSERT_EQ(speeds.size(), 3u);
  for (size_t s = 0; s < expected.size(); ++s) {
    const nlohmann::json& entry = speeds[s];
    const TrackingMetrics& m = expected[s].statistics.mean;
    SCOPED_TRACE(entry.dump());
    struct Field {
      const char* key;
      double value;
    };
    for (const Field& field : {Field{"speed_mps", expected[s].speed_mps}, Field{"rmse_x_m", m.rmse_x_m},
                               Field{"rmse_y_m", m.rmse_y_m}, Field{"rmse_v_mps", m.rmse_v_mps},
                               Field{"rmse_omega_radps", m.rmse_omega_radps}}) {
      ASSERT_TRUE(entry.contains(field.key)) << field.key;
      ASSERT_TRUE(entry.at(field.key).is_number()) << field.key;
      EXPECT_EQ(entry.at(field.key).get<double>(), field.value) << field.key;  // JSON round-trips doubles
    }
    EXPECT_EQ(entry.at("steps").get<long>(), m.steps);
  }
  EXPECT_EQ(speeds[0].at("speed_mps").get<double>(), 0.3);
  EXPECT_EQ(speeds[1].at("speed_mps").get<double>(), 0.6);
  EXPECT_EQ(speeds[2].at("speed_mps").get<double>(), 1.2);
}

// Any controller whose inputs have the heading_error and velocity roles simulates: smooth terms,
// linear consequents with OR rules, Mamdani sets. The figures are the in-process ones.
TEST(CliSimulate, SmoothLinearAndMamdaniControllersSimulate) {
  for (const char* example : {"gaussian_heading", "sigmoid_linear_or", "mamdani_heading", "mamdani_smooth"}) {
    SCOPED_TRACE(example);
    TempDir dir;
    const std::string spec_path = std::string(FLCGEN_SOURCE_DIR) + "/specs/examples/" + example + ".yaml";
    const CommandResult run = test_support::run_flcgen(
        dir, "simulate " + quoted(spec_path) + " --scenario " + quoted(kPaperScenario) + " --json");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json json = nlohmann::json::parse(run.out);
    const Spec spec = load_spec(spec_path);
    const Engine engine(spec);
    const auto controller = [&engine](const double* inputs) { return engine.evaluate(inputs); };
    const std::vector<SpeedResult> expected =
        run_experiment(spec, controller, load_scenario(kPaperScenario).path, ExperimentOptions{});
    ASSERT_EQ(json.at("speeds").size(), expected.size());
    for (size_t k = 0; k < expected.size(); ++k) {
      const double rmse_y = json.at("speeds")[k].at("rmse_y_m").get<double>();
      EXPECT_EQ(rmse_y, expected[k].statistics.mean.rmse_y_m);
      EXPECT_TRUE(std::isfinite(rmse_y));
      EXPECT_LT(rmse_y, 2.0);  // it follows the path, if not well at every speed
    }
  }
}

TEST(CliSimulate, CsvWritesOneTracePerSpeedWithTheDocumentedHeader) {
  TempDir dir;
  const CommandResult run = test_support::run_flcgen(dir, simulate_args("--csv traces"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string header =
      "t_s,reference_x_m,reference_y_m,reference_heading_rad,x_m,y_m,heading_rad,v_mps,omega_radps,"
      "reference_omega_radps,wheel_left_radps,wheel_right_radps,heading_error_rad";

  const Spec spec = load_spec(paper());
  const Engine engine(spec);
  const Scenario scenario = load_scenario(kPaperScenario);
  const auto controller = [&engine](const double* inputs) { return engine.evaluate(inputs); };
  struct TraceRow {
    double speed_mps;
    const char* file;
    size_t lines;
  };
  for (const TraceRow& row : std::vector<TraceRow>{
           {0.3, "trace_v0.30.csv", 20001}, {0.6, "trace_v0.60.csv", 10001}, {1.2, "trace_v1.20.csv", 5001}}) {
    SCOPED_TRACE(row.file);
    const std::string path = dir.file(std::string("traces/") + row.file);
    ASSERT_TRUE(std::filesystem::exists(path));
    const std::string text = read_text(path);
    const std::vector<std::string> lines = lines_of(text);
    ASSERT_EQ(lines.size(), row.lines);
    EXPECT_EQ(lines[0], header);
    EXPECT_EQ(lines[1].rfind("0.00,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,", 0), 0u) << lines[1];
    for (const std::string& line : lines) ASSERT_EQ(std::count(line.begin(), line.end(), ','), 12) << line;
    // Byte for byte what the library writes for the same run.
    SimulationOptions options;
    options.speed_mps = row.speed_mps;
    std::vector<TraceSample> trace;
    simulate(spec, controller, scenario.path, options, &trace);
    EXPECT_EQ(text, trace_csv(trace));
  }
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.file("traces"))) ++files;
  EXPECT_EQ(files, 3u);
}

TEST(CliSimulate, PlotWritesValidPngs) {
  TempDir dir;
  const CommandResult run = test_support::run_flcgen(dir, simulate_args("--plot figures"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::vector<std::string> expected = {"membership_heading_error.png", "membership_velocity.png", "surface.png"};
  for (const char* tag : {"v0.30", "v0.60", "v1.20"})
    for (const char* figure : {"trajectory_", "position_error_", "velocity_"})
      expected.push_back(std::string(figure) + tag + ".png");
  const std::string signature = "\x89PNG\r\n\x1a\n";
  for (const std::string& name : expected) {
    SCOPED_TRACE(name);
    const std::string path = dir.file("figures/" + name);
    ASSERT_TRUE(std::filesystem::exists(path));
    const std::string bytes = read_text(path);
    ASSERT_GT(bytes.size(), 1000u);
    EXPECT_EQ(bytes.substr(0, 8), signature);
    EXPECT_EQ(bytes.substr(12, 4), "IHDR");  // the first chunk of every PNG
  }
  size_t pngs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.file("figures")))
    pngs += entry.path().extension() == ".png" ? 1 : 0;
  EXPECT_EQ(pngs, expected.size());
  EXPECT_TRUE(std::filesystem::exists(dir.file("figures/gnuplot/plots.gp")));
}

TEST(CliSimulate, OutputIsByteIdenticalRunToRunAndAcrossThreadCounts) {
  TempDir dir;
  const CommandResult first = test_support::run_flcgen(dir, simulate_args("--json"));
  const CommandResult second = test_support::run_flcgen(dir, simulate_args("--json"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(first.out, second.out);

  const std::string realistic = "--json --plant realistic --trials 4 --seed 3 --speeds 0.3,1.2";
  const CommandResult one_thread = test_support::run_flcgen(dir, simulate_args(realistic + " --threads 1"));
  const CommandResult two_threads = test_support::run_flcgen(dir, simulate_args(realistic + " --threads 2"));
  ASSERT_EQ(one_thread.exit_code, 0) << one_thread.err;
  EXPECT_EQ(one_thread.out, two_threads.out);
  const nlohmann::json json = nlohmann::json::parse(one_thread.out);
  EXPECT_EQ(json.at("plant"), "realistic");
  EXPECT_EQ(json.at("trials"), 4);
  EXPECT_EQ(json.at("seed"), 3);
  EXPECT_TRUE(json.at("speeds")[0].contains("standard_deviation"));
  EXPECT_GT(json.at("speeds")[0].at("standard_deviation").at("rmse_x_m").get<double>(), 0.0);
}

}  // namespace
}  // namespace flcgen
