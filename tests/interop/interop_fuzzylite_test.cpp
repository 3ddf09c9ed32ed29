// Each export read by fuzzylite 6's own importers (fl::FisImporter, fl::FllImporter,
// fl::FclImporter) gives flcgen::Engine's outputs: the issue's "the paper's spec exported to each
// format reads back in fuzzylite with the same outputs", on the paper's spec, the examples and
// the built specs (every shape, OR rules, linear and Mamdani outputs).
//
// As in tests/oracle: fuzzylite compares with a tolerance of 1e-6 (fl::fuzzylite::macheps), so
// points within 1e-5 of a breakpoint or parameter, and points where a rule fires with a strength
// below 1e-5, are left out of the default-tolerance comparison; with macheps 0 every point counts.
// Inputs are clamped into their ranges first (flcgen clamps; only the .fll export says so to
// fuzzylite, with lock-range).
#include <gtest/gtest.h>

#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

#include "fuzzy/engine.hpp"
#include "interop_cases.hpp"
#include "oracle/fuzzylite_bridge.hpp"
#include "unit/test_files.hpp"

namespace flcgen::interop_test {
namespace {

using oracle::ScopedMachEps;

using interop::Format;

constexpr double kTolerance = 1e-9;
constexpr double kMargin = 1e-5;
constexpr long kMinPoints = 10'000;

std::unique_ptr<fl::Engine> fuzzylite_engine(const std::string& text, Format format) {
  switch (format) {
    case Format::kFis: return std::unique_ptr<fl::Engine>(fl::FisImporter().fromString(text));
    case Format::kFll: return std::unique_ptr<fl::Engine>(fl::FllImporter().fromString(text));
    case Format::kFcl: return std::unique_ptr<fl::Engine>(fl::FclImporter().fromString(text));
  }
  return nullptr;
}


std::vector<double> edges(const InputVariable& input) {
  std::vector<double> points = {input.min, input.max};
  for (const Term& term : input.terms)
    for (double point : term.breakpoints()) points.push_back(point);
  std::sort(points.begin(), points.end());
  return points;
}

double strength(const Spec& spec, const Rule& rule, const std::vector<double>& x) {
  bool first = true;
  double w = 0.0;
  const FlatAntecedent flat = *flat_antecedent(rule, spec.inputs.size());  // the cases' rules are flat
  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    if (flat.terms[i] == Rule::kAnyTerm) continue;
    const double mu = membership(spec.inputs[i].terms[static_cast<size_t>(flat.terms[i])], x[i]);
    if (first) w = mu;
    else if (flat.connective == FlatAntecedent::Connective::kAnd)
      w = spec.blocks[0].conjunction == TNorm::kMinimum ? std::min(w, mu) : w * mu;
    else
      w = spec.blocks[0].disjunction == SNorm::kMaximum ? std::max(w, mu) : w + mu - w * mu;
    first = false;
  }
  return w;
}

bool takes_maximum(const Spec& spec) {
  const Defuzzifier d = spec.outputs[0].defuzzifier;
  return d == Defuzzifier::kMeanOfMaximum || d == Defuzzifier::kSmallestOfMaximum || d == Defuzzifier::kLargestOfMaximum;
}

struct Comparison {
  long compared = 0, skipped = 0;
  double max_difference = 0.0;
  std::vector<double> worst;
};

Comparison compare(const Spec& spec, Format format, bool skip_tolerance_zones) {
  const std::unique_ptr<fl::Engine> theirs = fuzzylite_engine(interop::export_text(spec, format), format);
  std::string status;
  EXPECT_TRUE(theirs->isReady(&status)) << status;
  const Engine ours(spec);
  std::vector<std::vector<double>> edge_lists;
  for (const InputVariable& input : spec.inputs) edge_lists.push_back(edges(input));
  std::mt19937_64 random(20210521);
  std::vector<std::vector<double>> points;
  for (int k = 0; k < 16'000; ++k) {
    std::vector<double> x;
    for (const InputVariable& input : spec.inputs) {
      const double widen = 0.1 * (input.max - input.min);
      const double u = static_cast<double>(random() >> 11) * 0x1.0p-53;
      x.push_back(input.min - widen + (input.max - input.min + 2 * widen) * u);
    }
    points.push_back(x);
  }
  // A grid with every breakpoint on it.
  const size_t n = spec.inputs.size();
  const int per_input = static_cast<int>(std::ceil(std::pow(8000.0, 1.0 / static_cast<double>(n))));
  std::vector<std::vector<double>> axes(n);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < per_input; ++k)
      axes[i].push_back(spec.inputs[i].min + (spec.inputs[i].max - spec.inputs[i].min) * k / (per_input - 1));
    for (double e : edge_lists[i]) axes[i].push_back(e);
  }
  std::vector<size_t> pick(n, 0);
  for (;;) {
    std::vector<double> x;
    for (size_t i = 0; i < n; ++i) x.push_back(axes[i][pick[i]]);
    points.push_back(x);
    size_t i = n;
    while (i > 0 && ++pick[i - 1] == axes[i - 1].size()) pick[--i] = 0;
    if (i == 0) break;
  }

  Comparison result;
  for (std::vector<double> x : points) {
    for (size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], spec.inputs[i].min, spec.inputs[i].max);
    bool skip = !ours.fires(x.data(), 0);  // fuzzylite answers nan there, flcgen the default
    // On an interior vertical edge an FCL point list has two degrees: fuzzylite takes the outer,
    // flcgen the top (at a range limit the export leaves the outer point out).
    if (format == Format::kFcl)
      for (size_t i = 0; i < n && !skip; ++i)
        for (const Term& term : spec.inputs[i].terms)
          for (int k = 0; k + 1 < term.point_count() && term.piecewise_linear(); ++k)
            skip = skip || (term.points[static_cast<size_t>(k)] == term.points[static_cast<size_t>(k) + 1] &&
                            x[i] == term.points[static_cast<size_t>(k)] && x[i] > spec.inputs[i].min &&
                            x[i] < spec.inputs[i].max);
    if (skip_tolerance_zones) {
      for (size_t i = 0; i < n && !skip; ++i)
        for (double e : edge_lists[i]) {
          const double d = std::abs(x[i] - e);
          skip = skip || (d > 0.0 && d < kMargin);
        }
      for (const Rule& rule : spec.rules) {
        const double w = strength(spec, rule, x);
        skip = skip || (w > 0.0 && w < kMargin);
      }
    }
    // A maximum defuzzifier jumps where two samples of the aggregated set tie to within rounding:
    // an ulp's difference between two implementations moves the answer from one plateau to another.
    if (!skip && takes_maximum(spec)) {
      const std::vector<double> set = ours.aggregate(x.data());
      const double top = *std::max_element(set.begin(), set.end());
      for (double y : set) skip = skip || (y != top && y > top - 1e-9);
    }
    if (skip) {
      ++result.skipped;
      continue;
    }
    for (size_t i = 0; i < n; ++i) theirs->getInputVariable(i)->setValue(x[i]);
    theirs->process();
    const double difference = std::abs(ours.evaluate(x.data()) - theirs->getOutputVariable(0)->getValue());
    if (!(difference <= result.max_difference)) {
      result.max_difference = difference;
      result.worst = x;
    }
    ++result.compared;
  }
  return result;
}

