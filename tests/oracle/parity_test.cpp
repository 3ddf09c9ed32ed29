// Parity of flcgen with the two reference implementations, on the controllers of specs/interop/
// (MATLAB .fis files of our own covering every membership shape, both inference types and every
// defuzzifier) and on the paper's spec:
//
//   flcgen::interop::import_file -> flcgen::Engine (a .fis keeps MATLAB's semantics), on kPoints
//   seeded points away from breakpoints, against fuzzylite 6 reading the .fis itself and the
//   .fis, .fll and .fcl that flcgen::interop::export_text writes; and against Octave's
//   fuzzy-logic-toolkit (evalfis) on the .fis itself and on flcgen's exported .fis, on fewer points
//   (Octave costs 2-30 ms a point; all of this test's Octave runs take about a minute on two cores).
//
// Bounds (docs/interop.md#parity-with-fuzzylite-and-octave):
//   - fuzzylite, every controller: 1e-9, against flcgen reading the controller as fuzzylite does
//     (fuzzylite's semantics: midpoint sampling at fuzzylite's resolution, fuzzylite's
//     defuzzifiers) and fuzzylite's tolerance set to 0.
//   - Octave, Sugeno: 1e-9.
//   - Octave, Mamdani, flcgen with MATLAB's semantics (linspace(min, max, 101)): Octave's defuzz.m
//     applied to flcgen's own aggregated set must give Octave's answer to 1e-9 (the inference is
//     the same); flcgen's answer differs from it by the defuzzifier rule only: centroid by the
//     trapezoid weights Octave gives the two end samples (exact formula below), bisector by at most
//     2 samples (Octave's bisector also answers a sample index, not an x), smallest and largest of
//     maximum where the maximal samples have both signs (MATLAB takes them by magnitude, Octave by
//     value), mean of maximum not at all (both average every maximal sample).
// Each controller prints its rows of the parity table; run every case in one process to get the
// whole table in Markdown (scripts/parity_table.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fl/Headers.h>

#include "fuzzy/engine.hpp"
#include "interop/interop.hpp"
#include "oracle/fuzzylite_bridge.hpp"
#include "oracle/octave_runner.hpp"
#include "spec/source_location.hpp"
#include "spec/spec_loader.hpp"
#include "verify/toolchain.hpp"

namespace flcgen {
namespace {

using oracle::ScopedMachEps;

namespace fs = std::filesystem;
using interop::Format;

constexpr double kTolerance = 1e-9;
constexpr int kPoints = 10'000;             // compared with fuzzylite, per controller and format
constexpr int kOctavePoints = 200;          // compared with Octave on the .fis itself
constexpr int kOctaveExportPoints = 40;     // and on flcgen's exported .fis (the first of those)
constexpr int kOctaveSamples = 101;         // evalfis's default num_points
constexpr double kBreakpointMargin = 1e-6;  // relative to the input's range
constexpr std::uint64_t kSeed = 20261212;

struct ParityCase {
  const char* name;
  const char* path;  // relative to the source tree: a .fis of specs/interop/, or a flcgen spec
};

const ParityCase kCases[] = {
    {"nguyen_vu_2021", "specs/interop/nguyen_vu_2021.fis"},
    {"smooth_heading_sugeno", "specs/interop/smooth_heading_sugeno.fis"},
    {"cooling_fan_or", "specs/interop/cooling_fan_or.fis"},
    {"lane_keeping_linear", "specs/interop/lane_keeping_linear.fis"},
    {"thermostat", "specs/interop/thermostat.fis"},
    {"cross_track_mamdani", "specs/interop/cross_track_mamdani.fis"},
    {"heading_gauss_bisector", "specs/interop/heading_gauss_bisector.fis"},
    {"heading_sigmoid_mom", "specs/interop/heading_sigmoid_mom.fis"},
    {"speed_advisor_som", "specs/interop/speed_advisor_som.fis"},
    {"gripper_lom", "specs/interop/gripper_lom.fis"},
    {"nguyen_vu_2021_yaml", "specs/nguyen_vu_2021.yaml"},
};

void PrintTo(const ParityCase& parity_case, std::ostream* out) { *out << parity_case.path; }

std::string source_path(const std::string& relative) { return std::string(FLCGEN_SOURCE_DIR) + "/" + relative; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string scientific(double value) {
  if (value != value) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", value);
  return text;
}


// ---------------------------------------------------------------------------------------------
// Points

// Where a term's formula changes: the points of the piecewise-linear shapes, the knots of the
// quadratic splines, the two means of a two-sided Gaussian.
std::vector<double> breakpoints(const InputVariable& input) {
  std::vector<double> points;
  for (const Term& term : input.terms) {
    const auto& p = term.points;
    if (term.piecewise_linear()) {
      for (double point : term.breakpoints()) points.push_back(point);
    } else if (term.shape == Shape::kZShape || term.shape == Shape::kSShape) {
      points.insert(points.end(), {p[0], 0.5 * (p[0] + p[1]), p[1]});
    } else if (term.shape == Shape::kPiShape) {
      points.insert(points.end(), {p[0], 0.5 * (p[0] + p[1]), p[1], p[2], 0.5 * (p[2] + p[3]), p[3]});
    } else if (term.shape == Shape::kGaussian2) {
      points.insert(points.end(), {p[0], p[2]});
    }
  }
  return points;
}

// kPoints seeded uniform points inside the input ranges, none within kBreakpointMargin (of the
// range) of a breakpoint, every one with a rule firing.
std::vector<std::vector<double>> parity_points(const Spec& spec, const Engine& engine) {
  std::mt19937_64 random(kSeed);
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(random() >> 11) * 0x1.0p-53);
  };
  std::vector<std::vector<double>> knots;
  for (const InputVariable& input : spec.inputs) knots.push_back(breakpoints(input));
  std::vector<std::vector<double>> points;
  while (points.size() < static_cast<size_t>(kPoints)) {
    std::vector<double> x;
    bool near = false;
    for (size_t i = 0; i < spec.inputs.size(); ++i) {
      const InputVariable& input = spec.inputs[i];
      x.push_back(uniform(input.min, input.max));
      for (double k : knots[i]) near = near || std::fabs(x.back() - k) < kBreakpointMargin * (input.max - input.min);
    }
    if (!near && engine.fires(x.data(), 0)) points.push_back(x);
  }
  return points;
}

// ---------------------------------------------------------------------------------------------
// fuzzylite

class FuzzyliteFile {
 public:
  FuzzyliteFile(const std::string& text, Format format, const Spec& spec) {
    switch (format) {
      case Format::kFis: engine_.reset(fl::FisImporter().fromString(text)); break;
      case Format::kFll: engine_.reset(fl::FllImporter().fromString(text)); break;
      case Format::kFcl: engine_.reset(fl::FclImporter().fromString(text)); break;
    }
    std::string status;
    if (!engine_->isReady(&status)) throw std::runtime_error("fuzzylite: engine not ready: " + status);
    for (size_t i = 0; i < spec.inputs.size(); ++i) inputs_.push_back(engine_->getInputVariable(i));
    output_ = engine_->getOutputVariable(0);
  }
  // fuzzylite's resolution for an integral defuzzifier (Mamdani), else 0.
  int resolution() const {
    const auto* integral = dynamic_cast<const fl::IntegralDefuzzifier*>(output_->getDefuzzifier());
    return integral ? integral->getResolution() : 0;
  }
  double evaluate(const std::vector<double>& x) {
    for (size_t i = 0; i < inputs_.size(); ++i) inputs_[i]->setValue(x[i]);
    engine_->process();
    return output_->getValue();
  }

