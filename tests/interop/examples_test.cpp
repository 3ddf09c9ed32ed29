// The controllers others wrote: the 78 files fuzzylite 6 ships in its doc/examples folder (Debian
// package `fuzzylite`; 29 .fis, 31 .fll, 18 .fcl, and a golden .fld table fuzzylite computed for
// each of 18 examples).
//
//   - every file imports;
//   - each .fll with a .fld, evaluated at the .fld's inputs in its row order (a lock_previous output
//     sees the row above, as fuzzylite's did), gives every output of the table to 1e-6 (relative
//     above 1), NaN where the table has nan;
//   - each .fcl equals fuzzylite reading the same file (FclImporter, fuzzylite's tolerance) to 1e-9;
//   - each .fis, which flcgen reads with MATLAB's semantics, equals fuzzylite reading the same file
//     where the two readings agree, and where they differ the difference is the documented one:
//     flcgen read as fuzzylite reads it (midpoints at fuzzylite's resolution, fuzzylite's
//     defuzzifiers, NaN when no rule fires) equals fuzzylite to 1e-9, and the points that differ
//     are counted by cause (docs/interop.md#semantics);
//   - each file round-trips through its own format to the same spec, through the other formats
//     that can hold it to the same controller (equal on a grid), and through flcgen's YAML to the
//     same spec.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include <fl/Headers.h>

#include "fuzzy/engine.hpp"
#include "interop/interop.hpp"
#include "interop_cases.hpp"
#include "unit/test_files.hpp"