struct ReadbackCase {
  std::string name;
  Spec spec;
};

std::vector<ReadbackCase> readback_cases(Format format) {
  std::vector<ReadbackCase> cases;
  for (const std::string& path : yaml_specs()) {
    Spec spec = load_spec(source_path(path));
    // fuzzylite samples a Mamdani output at midpoints, which a .fis file cannot say.
    if (format_can_sample(spec, format) && !(format == Format::kFis && is_mamdani(spec))) cases.push_back({path, spec});
  }
  cases.push_back({"every_shape_constant", every_shape_spec(TestOutput::kConstant)});
  cases.push_back({"every_shape_linear", every_shape_spec(TestOutput::kLinear)});
  // fuzzylite samples a Mamdani output at 100 midpoints, which a .fis file cannot say.
  if (format != Format::kFis)
    for (Defuzzifier d : {Defuzzifier::kCentroid, Defuzzifier::kBisector, Defuzzifier::kMeanOfMaximum,
                          Defuzzifier::kSmallestOfMaximum, Defuzzifier::kLargestOfMaximum})
      for (SNorm a : {SNorm::kMaximum, SNorm::kUnboundedSum})
        cases.push_back({std::string("mamdani_") + defuzzifier_name(d) + "_" + snorm_name(a), mamdani_spec(d, a, false)});
  return cases;
}