 private:
  std::unique_ptr<fl::Engine> engine_;
  std::vector<fl::InputVariable*> inputs_;
  fl::OutputVariable* output_ = nullptr;
};

// ---------------------------------------------------------------------------------------------
// Octave's defuzz.m (fuzzy-logic-toolkit 0.4.6), on a sampled set y at samples x.

double octave_trapz(const std::vector<double>& x, const std::vector<double>& y) {
  double sum = 0.0;
  for (size_t i = 0; i + 1 < x.size(); ++i) sum += (x[i + 1] - x[i]) * (y[i + 1] + y[i]);
  return 0.5 * sum;
}

// Octave's answer, which for the bisector is the 1-based index of a sample (defuzz.m's bisector
// returns its loop variable `midpoint`, not x(midpoint)).
double octave_defuzz(Defuzzifier method, const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  switch (method) {
    case Defuzzifier::kCentroid: {
      std::vector<double> xy(n);
      for (size_t i = 0; i < n; ++i) xy[i] = x[i] * y[i];
      return octave_trapz(x, xy) / octave_trapz(x, y);
    }
    case Defuzzifier::kBisector: {
      const double half_area = octave_trapz(x, y) / 2;
      long upper = static_cast<long>(n), lower = 1, count = 1, midpoint = 0;
      while (lower <= upper && count++ < static_cast<long>(n)) {
        midpoint = static_cast<long>(std::floor((static_cast<double>(lower + upper)) / 2 + 0.5));
        std::vector<double> left(y.begin(), y.end());
        std::fill(left.begin() + midpoint, left.end(), 0.0);
        if (octave_trapz(x, left) - half_area > 0) upper = midpoint;
        else lower = midpoint;
      }
      return static_cast<double>(midpoint);
    }
    case Defuzzifier::kMeanOfMaximum:
    case Defuzzifier::kSmallestOfMaximum:
    case Defuzzifier::kLargestOfMaximum: {
      const double y_max = *std::max_element(y.begin(), y.end());
      double sum = 0.0, count = 0.0, smallest = std::numeric_limits<double>::infinity(), largest = -smallest;
      for (size_t i = 0; i < n; ++i)
        if (y[i] == y_max) {
          sum += x[i];
          count += 1.0;
          smallest = std::min(smallest, x[i]);
          largest = std::max(largest, x[i]);
        }
      return method == Defuzzifier::kMeanOfMaximum ? sum / count
             : method == Defuzzifier::kSmallestOfMaximum ? smallest
                                                         : largest;
    }
    case Defuzzifier::kWeightedAverage:
    case Defuzzifier::kWeightedSum: break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// MATLAB's smallest or largest of maximum: the maximal sample of least or greatest magnitude.
double matlab_extreme_of_maximum(bool smallest, const std::vector<double>& x, const std::vector<double>& y) {
  const double y_max = *std::max_element(y.begin(), y.end());
  double best = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < x.size(); ++i) {
    if (y[i] != y_max) continue;
    if (best != best || (smallest ? std::fabs(x[i]) < std::fabs(best) : std::fabs(x[i]) > std::fabs(best))) best = x[i];
  }
  return best;
}

// How far flcgen's defuzzifier (MATLAB's rule on the same samples) may be from Octave's on the
// aggregated set y, apart from rounding.
double rule_bound(Defuzzifier method, const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  switch (method) {
    case Defuzzifier::kCentroid: {
      // flcgen: c = sum x y / sum y. Octave's trapz gives the end samples half weight:
      // c' = (sum x y - m) / (sum y - e), m = (x0 y0 + xn yn) / 2, e = (y0 + yn) / 2, so
      // c - c' = (m - c e) / (sum y - e) = (y0 (x0 - c) + yn (xn - c)) / (2 (sum y - e)).
      double area = 0.0, moment = 0.0;
      for (size_t i = 0; i < n; ++i) {
        area += y[i];
        moment += x[i] * y[i];
      }
      const double c = moment / area;
      const double e = (y.front() + y.back()) / 2;
      return std::fabs(y.front() * (x.front() - c) + y.back() * (x.back() - c)) / (2 * (area - e));
    }
    case Defuzzifier::kBisector: return 2 * (x.back() - x.front()) / static_cast<double>(n - 1);
    case Defuzzifier::kSmallestOfMaximum:
    case Defuzzifier::kLargestOfMaximum:
      // By magnitude (MATLAB) against by value (Octave): the same unless the maxima straddle 0.
      return std::fabs(matlab_extreme_of_maximum(method == Defuzzifier::kSmallestOfMaximum, x, y) -
                       octave_defuzz(method, x, y));
    default: return 0.0;
  }
}

// ---------------------------------------------------------------------------------------------
// The parity table

struct Row {
  std::string controller, format;
  long fuzzylite_points = 0;
  double fuzzylite_diff = std::numeric_limits<double>::quiet_NaN();
  long octave_points = 0;
  double octave_diff = std::numeric_limits<double>::quiet_NaN();  // max |flcgen - Octave|
  double octave_bound = std::numeric_limits<double>::quiet_NaN();  // max of the documented bound
  std::string note;
};

std::vector<Row>& table() {
  static std::vector<Row> rows;
  return rows;
}

std::string markdown_table(const std::vector<Row>& rows) {
  std::ostringstream out;
  out << "| controller | format | points vs fuzzylite | max diff vs fuzzylite | points vs Octave | "
         "max diff vs Octave | bound vs Octave | note |\n"
      << "|---|---|---:|---:|---:|---:|---:|---|\n";
  for (const Row& row : rows)
    out << "| " << row.controller << " | " << row.format << " | "
        << (row.fuzzylite_points ? std::to_string(row.fuzzylite_points) : "-") << " | "
        << (row.fuzzylite_points ? scientific(row.fuzzylite_diff) : "-") << " | "
        << (row.octave_points ? std::to_string(row.octave_points) : "-") << " | "
        << (row.octave_points ? scientific(row.octave_diff) : "-") << " | "
        << (row.octave_points ? scientific(row.octave_bound) : "-") << " | " << row.note << " |\n";
  return out.str();
}

class TablePrinter : public ::testing::Environment {
 public:
  void TearDown() override {
    if (table().empty()) return;
    std::printf("\nParity table (flcgen against fuzzylite 6 and Octave fuzzy-logic-toolkit):\n\n%s\n",
                markdown_table(table()).c_str());
  }
};
const auto* const kTablePrinter = ::testing::AddGlobalTestEnvironment(new TablePrinter);

// ---------------------------------------------------------------------------------------------
// The test

// worst = max(worst, diff), where a NaN diff sticks (std::max would drop it).
void raise(double& worst, double diff) {
  if (!(diff <= worst)) worst = diff;
}

std::string format_label(Format format, bool exported) {
  return std::string(interop::format_name(format)) + (exported ? " (flcgen export)" : "");
}

class Parity : public ::testing::TestWithParam<ParityCase> {};

TEST_P(Parity, AgreesWithFuzzyliteAndOctave) {
  const ParityCase& parity_case = GetParam();
  const std::string path = source_path(parity_case.path);
  const bool is_fis = fs::path(path).extension() == ".fis";
  const Spec spec = is_fis ? interop::import_file(path) : load_spec(path);
  const ScopedMachEps exact(0.0);
  const bool mamdani = spec.outputs[0].kind == OutputKind::kMamdani;

  // MATLAB's reading (and Octave's sampling) of a Mamdani output; a .fis import has it already.
  Spec matlab = spec;
  if (mamdani) {
    matlab.semantics = Semantics::kMatlab;
    matlab.tolerance = 0.0;
    matlab.outputs[0].sampling = Sampling::kEndpoints;
    matlab.outputs[0].resolution = kOctaveSamples;
  }
  const Engine octave_engine(matlab);
  const std::vector<std::vector<double>> points = parity_points(spec, octave_engine);

  // fuzzylite's reading of the same controller, at a resolution: its midpoints and defuzzifiers.
  const auto fuzzylite_view = [&](int resolution) {
    Spec view = spec;
    view.semantics = Semantics::kFuzzylite;
    view.tolerance = 0.0;
    if (mamdani) {
      view.outputs[0].sampling = Sampling::kMidpoint;
      view.outputs[0].resolution = resolution;
    }
    return view;
  };

  // The files fuzzylite and Octave read: the .fis itself, and what flcgen writes.
  struct Source {
    Format format;
    bool exported;
    std::string text;
  };
  // A .fis says nothing of the sampling (MATLAB and Octave: 101 points, both ends), an .fll and
  // an .fcl nothing of it either (fuzzylite: midpoints; FCL: its default 100), so flcgen exports
  // each from the spec read as that format's readers read it.
  const Spec fuzzylite_sampled = fuzzylite_view(100);
  std::vector<Source> sources;
  std::vector<Row> rows;
  if (is_fis) sources.push_back({Format::kFis, false, read_text(path)});
  for (const auto& [format, sampled] : {std::pair<Format, const Spec*>{Format::kFis, &matlab},
                                        {Format::kFll, &fuzzylite_sampled}, {Format::kFcl, &fuzzylite_sampled}}) {
    try {
      sources.push_back({format, true, interop::export_text(*sampled, format)});
    } catch (const SpecError& error) {
      ADD_FAILURE() << parity_case.name << ": flcgen cannot export it as ." << interop::format_name(format) << ": "
                    << error.what();
      Row row;
      row.controller = parity_case.name;
      row.format = format_label(format, true);
      row.note = std::string("export failed: ") + error.what();
      table().push_back(row);
    }
  }

  for (const Source& source : sources) {
    Row row;
    row.controller = parity_case.name;
    row.format = format_label(source.format, source.exported);
    FuzzyliteFile fuzzylite(source.text, source.format, spec);
    if (mamdani) {
      ASSERT_GT(fuzzylite.resolution(), 1) << row.format;
    }
    const Engine engine(fuzzylite_view(fuzzylite.resolution()));
    double worst = 0.0;
    for (const std::vector<double>& x : points) {
      const double ours = engine.evaluate(x.data()), theirs = fuzzylite.evaluate(x);
      raise(worst, std::fabs(ours - theirs));
    }
    row.fuzzylite_points = static_cast<long>(points.size());
    row.fuzzylite_diff = worst;
    if (mamdani) row.note = "fuzzylite's reading, at " + std::to_string(fuzzylite.resolution()) + " midpoints";
    EXPECT_LE(worst, kTolerance) << parity_case.name << ", " << row.format << ": flcgen against fuzzylite";
    rows.push_back(row);
  }

  // Octave, in one process: the .fis itself on kOctavePoints, flcgen's .fis on the first
  // kOctaveExportPoints of those.
  if (const auto why = oracle::octave_unavailable()) {
    for (const Row& row : rows) table().push_back(row);
    GTEST_SKIP() << *why;
  }
  const TempFolder folder("parity");
  std::vector<oracle::OctaveJob> jobs;
  std::vector<size_t> job_row;
  for (size_t s = 0; s < sources.size(); ++s) {
    if (sources[s].format != Format::kFis) continue;
    std::string fis_path = path;
    size_t count = static_cast<size_t>(kOctavePoints);
    if (sources[s].exported) {
      fis_path = folder.path() + "/" + parity_case.name + ".fis";
      std::ofstream(fis_path) << sources[s].text;
      count = static_cast<size_t>(kOctaveExportPoints);
    }
    jobs.push_back({fis_path, std::vector<std::vector<double>>(points.begin(), points.begin() + static_cast<long>(count))});
    job_row.push_back(s);
  }
  const oracle::OctaveRun run = oracle::run_octave_evalfis(jobs, kOctaveSamples);
  const Defuzzifier method = spec.outputs[0].defuzzifier;
  for (size_t j = 0; j < jobs.size(); ++j) {
    Row& row = rows[job_row[j]];
    const oracle::OctaveResult& result = run.results[j];
    if (result.error) {
      ADD_FAILURE() << parity_case.name << ", " << row.format << ": Octave refused the file: " << *result.error;
      row.note += (row.note.empty() ? "" : "; ") + std::string("Octave: ") + *result.error;
      continue;
    }
    double worst = 0.0, worst_bound = 0.0, worst_rule = 0.0;
    for (size_t i = 0; i < jobs[j].points.size(); ++i) {
      const double* x = jobs[j].points[i].data();
      const double octave = result.outputs[i];
      const double ours = octave_engine.evaluate(x);
      if (!mamdani) {
        raise(worst, std::fabs(ours - octave));
        continue;
      }
      const std::vector<double>& samples = octave_engine.output_samples();
      const std::vector<double> aggregate = octave_engine.aggregate(x);
      // The inference: Octave's defuzzifier on flcgen's aggregated set gives Octave's answer.
      raise(worst_rule, std::fabs(octave_defuzz(method, samples, aggregate) - octave));
      // The defuzzifier: flcgen's answer (MATLAB's rule) against Octave's, within the rule's bound.
      if (method == Defuzzifier::kBisector && !(octave >= 1 && octave <= static_cast<double>(samples.size()))) {
        ADD_FAILURE() << parity_case.name << ", point " << i << ": Octave's bisector answered " << octave
                      << ", not a sample index";
        continue;
      }
      const double octave_x = method == Defuzzifier::kBisector
                                  ? samples.at(static_cast<size_t>(octave) - 1)  // a 1-based sample index
                                  : octave;
      const double diff = std::fabs(ours - octave_x), bound = rule_bound(method, samples, aggregate);
      raise(worst, diff);
      raise(worst_bound, bound);
      EXPECT_LE(diff, bound + kTolerance) << parity_case.name << ", " << row.format << ", point " << i;
    }
    row.octave_points = static_cast<long>(jobs[j].points.size());
    row.octave_diff = worst;
    row.octave_bound = mamdani ? worst_bound + kTolerance : kTolerance;
    if (mamdani) {
      row.note += "; Octave's defuzz.m on flcgen's aggregate: " + scientific(worst_rule);
      if (method == Defuzzifier::kBisector) row.note += "; Octave's bisector index mapped to its sample";
      EXPECT_LE(worst_rule, kTolerance) << parity_case.name << ", " << row.format
                                        << ": Octave's defuzzifier on flcgen's aggregated set against evalfis";
    } else {
      EXPECT_LE(worst, kTolerance) << parity_case.name << ", " << row.format << ": flcgen against Octave";
    }
  }
  std::printf("Octave: %zu jobs in %.1f s\n", jobs.size(), run.seconds);
  std::printf("%s", markdown_table(rows).c_str());
  for (const Row& row : rows) table().push_back(row);
}

// The controllers of specs/interop/ together use every membership function a .fis can hold,
// both inference types and every operator, defuzzifier and input count the issue names.
TEST(ParityControllers, CoverEveryShapeAndMethod) {
  std::set<Shape> shapes;
  std::set<std::string> kinds;
  std::set<Defuzzifier> defuzzifiers;
  std::set<TNorm> ands, implications;
  std::set<SNorm> ors, aggregations;
  std::set<size_t> input_counts;
  bool or_rule = false, partial_rule = false;
  int controllers = 0;
  for (const ParityCase& parity_case : kCases) {
    if (fs::path(parity_case.path).extension() != ".fis") continue;
    const Spec spec = interop::import_file(source_path(parity_case.path));
    ++controllers;
    const OutputVariable& output = spec.outputs[0];
    const bool mamdani = output.kind == OutputKind::kMamdani;
    for (const InputVariable& input : spec.inputs)
      for (const Term& term : input.terms) shapes.insert(term.shape);
    if (mamdani)
      for (const OutputTerm& term : output.terms) shapes.insert(term.set.shape);
    kinds.insert(mamdani ? "mamdani" : output.is_constant_sugeno() ? "constant" : "linear");
    defuzzifiers.insert(output.defuzzifier);
    input_counts.insert(spec.inputs.size());
    for (const Rule& rule : spec.rules) {
      const FlatAntecedent flat = *flat_antecedent(rule, spec.inputs.size());
      const long tests = std::count_if(flat.terms.begin(), flat.terms.end(), [](int t) { return t != Rule::kAnyTerm; });
      const bool is_or = flat.connective == FlatAntecedent::Connective::kOr;
      if (tests > 1 && !is_or) ands.insert(spec.blocks[0].conjunction);
      if (tests > 1 && is_or) ors.insert(spec.blocks[0].disjunction);
      or_rule = or_rule || is_or;
      partial_rule = partial_rule || tests < static_cast<long>(spec.inputs.size());
    }
    if (mamdani) {
      implications.insert(spec.blocks[0].implication);
      aggregations.insert(*output.aggregation);
    }
  }
  EXPECT_GE(controllers, 8);
  for (Shape shape : {Shape::kTriangle, Shape::kTrapezoid, Shape::kGaussian, Shape::kGaussian2, Shape::kBell,
                      Shape::kSigmoid, Shape::kSigmoidDifference, Shape::kSigmoidProduct, Shape::kZShape,
                      Shape::kSShape, Shape::kPiShape})
    EXPECT_TRUE(shapes.count(shape)) << shape_name(shape);
  EXPECT_EQ(kinds, (std::set<std::string>{"constant", "linear", "mamdani"}));
  EXPECT_EQ(defuzzifiers.size(), 7u);
  EXPECT_EQ(ands, (std::set<TNorm>{TNorm::kMinimum, TNorm::kProduct}));
  EXPECT_EQ(ors, (std::set<SNorm>{SNorm::kMaximum, SNorm::kProbabilisticSum}));
  EXPECT_EQ(implications, (std::set<TNorm>{TNorm::kMinimum, TNorm::kProduct}));
  EXPECT_EQ(aggregations, (std::set<SNorm>{SNorm::kMaximum, SNorm::kUnboundedSum}));
  EXPECT_EQ(input_counts, (std::set<size_t>{1, 2, 3}));
  EXPECT_TRUE(or_rule);
  EXPECT_TRUE(partial_rule);
}

// ---------------------------------------------------------------------------------------------
// Where fuzzylite and Octave disagree with each other, each case measured on a small .fis, all in
// one octave-cli process (docs/interop.md#parity-with-fuzzylite-and-octave lists them).

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("'" + from + "' is not in the text");
  return text.replace(at, from.size(), to);
}

double fuzzylite_fis(const std::string& text, const std::vector<double>& x) {
  std::unique_ptr<fl::Engine> engine(fl::FisImporter().fromString(text));
  for (size_t i = 0; i < x.size(); ++i) engine->getInputVariable(i)->setValue(x[i]);
  engine->process();
  return engine->getOutputVariable(0)->getValue();
}

double logistic(double slope, double center, double x) { return 1.0 / (1.0 + std::exp(-slope * (x - center))); }

const char* const kDsigmfProbe = R"([System]
Name='dsigmf_probe'
Type='sugeno'
Version=2.0
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtsum'

[Input1]
Name='x'
Range=[-5 5]
NumMFs=2
MF1='bump':'dsigmf',[2 0 8 1]
MF2='everywhere':'trapmf',[-7 -6 6 7]

[Output1]
Name='y'
Range=[0 1]
NumMFs=2
MF1='one':'constant',[1]
MF2='zero':'constant',[0]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
)";

