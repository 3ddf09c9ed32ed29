// Octave's fuzzy-logic-toolkit as a test oracle: evalfis on .fis files, through one octave-cli
// process per call (tests/oracle/octave_evalfis.m), however many files and points it is given.
//
//   std::vector<OctaveJob> jobs = {{"specs/interop/thermostat.fis", points}};
//   OctaveRun run = run_octave_evalfis(jobs);        // run.results[0].outputs[i] for points[i]
//
// Octave's evalfis costs 2 to 30 ms a point (it fuzzifies point by point, with arrayfun over the
// output samples of a Mamdani system), so callers keep their point counts in the hundreds.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace flcgen::oracle {

struct OctaveJob {
  std::string fis_path;
  std::vector<std::vector<double>> points;  // each inside the .fis input ranges (evalfis refuses others)
};

struct OctaveResult {
  std::vector<double> outputs;  // one per point (the first output); empty when error is set
  std::vector<std::vector<double>> rows;  // every output, one row per point
  std::optional<std::string> error;  // readfis' or evalfis' message when it refused the job
};

struct OctaveRun {
  std::vector<OctaveResult> results;  // one per job
  bool probor_on_path = false;  // whether Octave itself has a function 'probor' (0.4.6: no)
  double seconds = 0;           // wall time of the octave-cli process
  std::string command;
};

// Why Octave cannot be used here (octave-cli missing, or the toolkit not installed), or nothing.
std::optional<std::string> octave_unavailable();

// Runs every job in one octave-cli process; num_points is evalfis's third argument (the samples
// of a Mamdani output range, linspace(min, max, num_points)). Throws std::runtime_error when
// octave-cli itself fails (not when evalfis refuses a job: that is OctaveResult::error).
OctaveRun run_octave_evalfis(const std::vector<OctaveJob>& jobs, int num_points = 101,
                             std::chrono::seconds timeout = std::chrono::seconds(300));

}  // namespace flcgen::oracle