std::string scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
}

class InteropFuzzyliteReadsTheExport : public ::testing::TestWithParam<Format> {};

// Every controller, every point: with fuzzylite's tolerance at 0 nothing is snapped or dropped.
TEST_P(InteropFuzzyliteReadsTheExport, EveryControllerAgreesWithoutTolerance) {
  const Format format = GetParam();
  const ScopedMachEps exact(0.0);
  for (const ReadbackCase& c : readback_cases(format)) {
    SCOPED_TRACE(c.name + " as ." + interop::format_name(format));
    const Comparison result = compare(c.spec, format, false);
    std::cout << "fuzzylite readback (macheps 0): " << c.name << " ." << interop::format_name(format) << ": "
              << result.compared << " points, max |diff| " << scientific(result.max_difference) << "\n";
    RecordProperty(c.name + "_points", std::to_string(result.compared));
    RecordProperty(c.name + "_max_abs_difference", scientific(result.max_difference));
    EXPECT_GE(result.compared, kMinPoints);
    std::string worst;
    for (double v : result.worst) worst += " " + std::to_string(v);
    EXPECT_LE(result.max_difference, kTolerance) << "worst at" << worst;
  }
}

// The paper's spec as fuzzylite reads it by default (macheps 1e-6), away from where that tolerance
// rounds by design.
TEST_P(InteropFuzzyliteReadsTheExport, PaperSpecAgreesAtDefaultTolerance) {
  const Spec spec = load_spec(source_path("specs/nguyen_vu_2021.yaml"));
  const Comparison result = compare(spec, GetParam(), true);
  std::cout << "fuzzylite readback (default macheps): nguyen_vu_2021 ." << interop::format_name(GetParam()) << ": "
            << result.compared << " points (" << result.skipped << " left out), max |diff| "
            << scientific(result.max_difference) << "\n";
  RecordProperty("points", std::to_string(result.compared));
  RecordProperty("max_abs_difference", scientific(result.max_difference));
  EXPECT_GE(result.compared, kMinPoints);
  EXPECT_LE(result.max_difference, kTolerance);
}

std::string format_case_name(const ::testing::TestParamInfo<Format>& info) { return interop::format_name(info.param); }
INSTANTIATE_TEST_SUITE_P(Formats, InteropFuzzyliteReadsTheExport, ::testing::Values(Format::kFis, Format::kFll, Format::kFcl),
                         format_case_name);

}  // namespace
}  // namespace flcgen::interop_test