// Two rules that always fire fully, on overlapping sets: their sum reaches 5/3 where they cross.
const char* const kSumProbe = R"([System]
Name='sum_probe'
Type='mamdani'
Version=2.0
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='sum'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0 1]
NumMFs=1
MF1='always':'trapmf',[-2 -1 2 3]

[Output1]
Name='y'
Range=[0 10]
NumMFs=2
MF1='low':'trimf',[0 3 6]
MF2='high':'trimf',[2 4 9]

[Rules]
1, 1 (1) : 1
1, 2 (1) : 1
)";

TEST(OracleDisagreements, AreMeasured) {
  if (const auto why = oracle::octave_unavailable()) GTEST_SKIP() << *why;
  const ScopedMachEps exact(0.0);
  const std::string nv = read_text(source_path("specs/interop/nguyen_vu_2021.fis"));
  const std::string thermostat = read_text(source_path("specs/interop/thermostat.fis"));
  const std::string fan = read_text(source_path("specs/interop/cooling_fan_or.fis"));
  const std::string smooth = read_text(source_path("specs/interop/smooth_heading_sugeno.fis"));
  const std::string bisector = read_text(source_path("specs/interop/heading_gauss_bisector.fis"));

  // (a) AggMethod='max' in a Sugeno file: Octave merges the rules with equal outputs by max.
  const std::string nv_max = replaced(nv, "AggMethod='sum'", "AggMethod='max'");
  const Spec nv_spec = interop::import_text(nv, "nguyen_vu_2021.fis", Format::kFis);
  std::vector<std::vector<double>> nv_points = parity_points(nv_spec, Engine(nv_spec));
  nv_points.resize(100);
  // (c) dsigmf where the second sigmoid is above the first (x > 1.38): Octave clamps, fuzzylite |.|.
  const std::vector<std::vector<double>> dsigmf_points = {{-1.0}, {0.5}, {2.0}, {3.0}, {4.0}};
  // (d) the unbounded sum.
  const std::vector<std::vector<double>> sum_points = {{0.5}};
  // (e) no rule fires: the thermostat without its rule for 'cold', at temp_error 8; the fan with
  // 'saturated' narrowed to [0.99, 1], at 30 degrees and load 0.97.
  const std::string no_cold = replaced(replaced(thermostat, "NumRules=5", "NumRules=4"), "5, 5 (1) : 1\n", "");
  const char* const kMamdaniMethods[] = {"centroid", "bisector", "mom", "som", "lom"};
  const std::string fan_gap = replaced(fan, "'smf',[0.8 1]", "'smf',[0.99 1]");
  // (f) an input outside its range; vertical edges; a gbellmf slope that is not an integer.
  const std::string vertical = replaced(thermostat, "[-12 -11 -6 -2]", "[-10 -10 -6 -2]");
  const std::string bell = replaced(bisector, "'gbellmf',[0.6 3 1.5]", "'gbellmf',[0.6 2.5 1.5]");

  const TempFolder folder("disagreements");
  std::vector<oracle::OctaveJob> jobs;
  const auto job = [&](const std::string& name, const std::string& text, std::vector<std::vector<double>> points) {
    const std::string file = folder.path() + "/" + name + ".fis";
    std::ofstream(file) << text;
    jobs.push_back({file, std::move(points)});
    return jobs.size() - 1;
  };
  const size_t nv_max_job = job("nv_max", nv_max, nv_points);
  const size_t dsigmf_job = job("dsigmf", kDsigmfProbe, dsigmf_points);
  const size_t sum_job = job("sum", kSumProbe, sum_points);
  std::vector<size_t> no_rule_jobs;
  for (const char* method : kMamdaniMethods)
    no_rule_jobs.push_back(job(std::string("no_rule_") + method,
                               replaced(no_cold, "DefuzzMethod='centroid'", std::string("DefuzzMethod='") + method + "'"),
                               {{8.0}}));
  const size_t fan_job = job("fan_gap", fan_gap, {{30.0, 0.97}});
  const size_t range_job = job("out_of_range", smooth, {{0.3, 1.5}, {0.3, 2.0}});
  const size_t vertical_job = job("vertical", vertical, {{-8.0}});
  const size_t bell_job = job("bell", bell, {{0.1, 1.0}});
  const oracle::OctaveRun run = oracle::run_octave_evalfis(jobs, kOctaveSamples);
  for (size_t j : {nv_max_job, dsigmf_job, sum_job, no_rule_jobs[0]})
    ASSERT_FALSE(run.results[j].error) << jobs[j].fis_path << ": " << *run.results[j].error;

  // (a) fuzzylite ignores the aggregation of a Takagi-Sugeno output; Octave does not.
  double fl_max_vs_sum = 0.0, octave_max_vs_fl = 0.0;
  for (size_t i = 0; i < nv_points.size(); ++i) {
    const double fl_sum = fuzzylite_fis(nv, nv_points[i]), fl_max = fuzzylite_fis(nv_max, nv_points[i]);
    raise(fl_max_vs_sum, std::fabs(fl_max - fl_sum));
    raise(octave_max_vs_fl, std::fabs(run.results[nv_max_job].outputs[i] - fl_sum));
  }
  EXPECT_EQ(fl_max_vs_sum, 0.0);
  EXPECT_GT(octave_max_vs_fl, 0.5);
  // MATLAB ignores a Sugeno system's AggMethod: flcgen imports it and sums, as fuzzylite does.
  const Engine nv_max_engine(interop::import_text(nv_max, "nv_max.fis", Format::kFis));
  double flcgen_vs_fl = 0.0;
  for (const std::vector<double>& x : nv_points) raise(flcgen_vs_fl, std::fabs(nv_max_engine.evaluate(x.data()) - fuzzylite_fis(nv, x)));
  EXPECT_LE(flcgen_vs_fl, kTolerance);
  std::printf("(a) nguyen_vu_2021 with AggMethod='max', %zu points: fuzzylite max vs sum %s, Octave vs fuzzylite %s, "
              "flcgen vs fuzzylite %s\n",
              nv_points.size(), scientific(fl_max_vs_sum).c_str(), scientific(octave_max_vs_fl).c_str(),
              scientific(flcgen_vs_fl).c_str());

  // (c) dsigmf: MATLAB f1 - f2 (flcgen, a .fis keeping MATLAB's meaning), Octave max(0, min(1,
  // f1 - f2)), fuzzylite |f1 - f2|.
  const Engine dsigmf_engine(interop::import_text(kDsigmfProbe, "dsigmf.fis", Format::kFis));
  for (size_t i = 0; i < dsigmf_points.size(); ++i) {
    const double x = dsigmf_points[i][0];
    const double difference = logistic(2, 0, x) - logistic(8, 1, x);
    EXPECT_NEAR(run.results[dsigmf_job].outputs[i], std::clamp(difference, 0.0, 1.0), 1e-12) << "x = " << x;
    EXPECT_NEAR(fuzzylite_fis(kDsigmfProbe, dsigmf_points[i]), std::fabs(difference), 1e-12) << "x = " << x;
    EXPECT_NEAR(dsigmf_engine.evaluate(&x), difference, 1e-12) << "x = " << x;
    std::printf("(c) dsigmf [2 0 8 1] at %g: f1 - f2 = %.6f, Octave %.6f, fuzzylite %.6f, flcgen %.6f\n", x, difference,
                run.results[dsigmf_job].outputs[i], fuzzylite_fis(kDsigmfProbe, dsigmf_points[i]),
                dsigmf_engine.evaluate(&x));
  }

  // (d) AggMethod='sum' is the unbounded sum in Octave, fuzzylite and flcgen.
  {
    Spec sum_spec = interop::import_text(kSumProbe, "sum.fis", Format::kFis);
    const Engine engine(sum_spec);
    const double x = 0.5;
    std::vector<double> unbounded = engine.aggregate(&x), bounded = unbounded;
    for (double& y : bounded) y = std::min(y, 1.0);
    const double y_max = *std::max_element(unbounded.begin(), unbounded.end());
    const double octave = run.results[sum_job].outputs[0];
    EXPECT_GT(y_max, 1.5);
    EXPECT_NEAR(octave, octave_defuzz(Defuzzifier::kCentroid, engine.output_samples(), unbounded), 1e-12);
    EXPECT_GT(std::fabs(octave - octave_defuzz(Defuzzifier::kCentroid, engine.output_samples(), bounded)), 1e-3);
    EXPECT_NEAR(engine.evaluate(&x), octave, kTolerance);  // both sets are 0 at the ends of the range
    sum_spec.semantics = Semantics::kFuzzylite;
    sum_spec.outputs[0].sampling = Sampling::kMidpoint;
    sum_spec.outputs[0].resolution = 100;
    EXPECT_NEAR(Engine(sum_spec).evaluate(&x), fuzzylite_fis(kSumProbe, {x}), kTolerance);
    std::printf("(d) sum of two full rules: aggregate up to %.4f; Octave %.12f, bounded sum would give %.12f\n",
                y_max, octave, octave_defuzz(Defuzzifier::kCentroid, engine.output_samples(), bounded));
  }

  // (e) No rule fires. Octave: centroid 0/0, the bisector's last index, the maximum-based ones
  // over a set that is 0 everywhere; a Sugeno system fails. fuzzylite: the output's default
  // (NaN, a .fis has none). MATLAB and flcgen: the middle of the range.
  const double expected_octave[] = {std::numeric_limits<double>::quiet_NaN(), 101.0, 50.0, 0.0, 100.0};
  for (size_t m = 0; m < no_rule_jobs.size(); ++m) {
    const oracle::OctaveResult& result = run.results[no_rule_jobs[m]];
    ASSERT_FALSE(result.error) << kMamdaniMethods[m] << ": " << *result.error;
    const double octave = result.outputs[0];
    if (m == 0) EXPECT_TRUE(std::isnan(octave)) << octave;
    else EXPECT_EQ(octave, expected_octave[m]) << kMamdaniMethods[m];
    const std::string text = replaced(no_cold, "DefuzzMethod='centroid'", std::string("DefuzzMethod='") + kMamdaniMethods[m] + "'");
    EXPECT_TRUE(std::isnan(fuzzylite_fis(text, {8.0}))) << kMamdaniMethods[m];
    const Spec spec = interop::import_text(text, "no_rule.fis", Format::kFis);
    const double x = 8.0;
    EXPECT_EQ(Engine(spec).evaluate(&x), 50.0) << kMamdaniMethods[m];
    std::printf("(e) no rule fires, %s: Octave %g, fuzzylite NaN, flcgen 50\n", kMamdaniMethods[m], octave);
  }
  ASSERT_TRUE(run.results[fan_job].error);
  EXPECT_NE(run.results[fan_job].error->find("out of bound"), std::string::npos) << *run.results[fan_job].error;
  EXPECT_TRUE(std::isnan(fuzzylite_fis(fan_gap, {30.0, 0.97})));
  {
    const Spec spec = interop::import_text(fan_gap, "fan_gap.fis", Format::kFis);
    const double x[2] = {30.0, 0.97};
    EXPECT_EQ(Engine(spec).evaluate(x), 50.0);
  }
  std::printf("(e) no Sugeno rule fires: Octave fails (%s), fuzzylite NaN, flcgen 50\n",
              run.results[fan_job].error->c_str());

  // (f) An input beyond its range: Octave refuses the whole batch; MATLAB (a warning), fuzzylite
  // and flcgen reading a .fis evaluate the terms there; a flcgen spec that locks its inputs'
  // ranges (the YAML default) clamps it onto the range first.
  ASSERT_TRUE(run.results[range_job].error);
  EXPECT_NE(run.results[range_job].error->find("matrix of input values"), std::string::npos);
  {
    Spec spec = interop::import_text(smooth, "smooth.fis", Format::kFis);
    const double inside[2] = {0.3, 1.5}, beyond[2] = {0.3, 2.0};
    const double fl_inside = fuzzylite_fis(smooth, {0.3, 1.5}), fl_beyond = fuzzylite_fis(smooth, {0.3, 2.0});
    EXPECT_GT(std::fabs(fl_beyond - fl_inside), 1e-6);
    EXPECT_NEAR(Engine(spec).evaluate(beyond), fl_beyond, kTolerance);
    for (InputVariable& input : spec.inputs) input.lock_range = true;
    EXPECT_EQ(Engine(spec).evaluate(beyond), Engine(spec).evaluate(inside));
    std::printf("(f) velocity 2.0 of [0, 1.5]: Octave fails (%s); fuzzylite %.9f (%.9f at 1.5); flcgen as the .fis "
                "reads %.9f, locked to the range %.9f\n",
                run.results[range_job].error->c_str(), fl_beyond, fl_inside,
                Engine(interop::import_text(smooth, "smooth.fis", Format::kFis)).evaluate(beyond), Engine(spec).evaluate(beyond));
  }
  // Octave's own limits: no vertical edge in trimf/trapmf, an integer gbellmf slope.
  ASSERT_TRUE(run.results[vertical_job].error);
  EXPECT_NE(run.results[vertical_job].error->find("trapmf's second argument"), std::string::npos);
  ASSERT_TRUE(run.results[bell_job].error);
  EXPECT_NE(run.results[bell_job].error->find("gbellmf's second argument"), std::string::npos);
  std::printf("(f) trapmf [-10 -10 -6 -2]: Octave fails (%s); gbellmf slope 2.5: Octave fails (%s)\n",
              run.results[vertical_job].error->c_str(), run.results[bell_job].error->c_str());
  // (d) probor: the toolkit has none (the driver defines it as algebraic_sum).
  EXPECT_FALSE(run.probor_on_path);
  std::printf("Octave: %zu probe jobs in %.1f s\n", jobs.size(), run.seconds);
}

INSTANTIATE_TEST_SUITE_P(Oracles, Parity, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<ParityCase>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace flcgen
