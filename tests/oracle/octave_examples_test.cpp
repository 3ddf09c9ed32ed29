// The .fis files Octave's fuzzy-logic-toolkit ships (its own examples, written by other people
// than flcgen's authors), imported by flcgen with MATLAB's semantics and evaluated by flcgen's
// engine, against the toolkit's evalfis on the same files: every output of every file, on seeded
// points inside the input ranges where some rule of every output fires (evalfis refuses a batch
// with a point where no Sugeno rule fires).
//
// What is compared and what bound holds (docs/interop.md#parity-with-fuzzylite-and-octave):
//   - Sugeno outputs whose rules never conclude the same constant twice: 1e-9 (the same formula);
//   - Sugeno outputs of files whose AggMethod is not `sum` and whose rules share a consequent:
//     the toolkit aggregates same-valued singletons with AggMethod before the weighted average,
//     MATLAB (and flcgen under its semantics) ignores AggMethod for Sugeno: counted, not bounded;
//   - Mamdani outputs: the same inference on linspace(min, max, 101); the toolkit's centroid is a
//     trapezoid integral (half weight at the two end samples) where MATLAB's is the plain sum, so
//     the two differ by at most a fraction of a sample step: bounded by one step (range / 100).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "interop/interop.hpp"
#include "oracle/octave_runner.hpp"

namespace flcgen {
namespace {

namespace fs = std::filesystem;

const char* const kToolkit = "/usr/share/octave/packages/fuzzy-logic-toolkit-0.4.6";
constexpr int kPointsPerFile = 40;

std::vector<std::string> toolkit_files() {
  std::vector<std::string> files;
  if (!fs::is_directory(kToolkit)) return files;
  for (const auto& entry : fs::directory_iterator(kToolkit))
    if (entry.path().extension() == ".fis") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Whether two rules of the output conclude the same term (the toolkit then aggregates them).
bool shares_consequents(const Spec& spec, size_t output) {
  std::vector<int> seen;
  for (const Rule& rule : spec.rules)
    for (const Conclusion& c : rule.conclusions) {
      if (static_cast<size_t>(c.output) != output) continue;
      if (std::find(seen.begin(), seen.end(), c.term) != seen.end()) return true;
      seen.push_back(c.term);
    }
  return false;
}

TEST(OctaveToolkitExamples, EveryFileImportsAndAgreesWithEvalfis) {
  if (const auto why = oracle::octave_unavailable()) GTEST_SKIP() << *why;
  const std::vector<std::string> files = toolkit_files();
  ASSERT_EQ(files.size(), 6u) << kToolkit;
  std::vector<Spec> specs;
  std::vector<oracle::OctaveJob> jobs;
  std::mt19937_64 random(20261217);
  for (const std::string& path : files) {
    specs.push_back(interop::import_file(path));
    const Spec& spec = specs.back();
    EXPECT_EQ(spec.semantics, Semantics::kMatlab) << path;
    const Engine engine(spec);
    oracle::OctaveJob job{path, {}};
    for (int attempt = 0; attempt < 100 * kPointsPerFile && job.points.size() < kPointsPerFile; ++attempt) {
      std::vector<double> x;
      for (const InputVariable& input : spec.inputs)
        x.push_back(input.min + (input.max - input.min) * (static_cast<double>(random() >> 11) * 0x1.0p-53));
      bool every_output_fires = true;
      for (size_t o = 0; o < spec.outputs.size(); ++o)
        every_output_fires = every_output_fires && engine.fires(x.data(), static_cast<int>(o));
      if (every_output_fires) job.points.push_back(x);
    }
    EXPECT_EQ(job.points.size(), static_cast<size_t>(kPointsPerFile)) << path;
    jobs.push_back(job);
  }
  const oracle::OctaveRun run = oracle::run_octave_evalfis(jobs);
  ASSERT_EQ(run.results.size(), jobs.size());
  long compared = 0, exact = 0, aggregated = 0, trapezoid = 0;
  for (size_t f = 0; f < files.size(); ++f) {
    SCOPED_TRACE(files[f]);
    const Spec& spec = specs[f];
    const oracle::OctaveResult& result = run.results[f];
    ASSERT_FALSE(result.error) << *result.error;
    ASSERT_EQ(result.rows.size(), jobs[f].points.size());
    const Engine engine(spec);
    std::vector<double> worst(spec.outputs.size(), 0.0);
    for (size_t p = 0; p < jobs[f].points.size(); ++p) {
      std::vector<double> y(spec.outputs.size());
      engine.evaluate(jobs[f].points[p].data(), y.data());
      ASSERT_EQ(result.rows[p].size(), spec.outputs.size());
      for (size_t o = 0; o < spec.outputs.size(); ++o) {
        const OutputVariable& output = spec.outputs[o];
        const double d = std::abs(y[o] - result.rows[p][o]);
        worst[o] = std::max(worst[o], d);
        ++compared;
        if (d <= 1e-9) {
          ++exact;
        } else if (output.kind == OutputKind::kMamdani) {
          ++trapezoid;
          EXPECT_LE(d, (output.max - output.min) / 100.0) << output.name << " at point " << p;
        } else {
          ++aggregated;
          EXPECT_TRUE(output.aggregation != SNorm::kUnboundedSum && shares_consequents(spec, o))
              << output.name << " at point " << p << ": flcgen " << y[o] << ", evalfis " << result.rows[p][o];
        }
      }
    }
    for (size_t o = 0; o < spec.outputs.size(); ++o)
      std::printf("%-28s %-22s %-8s worst difference %.2e\n", fs::path(files[f]).filename().c_str(),
                  spec.outputs[o].name.c_str(), output_kind_name(spec.outputs[o].kind), worst[o]);
  }
  std::printf("%ld values: %ld within 1e-9, %ld Mamdani values by the toolkit's trapezoid centroid (within one "
              "sample step), %ld Sugeno values where the toolkit aggregates shared consequents by AggMethod\n",
              compared, exact, trapezoid, aggregated);
  RecordProperty("compared", std::to_string(compared));
  RecordProperty("exact", std::to_string(exact));
}

}  // namespace
}  // namespace flcgen