namespace flcgen::interop_test {
namespace {

// IEC 61131-7 FCL in fuzzylite's dialect, by plain text edits independent of flcgen's reader: no
// (* *) comments (fuzzylite knows // and #), ACCU in each DEFUZZIFY block rather than in the rule
// block, a value before DEFAULT's NC, and the rule keywords in lower case (fuzzylite's rule parser is
// case-sensitive).
std::string as_fuzzylite_fcl(std::string text) {
  for (size_t open = text.find("(*"); open != std::string::npos; open = text.find("(*"))
    text.erase(open, text.find("*)", open) + 2 - open);
  std::istringstream in(text);
  std::vector<std::string> lines;
  std::string accu;
  for (std::string line; std::getline(in, line);) {
    const size_t start = line.find_first_not_of(" \t");
    if (start != std::string::npos && line.compare(start, 4, "ACCU") == 0 && !lines.empty()) {
      bool in_rule_block = false;
      for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
        if (it->find("RULEBLOCK") != std::string::npos) in_rule_block = true;
        if (it->find("DEFUZZIFY") != std::string::npos) break;
      }
      if (in_rule_block) {
        accu = line;
        continue;
      }
    }
    if (start != std::string::npos && line.compare(start, 4, "RULE") == 0 && line.compare(start, 9, "RULEBLOCK") != 0)
      for (const char* keyword : {"IF", "THEN", "AND", "OR", "IS", "NOT", "WITH"}) {
        const std::string word = std::string(" ") + keyword + " ";
        std::string lower = word;
        for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        for (size_t at = line.find(word); at != std::string::npos; at = line.find(word)) line.replace(at, word.size(), lower);
      }
    // IEC's DEFAULT := NC alone; fuzzylite wants a value before the '| NC'.
    if (const size_t nc = line.find("DEFAULT := NC"); nc != std::string::npos) line.replace(nc, 13, "DEFAULT := nan | NC");
    lines.push_back(line);
  }
  std::string out;
  for (const std::string& line : lines) {
    if (!accu.empty() && line.find("END_DEFUZZIFY") != std::string::npos) out += accu + "\n";
    out += line + "\n";
  }
  return out;
}

// The files the importers refused before flcgen took their constructs (tests/interop/data/accepted:
// hedges, NOT, weights, parentheses, mixed connectives, two outputs, Discrete terms, heights,
// NaN defaults, DEFAULT := NC, other norms and activation methods): each imports, and evaluates as
// fuzzylite evaluates the same file (FLL and FCL at fuzzylite's tolerance; a .fis read as fuzzylite
// reads it, MATLAB's semantics aside: a weighted average, fuzzylite's tolerance).
TEST(AcceptedConstructs, EvaluateAsFuzzyliteReadsTheSameFile) {
  const std::string folder = std::string(FLCGEN_SOURCE_DIR) + "/tests/interop/data/accepted";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    Spec spec = interop::import_file(path);
    const Format format = interop::format_of_path(path);
    std::string text = test_support::read_text(path);
    if (format == Format::kFcl) text = as_fuzzylite_fcl(text);
    const std::unique_ptr<fl::Engine> theirs = fuzzylite_engine(text, format);
    if (format == Format::kFis) {
      spec.semantics = Semantics::kFuzzylite;
      spec.tolerance = fl::fuzzylite::macheps();
      for (size_t o = 0; o < spec.outputs.size(); ++o) spec.outputs[o].default_value = theirs->getOutputVariable(o)->getDefaultValue();
    }
    const Engine ours(spec);
    EngineState state = ours.initial_state();
    std::vector<double> y(spec.outputs.size());
    long compared = 0;
    const size_t n = spec.inputs.size();
    std::vector<int> pick(n, 0);
    constexpr int kPerInput = 41;
    for (;;) {
      std::vector<double> x;
      for (size_t i = 0; i < n; ++i)
        x.push_back(spec.inputs[i].min + (spec.inputs[i].max - spec.inputs[i].min) * pick[i] / (kPerInput - 1));
      ours.evaluate(x.data(), y.data(), &state);
      for (size_t i = 0; i < n; ++i) theirs->getInputVariable(i)->setValue(x[i]);
      theirs->process();
      for (size_t o = 0; o < y.size(); ++o) {
        const double f = theirs->getOutputVariable(o)->getValue();
        if (f != f || y[o] != y[o]) {
          EXPECT_TRUE(f != f && y[o] != y[o]) << "output " << o << ": flcgen " << y[o] << ", fuzzylite " << f;
        } else {
          EXPECT_NEAR(y[o], f, 1e-9) << "output " << o << " at " << x[0];
        }
        ++compared;
      }
      size_t i = n;
      while (i > 0 && ++pick[i - 1] == kPerInput) pick[--i] = 0;
      if (i == 0) break;
    }
    EXPECT_GT(compared, 40);
    ++files;
  }
  EXPECT_EQ(files, 23);
}

}  // namespace
}  // namespace flcgen::interop_test