namespace flcgen::interop_test {
namespace {

namespace fs = std::filesystem;
using interop::Format;

const char* const kExamples = "/usr/share/doc/fuzzylite/examples";

std::vector<std::string> example_files(const std::string& extension) {
  std::vector<std::string> files;
  if (!fs::exists(kExamples)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(kExamples))
    if (entry.is_regular_file() && entry.path().extension() == extension) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string short_name(const std::string& path) { return fs::relative(path, kExamples).string(); }

#define REQUIRE_EXAMPLES() \
  if (!fs::exists(kExamples)) GTEST_SKIP() << kExamples << " is missing: scripts/setup.sh installs Debian's fuzzylite"

// |a - b|, relative where |b| > 1; NaN against NaN is 0, NaN against a number infinite.
double difference(double a, double b) {
  if (a != a || b != b) return a != a && b != b ? 0.0 : HUGE_VAL;
  return std::fabs(a - b) / std::max(1.0, std::fabs(b));
}

std::unique_ptr<fl::Engine> fuzzylite_engine(const std::string& path) {
  const std::string text = test_support::read_text(path);
  const Format format = interop::format_of_path(path);
  switch (format) {
    case Format::kFis: return std::unique_ptr<fl::Engine>(fl::FisImporter().fromString(text));
    case Format::kFll: return std::unique_ptr<fl::Engine>(fl::FllImporter().fromString(text));
    case Format::kFcl: return std::unique_ptr<fl::Engine>(fl::FclImporter().fromString(text));
  }
  return nullptr;
}

// A grid over the inputs' ranges, the points in row order: n per input, at most ~4000 in all.
std::vector<std::vector<double>> grid(const Spec& spec) {
  const size_t n = spec.inputs.size();
  const int per_input = std::max(2, static_cast<int>(std::floor(std::pow(4000.0, 1.0 / static_cast<double>(n)))));
  std::vector<std::vector<double>> points;
  std::vector<int> pick(n, 0);
  for (;;) {
    std::vector<double> x;
    for (size_t i = 0; i < n; ++i)
      x.push_back(spec.inputs[i].min + (spec.inputs[i].max - spec.inputs[i].min) * pick[i] / (per_input - 1));
    points.push_back(x);
    size_t i = n;
    while (i > 0 && ++pick[i - 1] == per_input) pick[--i] = 0;
    if (i == 0) break;
  }
  return points;
}

TEST(FuzzyliteExamples, EveryFileImports) {
  REQUIRE_EXAMPLES();
  std::map<std::string, int> count, imported;
  for (const char* extension : {".fis", ".fll", ".fcl"})
    for (const std::string& path : example_files(extension)) {
      ++count[extension];
      try {
        const Spec spec = interop::import_file(path);
        EXPECT_FALSE(spec.outputs.empty());
        ++imported[extension];
      } catch (const SpecError& e) {
        ADD_FAILURE() << e.what();
      }
    }
  EXPECT_EQ(count[".fis"], 29);
  EXPECT_EQ(count[".fll"], 31);
  EXPECT_EQ(count[".fcl"], 18);
  EXPECT_EQ(imported, count);
  RecordProperty("imported", std::to_string(imported[".fis"] + imported[".fll"] + imported[".fcl"]));
}

// The .fld golden tables: "in1 in2 ... out1 out2 ..." then one row per point, as fuzzylite
// computed them (default tolerance, rows in order).
TEST(FuzzyliteExamples, FllMatchesFuzzylitesGoldenTables) {
  REQUIRE_EXAMPLES();
  int tables = 0;
  long values = 0;
  for (const std::string& fld : example_files(".fld")) {
    const std::string fll = fld.substr(0, fld.size() - 4) + ".fll";
    SCOPED_TRACE(short_name(fll));
    const Spec spec = interop::import_file(fll);
    const Engine engine(spec);
    EngineState state = engine.initial_state();
    std::istringstream table(test_support::read_text(fld));
    std::string line;
    std::getline(table, line);
    std::vector<std::string> header;
    {
      std::istringstream words(line);
      for (std::string word; words >> word;) header.push_back(word);
    }
    const size_t n_in = spec.inputs.size(), n_out = spec.outputs.size();
    ASSERT_EQ(header.size(), n_in + n_out);
    for (size_t o = 0; o < n_out; ++o) EXPECT_EQ(header[n_in + o], spec.outputs[o].label.empty() ? spec.outputs[o].name : spec.outputs[o].label);
    std::vector<double> x(n_in), y(n_out);
    int rows = 0;
    double worst = 0.0;
    while (std::getline(table, line)) {
      std::istringstream cells(line);
      std::vector<double> row;
      for (std::string cell; cells >> cell;) row.push_back(cell == "nan" || cell == "-nan" ? std::nan("") : std::stod(cell));
      if (row.empty()) continue;
      ASSERT_EQ(row.size(), n_in + n_out) << line;
      std::copy(row.begin(), row.begin() + static_cast<long>(n_in), x.begin());
      engine.evaluate(x.data(), y.data(), &state);
      for (size_t o = 0; o < n_out; ++o) {
        const double d = difference(y[o], row[n_in + o]);
        worst = std::max(worst, d);
        EXPECT_LE(d, 1e-6) << "row " << rows + 1 << ", output " << spec.outputs[o].name << ": flcgen " << y[o]
                           << ", the table " << row[n_in + o];
        ++values;
      }
      ++rows;
    }
    EXPECT_GT(rows, 100);
    ++tables;
    std::printf("%-50s %5d rows, worst difference %.2e\n", short_name(fld).c_str(), rows, worst);
  }
  EXPECT_EQ(tables, 18);
  RecordProperty("values", std::to_string(values));
}

TEST(FuzzyliteExamples, FclEqualsFuzzyliteReadingTheSameFile) {
  REQUIRE_EXAMPLES();
  int files = 0;
  for (const std::string& path : example_files(".fcl")) {
    SCOPED_TRACE(short_name(path));
    const Spec spec = interop::import_file(path);
    const Engine ours(spec);
    const std::unique_ptr<fl::Engine> theirs = fuzzylite_engine(path);
    EngineState state = ours.initial_state();
    std::vector<double> y(spec.outputs.size());
    double worst = 0.0;
    for (const std::vector<double>& x : grid(spec)) {
      ours.evaluate(x.data(), y.data(), &state);
      for (size_t i = 0; i < x.size(); ++i) theirs->getInputVariable(i)->setValue(x[i]);
      theirs->process();
      for (size_t o = 0; o < y.size(); ++o) {
        const double d = difference(y[o], theirs->getOutputVariable(o)->getValue());
        worst = std::max(worst, d);
        ASSERT_LE(d, 1e-9) << "output " << spec.outputs[o].name << " at " << x[0];
      }
    }
    std::printf("%-50s worst difference %.2e\n", short_name(path).c_str(), worst);
    ++files;
  }
  EXPECT_EQ(files, 18);
}

// fuzzylite's reading of a .fis, which flcgen keeps as a choice of the spec: fuzzylite's
// defuzzifiers at its midpoints and resolution, NaN when no rule fires (no Default key), its
// tolerance, and a hybrid system's DefuzzMethod for every output (fuzzylite's Engine::configure).
Spec as_fuzzylite_reads_it(const Spec& matlab, fl::Engine& theirs) {
  Spec view = matlab;
  view.semantics = Semantics::kFuzzylite;
  view.tolerance = fl::fuzzylite::macheps();
  for (size_t o = 0; o < view.outputs.size(); ++o) {
    OutputVariable& output = view.outputs[o];
    if (output.kind == OutputKind::kMamdani) {
      const auto* integral = dynamic_cast<const fl::IntegralDefuzzifier*>(theirs.getOutputVariable(o)->getDefuzzifier());
      output.sampling = Sampling::kMidpoint;
      if (integral) output.resolution = integral->getResolution();
    }
    output.default_value = theirs.getOutputVariable(o)->getDefaultValue();
  }
  return view;
}

TEST(FuzzyliteExamples, FisEqualsFuzzyliteWhereTheirReadingsAgree) {
  REQUIRE_EXAMPLES();
  int files = 0;
  long compared = 0, no_rule = 0, sampling = 0, hybrid = 0, tolerance = 0, hedged = 0;
  int hedged_files = 0;
  for (const std::string& path : example_files(".fis")) {
    SCOPED_TRACE(short_name(path));
    const Spec spec = interop::import_file(path);
    const bool tsukamoto = std::any_of(spec.outputs.begin(), spec.outputs.end(),
                                       [](const OutputVariable& o) { return o.kind == OutputKind::kTsukamoto; });
    EXPECT_EQ(spec.semantics, tsukamoto ? Semantics::kFuzzylite : Semantics::kMatlab);  // MATLAB has no Tsukamoto
    const std::unique_ptr<fl::Engine> theirs = fuzzylite_engine(path);
    const Engine matlab(spec), fuzzylite_reading(as_fuzzylite_reads_it(spec, *theirs));
    EngineState matlab_state = matlab.initial_state(), reading_state = fuzzylite_reading.initial_state();
    // A hybrid .fis gives every output fuzzylite's one DefuzzMethod, a Sugeno output too, which
    // fuzzylite then defuzzifies as a set of constants; flcgen reads it as MATLAB's Sugeno output.
    std::vector<bool> hybrid_sugeno(spec.outputs.size(), false);
    for (size_t o = 0; o < spec.outputs.size(); ++o)
      hybrid_sugeno[o] = spec.outputs[o].kind == OutputKind::kSugeno &&
                         dynamic_cast<const fl::IntegralDefuzzifier*>(theirs->getOutputVariable(o)->getDefuzzifier());
    // A power hedge (.01 .05 .2 .3) reads as the Octave toolkit's power under MATLAB's semantics.
    const auto power = [](Hedge h) { return h != Hedge::kNot && h != Hedge::kAny; };
    bool powers = false;
    for (const Rule& rule : spec.rules) {
      for (const Proposition& p : rule.antecedent.propositions)
        powers = powers || std::any_of(p.hedges.begin(), p.hedges.end(), power);
      for (const Conclusion& c : rule.conclusions) powers = powers || std::any_of(c.hedges.begin(), c.hedges.end(), power);
    }
    hedged_files += powers && spec.semantics == Semantics::kMatlab;
    std::vector<double> m(spec.outputs.size()), f(spec.outputs.size());
    for (const std::vector<double>& x : grid(spec)) {
      matlab.evaluate(x.data(), m.data(), &matlab_state);
      fuzzylite_reading.evaluate(x.data(), f.data(), &reading_state);
      for (size_t i = 0; i < x.size(); ++i) theirs->getInputVariable(i)->setValue(x[i]);
      theirs->process();
      for (size_t o = 0; o < spec.outputs.size(); ++o) {
        const double fl_value = theirs->getOutputVariable(o)->getValue();
        ++compared;
        if (hybrid_sugeno[o]) {
          hybrid += difference(m[o], fl_value) > 1e-9;
          continue;
        }
        ASSERT_LE(difference(f[o], fl_value), 1e-9)
            << "output " << spec.outputs[o].name << " read as fuzzylite reads it, at x0 = " << x[0];
        if (difference(m[o], fl_value) <= 1e-9) continue;
        // MATLAB's reading differs: no rule fired (the middle of the range against NaN), or the
        // Mamdani defuzzifier's samples and rule.
        if (fl_value != fl_value) {
          ++no_rule;  // (or an output whose formula reads one that fired no rule)
        } else if (powers && spec.semantics == Semantics::kMatlab) {
          ++hedged;
        } else if (spec.outputs[o].kind == OutputKind::kMamdani) {
          ++sampling;
        } else {
          // fuzzylite compares within its macheps (1e-6), MATLAB exactly.
          ++tolerance;
          EXPECT_LE(difference(m[o], fl_value), 1e-5) << spec.outputs[o].name;
        }
      }
    }
    ++files;
  }
  EXPECT_EQ(files, 29);
  EXPECT_EQ(hedged_files, 4);  // sugeno_tip_calculator and investment_portfolio, in octave/ and original/
  std::printf("%ld values: %ld differ where no rule fires (MATLAB: the middle of the range; fuzzylite: NaN), %ld "
              "by MATLAB's 101 samples and defuzzifiers, %ld on the Sugeno outputs of hybrid systems (fuzzylite: "
              "the one DefuzzMethod for every output), %ld by at most 1e-5 where fuzzylite's tolerance (1e-6) "
              "snaps a degree that MATLAB compares exactly, %ld in %d files whose hedges read as the Octave "
              "toolkit's powers\n",
              compared, no_rule, sampling, hybrid, tolerance, hedged, hedged_files);
  RecordProperty("differences", std::to_string(no_rule + sampling + hybrid + tolerance + hedged));
}

// The controller each spec evaluates to, on its grid (stateless: the points are independent).
std::vector<std::vector<double>> surface(const Spec& spec, const std::vector<std::vector<double>>& points) {
  const Engine engine(spec);
  std::vector<std::vector<double>> values;
  for (const std::vector<double>& x : points) {
    std::vector<double> y(spec.outputs.size());
    engine.evaluate(x.data(), y.data());
    values.push_back(y);
  }
  return values;
}

TEST(FuzzyliteExamples, RoundTripThroughEveryFormatThatHoldsThem) {
  REQUIRE_EXAMPLES();
  int same_format = 0, other_format = 0, refused = 0, yaml = 0;
  test_support::TempDir dir;
  for (const char* extension : {".fis", ".fll", ".fcl"})
    for (const std::string& path : example_files(extension)) {
      SCOPED_TRACE(short_name(path));
      const Spec spec = interop::import_file(path);
      const Format own = interop::format_of_path(path);
      const std::string text = interop::export_text(spec, own);
      const Spec again = interop::import_text(text, path, own);
      expect_same_spec(spec, again);
      EXPECT_EQ(interop::export_text(again, own), text);
      ++same_format;
      const std::vector<std::vector<double>> points = grid(spec);
      const std::vector<std::vector<double>> expected = surface(spec, points);
      for (Format format : {Format::kFis, Format::kFll, Format::kFcl}) {
        if (format == own) continue;
        std::string other;
        try {
          other = interop::export_text(spec, format);
        } catch (const SpecError& e) {
          ++refused;  // the format cannot hold it; the message says why (docs/interop.md)
          EXPECT_FALSE(e.message().empty());
          continue;
        }
        Spec read = interop::import_text(other, "x", format);
        // The format decides how inputs outside their range read and whose semantics apply: the
        // same controller is the same on the ranges under the spec's own semantics.
        read.semantics = spec.semantics;
        read.tolerance = spec.tolerance;
        const std::vector<std::vector<double>> values = surface(read, points);
        for (size_t p = 0; p < points.size(); ++p)
          for (size_t o = 0; o < spec.outputs.size(); ++o)
            ASSERT_LE(difference(values[p][o], expected[p][o]), 1e-12)
                << "via ." << interop::format_name(format) << ", output " << spec.outputs[o].name;
        ++other_format;
      }
      Spec loaded;
      try {
        loaded = load_spec(dir.write("spec.yaml", interop::spec_to_yaml(spec)));
      } catch (const SpecError& e) {
        ADD_FAILURE() << e.what() << "\n" << interop::spec_to_yaml(spec);
        continue;
      }
      expect_same_spec(spec, loaded);
      ++yaml;
    }
  EXPECT_EQ(same_format, 78);
  EXPECT_EQ(yaml, 78);
  std::printf("78 examples: own format 78, other formats %d, refused %d (a construct the format cannot hold), "
              "YAML %d\n", other_format, refused, yaml);
}

}  // namespace
}  // namespace flcgen::interop_test
