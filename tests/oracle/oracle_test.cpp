// flcgen::Engine against an independent implementation, fuzzylite 6 (tests/oracle/fuzzylite_bridge),
// on the paper's spec and the examples in specs/examples/.
//
// At fuzzylite's default tolerance (macheps 1e-6) the two are compared on a seeded pseudo-random
// set and on a grid, leaving out the two kinds of points where fuzzylite rounds by design:
//   - an input within kBreakpointMargin of a breakpoint of its input: fuzzylite snaps x onto a
//     breakpoint less than 1e-6 away. A point exactly on a breakpoint is kept: there fuzzylite's
//     comparisons come out as flcgen's unless another breakpoint is close, and then the point
//     is within the margin of that one and left out; the grid has every breakpoint;
//   - a rule firing with a strength in (0, kWeakFiringMargin): fuzzylite drops strengths below 1e-6.
// With fuzzylite's tolerance set to 0 the two must agree everywhere, inside those bands too.
// Each comparison records its point counts and its largest difference (RecordProperty).
//
// The cases cover every membership shape (the smooth ones in gaussian_heading, sigmoid_linear_or
// and mamdani_smooth), constant and linear Sugeno outputs with the weighted average and the
// weighted sum, OR rules with max and the probabilistic sum, and Mamdani outputs with min and
// product implication, max and sum aggregation and all five defuzzifiers, at the spec's
// resolution with midpoint sampling (fuzzylite's). Some cases vary a file's inference settings
// (OracleCase::adjust). Mamdani points where rules fire but the sampled aggregate is 0 are left
// out: flcgen gives the default there, fuzzylite NaN (docs/spec.md#mamdani-inference).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "fuzzy/membership.hpp"
#include "oracle/fuzzylite_bridge.hpp"
#include "simulator/simulator.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using oracle::ScopedMachEps;

constexpr double kTolerance = 1e-9;           // max |flcgen - fuzzylite|, in the output's unit
constexpr double kBreakpointMargin = 1e-5;    // in the input's unit: ten times fuzzylite's 1e-6
constexpr double kWeakFiringMargin = 1e-5;    // firing strength: ten times fuzzylite's 1e-6
constexpr long kMinPoints = 10'000;           // compared points, per set (random and grid)
constexpr int kRandomCandidates = 20'000;
constexpr std::uint64_t kSeed = 20210521;

struct OracleCase {
  const char* name;
  const char* spec;  // relative to the source tree
  // Only the comparison without fuzzylite's tolerance: for Gaussian and bell terms, whose tails
  // give some rule a strength below 1e-6 at nearly every point (fuzzylite drops those rules, and
  // the default-tolerance comparison skips such points, leaving too few), and for smallest/largest
  // of maximum on smooth sets, where fuzzylite takes degrees within 1e-6 of the maximum as equal
  // to it (Op::isGt, Op::isGE) and so picks a neighbouring sample.
  bool exact_only = false;
  void (*adjust)(Spec&) = nullptr;  // a variant of the file's inference settings
};

const OracleCase kCases[] = {
    {"nguyen_vu_2021", "specs/nguyen_vu_2021.yaml"},
    {"min_and_trapezoids", "specs/examples/min_and_trapezoids.yaml"},
    {"shoulders_rule_list", "specs/examples/shoulders_rule_list.yaml"},
    {"three_input_cross_track", "specs/examples/three_input_cross_track.yaml"},
    {"one_input_heading", "specs/examples/one_input_heading.yaml"},
    {"shoulders_weighted_sum", "specs/examples/shoulders_rule_list.yaml", false,
     [](Spec& s) { s.outputs[0].defuzzifier = Defuzzifier::kWeightedSum; }},
    {"gaussian_heading", "specs/examples/gaussian_heading.yaml", true},
    {"gaussian_heading_weighted_sum", "specs/examples/gaussian_heading.yaml", true,
     [](Spec& s) { s.outputs[0].defuzzifier = Defuzzifier::kWeightedSum; }},
    {"sigmoid_linear_or", "specs/examples/sigmoid_linear_or.yaml"},
    {"sigmoid_linear_or_max_product", "specs/examples/sigmoid_linear_or.yaml", false,
     [](Spec& s) {
       s.blocks[0].disjunction = SNorm::kMaximum;
       s.blocks[0].conjunction = TNorm::kProduct;
       s.outputs[0].defuzzifier = Defuzzifier::kWeightedSum;
     }},
    {"mamdani_heading", "specs/examples/mamdani_heading.yaml"},
    {"mamdani_heading_min_max", "specs/examples/mamdani_heading.yaml", false,
     [](Spec& s) {
       s.blocks[0].implication = TNorm::kMinimum;
       s.outputs[0].aggregation = SNorm::kMaximum;
     }},
    {"mamdani_heading_bisector", "specs/examples/mamdani_heading.yaml", false,
     [](Spec& s) { s.outputs[0].defuzzifier = Defuzzifier::kBisector; }},
    {"mamdani_heading_mean_of_maximum", "specs/examples/mamdani_heading.yaml", false,
     [](Spec& s) { s.outputs[0].defuzzifier = Defuzzifier::kMeanOfMaximum; }},
    {"mamdani_heading_smallest_of_maximum", "specs/examples/mamdani_heading.yaml", false,
     [](Spec& s) { s.outputs[0].defuzzifier = Defuzzifier::kSmallestOfMaximum; }},
    {"mamdani_heading_largest_of_maximum", "specs/examples/mamdani_heading.yaml", false,
     [](Spec& s) { s.outputs[0].defuzzifier = Defuzzifier::kLargestOfMaximum; }},
    {"mamdani_smooth", "specs/examples/mamdani_smooth.yaml"},
    {"mamdani_smooth_centroid_min_max", "specs/examples/mamdani_smooth.yaml", false,
     [](Spec& s) {
       s.outputs[0].defuzzifier = Defuzzifier::kCentroid;
       s.blocks[0].implication = TNorm::kMinimum;
       s.outputs[0].aggregation = SNorm::kMaximum;
       s.blocks[0].disjunction = SNorm::kProbabilisticSum;
       s.outputs[0].resolution = 157;
     }},
    {"mamdani_smooth_mean_of_maximum", "specs/examples/mamdani_smooth.yaml", false,
     [](Spec& s) {
       s.outputs[0].defuzzifier = Defuzzifier::kMeanOfMaximum;
       s.outputs[0].aggregation = SNorm::kMaximum;
     }},
    {"mamdani_smooth_smallest_of_maximum", "specs/examples/mamdani_smooth.yaml", true,
     [](Spec& s) { s.outputs[0].defuzzifier = Defuzzifier::kSmallestOfMaximum; }},
    {"mamdani_smooth_largest_of_maximum", "specs/examples/mamdani_smooth.yaml", true,
     [](Spec& s) {
       s.outputs[0].defuzzifier = Defuzzifier::kLargestOfMaximum;
       s.blocks[0].implication = TNorm::kMinimum;
     }},
};

void PrintTo(const OracleCase& oracle_case, std::ostream* out) { *out << oracle_case.spec; }

std::string source_path(const std::string& relative) { return std::string(FLCGEN_SOURCE_DIR) + "/" + relative; }

std::string scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
}


// A seeded uniform stream that is the same on every standard library.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(engine_() >> 11) * 0x1.0p-53);
  }

 private:
  std::mt19937_64 engine_;
};

// Every breakpoint of every term of an input, and the range limits, sorted. The knots of the
// quadratic splines (z, s, pi: each start, middle and end) count too, since fuzzylite compares x
// with them; the other smooth shapes' parameters are no breakpoints.
std::vector<double> breakpoints(const InputVariable& input) {
  std::vector<double> points = {input.min, input.max};
  for (const Term& term : input.terms) {
    const auto& p = term.points;
    if (term.piecewise_linear()) {
      for (int k = 0; k < term.point_count(); ++k) points.push_back(p[k]);
    } else if (term.shape == Shape::kZShape || term.shape == Shape::kSShape) {
      points.insert(points.end(), {p[0], 0.5 * (p[0] + p[1]), p[1]});
    } else if (term.shape == Shape::kPiShape) {
      points.insert(points.end(), {p[0], 0.5 * (p[0] + p[1]), p[1], p[2], 0.5 * (p[2] + p[3]), p[3]});
    }
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

double clamped(const InputVariable& input, double x) { return std::clamp(x, input.min, input.max); }

// The firing strength of each rule at x, computed here from the membership functions.
std::vector<double> firing_strengths(const Spec& spec, const double* x) {
  std::vector<double> strengths;
  for (const Rule& rule : spec.rules) {
    const FlatAntecedent flat = *flat_antecedent(rule, spec.inputs.size());  // the examples' rules are flat
    const bool conjunction = flat.connective == FlatAntecedent::Connective::kAnd;
    double w = conjunction ? 1.0 : 0.0;
    for (size_t i = 0; i < spec.inputs.size(); ++i) {
      if (flat.terms[i] == Rule::kAnyTerm) continue;
      const InputVariable& input = spec.inputs[i];
      const double mu = membership(input.terms[static_cast<size_t>(flat.terms[i])], clamped(input, x[i]));
      if (conjunction)
        w = spec.blocks[0].conjunction == TNorm::kProduct ? w * mu : std::min(w, mu);
      else
        w = spec.blocks[0].disjunction == SNorm::kMaximum ? std::max(w, mu) : w + mu - w * mu;
    }
    strengths.push_back(w);
  }
  return strengths;
}

bool any_rule_fires(const Spec& spec, const double* x) {
  for (double w : firing_strengths(spec, x))
    if (w > 0.0) return true;
  return false;
}

bool near_breakpoint(const Spec& spec, const std::vector<std::vector<double>>& edges, const double* x) {
  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    const double xi = clamped(spec.inputs[i], x[i]);
    for (double edge : edges[i]) {
      const double distance = std::abs(xi - edge);
      if (distance > 0.0 && distance < kBreakpointMargin) return true;
    }
  }
  return false;
}

bool has_weak_rule(const Spec& spec, const double* x) {
  for (double w : firing_strengths(spec, x))
    if (w > 0.0 && w < kWeakFiringMargin) return true;
  return false;
}

struct Comparison {
  long compared = 0, near_breakpoint = 0, weak_rule = 0, outside_range = 0;
  long empty_aggregate = 0;  // Mamdani: rules fire, but the cut sets are 0 at every sample
  double max_difference = 0.0;
  std::vector<double> worst;  // the point of max_difference
  double output_min = std::numeric_limits<double>::infinity();
  double output_max = -std::numeric_limits<double>::infinity();

  std::string worst_point() const {
    std::ostringstream out;
    out.precision(17);
    for (size_t i = 0; i < worst.size(); ++i) out << (i ? ", " : "") << worst[i];
    return "(" + out.str() + ")";
  }
};

// Compares the two engines at a list of points (input_count values each).
class OracleComparer {
 public:
  OracleComparer(const Spec& spec, bool skip_tolerance_zones)
      : spec_(spec), engine_(spec), fuzzylite_(spec), skip_(skip_tolerance_zones) {
    for (const InputVariable& input : spec.inputs) edges_.push_back(breakpoints(input));
  }

  Comparison compare(const std::vector<double>& points) {
    Comparison result;
    const size_t n = spec_.inputs.size();
    for (size_t p = 0; p + n <= points.size(); p += n) {
      const double* x = &points[p];
      if (skip_ && near_breakpoint(spec_, edges_, x)) {
        ++result.near_breakpoint;
        continue;
      }
      if (skip_ && has_weak_rule(spec_, x)) {
        ++result.weak_rule;
        continue;
      }
      if (spec_.outputs[0].kind == OutputKind::kMamdani && any_rule_fires(spec_, x)) {
        const std::vector<double> aggregate = engine_.aggregate(x);
        if (std::all_of(aggregate.begin(), aggregate.end(), [](double a) { return a == 0.0; })) {
          // Both defuzzify the empty aggregate as fuzzylite does (NaN for centroid and bisector).
          ++result.empty_aggregate;
          const double ours = engine_.evaluate(x), theirs = fuzzylite_.evaluate(x);
          EXPECT_TRUE(ours == theirs || (ours != ours && theirs != theirs)) << ours << " vs " << theirs;
          continue;
        }
      }
      for (size_t i = 0; i < n; ++i)
        if (x[i] != clamped(spec_.inputs[i], x[i])) {
          ++result.outside_range;
          break;
        }
      const double ours = engine_.evaluate(x), theirs = fuzzylite_.evaluate(x);
      const double difference = std::abs(ours - theirs);
      if (!(difference <= result.max_difference)) {  // NaN counts as the worst
        result.max_difference = difference;
        result.worst.assign(x, x + n);
      }
      result.output_min = std::min(result.output_min, ours);
      result.output_max = std::max(result.output_max, ours);
      ++result.compared;
    }
    return result;
  }

  const std::vector<std::vector<double>>& edges() const { return edges_; }

 private:
  const Spec& spec_;
  Engine engine_;
  oracle::FuzzyliteController fuzzylite_;
  bool skip_;
  std::vector<std::vector<double>> edges_;
};

// Uniform over each range widened by 10% on both sides, so some inputs are clamped.
std::vector<double> random_points(const Spec& spec, int count) {
  Uniform uniform(kSeed);
  std::vector<double> points;
  for (int k = 0; k < count; ++k)
    for (const InputVariable& input : spec.inputs) {
      const double widen = 0.1 * (input.max - input.min);
      points.push_back(uniform(input.min - widen, input.max + widen));
    }
  return points;
}

// The cartesian product, over the inputs, of: a uniform grid fine enough for kMinPoints in all,
// every breakpoint exactly, 2e-5 to either side of it (just outside the skipped band) and two
// values outside the range.
std::vector<double> grid_points(const Spec& spec, const std::vector<std::vector<double>>& edges,
                                const std::vector<double>& extra_offsets) {
  const size_t n = spec.inputs.size();
  const int per_input = static_cast<int>(std::ceil(std::pow(1.2 * kMinPoints, 1.0 / static_cast<double>(n))));
  std::vector<std::vector<double>> axes(n);
  for (size_t i = 0; i < n; ++i) {
    const InputVariable& input = spec.inputs[i];
    const double width = input.max - input.min;
    for (int k = 0; k < per_input; ++k) axes[i].push_back(input.min + width * k / (per_input - 1));
    for (double edge : edges[i]) {
      axes[i].push_back(edge);
      for (double offset : extra_offsets) {
        axes[i].push_back(edge - offset);
        axes[i].push_back(edge + offset);
      }
    }
    axes[i].push_back(input.min - 0.25 * width);
    axes[i].push_back(input.max + 0.25 * width);
  }
  std::vector<double> points;
  std::vector<size_t> pick(n, 0);
  for (;;) {
    for (size_t i = 0; i < n; ++i) points.push_back(axes[i][pick[i]]);
    size_t i = n;
    while (i > 0 && ++pick[i - 1] == axes[i - 1].size()) pick[--i] = 0;
    if (i == 0) break;
  }
  return points;
}

// How far apart the outputs must be for the points to span the surface: the spread of the
// constants; for linear and Mamdani outputs a quarter of the output's range.
double constant_spread(const Spec& spec) {
  const OutputVariable& output = spec.outputs[0];
  if (!output.is_constant_sugeno()) return 0.5 * (output.max - output.min);
  double lo = output.terms.front().value, hi = lo;
  for (const OutputTerm& term : output.terms) {
    lo = std::min(lo, term.value);
    hi = std::max(hi, term.value);
  }
  return hi - lo;
}

class OracleTest : public ::testing::TestWithParam<OracleCase> {
 protected:
  Spec spec_ = adjusted(load_spec(source_path(GetParam().spec)), GetParam().adjust);

  static Spec adjusted(Spec spec, void (*adjust)(Spec&)) {
    if (adjust) adjust(spec);
    return spec;
  }

  void record(const std::string& prefix, const Comparison& c) {
    RecordProperty(prefix + "_points_compared", std::to_string(c.compared));
    RecordProperty(prefix + "_points_outside_range", std::to_string(c.outside_range));
    RecordProperty(prefix + "_skipped_near_breakpoint", std::to_string(c.near_breakpoint));
    RecordProperty(prefix + "_skipped_weak_rule", std::to_string(c.weak_rule));
    RecordProperty(prefix + "_skipped_empty_aggregate", std::to_string(c.empty_aggregate));
    RecordProperty(prefix + "_max_abs_difference", scientific(c.max_difference));
  }

  void expect_agreement(const std::string& prefix, const Comparison& c) {
    record(prefix, c);
    EXPECT_GE(c.compared, kMinPoints) << prefix;
    EXPECT_LE(c.max_difference, kTolerance) << prefix << ": worst at " << c.worst_point();
    // The points must span the control surface, not sit on one plateau or on the default.
    EXPECT_GE(c.output_max - c.output_min, 0.5 * constant_spread(spec_)) << prefix;
  }
};

TEST_P(OracleTest, AgreesWithFuzzyliteAwayFromItsTolerance) {
  if (GetParam().exact_only) GTEST_SKIP() << "compared without fuzzylite's tolerance only (see OracleCase)";
  OracleComparer comparer(spec_, /*skip_tolerance_zones=*/true);
  const Comparison random = comparer.compare(random_points(spec_, kRandomCandidates));
  const Comparison grid = comparer.compare(grid_points(spec_, comparer.edges(), {2e-5}));
  expect_agreement("random", random);
  expect_agreement("grid", grid);
  EXPECT_GT(grid.outside_range, 0);
  EXPECT_GT(random.outside_range, 0);
}

TEST_P(OracleTest, AgreesWithFuzzyliteEverywhereWithoutItsTolerance) {
  const ScopedMachEps exact(0.0);
  OracleComparer comparer(spec_, /*skip_tolerance_zones=*/false);
  const Comparison random = comparer.compare(random_points(spec_, kRandomCandidates));
  // Now the points inside the band that the default-tolerance test skips count too.
  const Comparison grid = comparer.compare(grid_points(spec_, comparer.edges(), {1e-300, 1e-12, 5e-7, 2e-6}));
  expect_agreement("random_exact", random);
  expect_agreement("grid_exact", grid);
}

TEST_P(OracleTest, CheckCommandFindsNoErrors) {
  const std::string log = ::testing::TempDir() + "oracle_check_" + GetParam().name + ".txt";
  const std::string command = std::string("'") + FLCGEN_BINARY + "' check '" + source_path(GetParam().spec) + "' > '" +
                              log + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ostringstream text;
  text << std::ifstream(log).rdbuf();
  const std::string output = text.str();
  ASSERT_TRUE(WIFEXITED(status)) << command;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_NE(output.find(": 0 errors"), std::string::npos) << output;
}

std::string case_name(const ::testing::TestParamInfo<OracleCase>& param_info) { return param_info.param.name; }
INSTANTIATE_TEST_SUITE_P(Specs, OracleTest, ::testing::ValuesIn(kCases), case_name);

// Why the default-tolerance comparison skips what it skips: at these points fuzzylite is off by
// far more than kTolerance, by design.
TEST(FuzzyliteTolerance, SnapsOntoANearbyBreakpoint) {
  const Spec spec = load_spec(source_path("specs/examples/shoulders_rule_list.yaml"));
  const Engine engine(spec);
  oracle::FuzzyliteController fuzzylite(spec);
  // 5e-7 left of where ZE's flat top starts (-0.05): fuzzylite takes ZE as 1, flcgen as 1 - 2e-6,
  // and NS (0.17, at SLOW -> PS) is active too, so the weighted average moves by ~2e-7.
  const double x[2] = {-0.05 - 5e-7, 0.1};
  EXPECT_GT(std::abs(engine.evaluate(x) - fuzzylite.evaluate(x)), 1e-7);
  const ScopedMachEps exact(0.0);
  EXPECT_LE(std::abs(engine.evaluate(x) - fuzzylite.evaluate(x)), kTolerance);
}

TEST(FuzzyliteTolerance, DropsRulesFiringBelowMachEps) {
  const Spec spec = load_spec(source_path("specs/nguyen_vu_2021.yaml"));
  const Engine engine(spec);
  oracle::FuzzyliteController fuzzylite(spec);
  // Heading error 5e-4 of the way from Z to SR, velocity 5e-4 of the way from M to F (both far
  // from a breakpoint at fuzzylite's scale): the rule (SR, F) -> L fires with strength 2.5e-7,
  // which fuzzylite ignores, and L (-1.75) is far from the output (~0).
  const double x[2] = {0.25 * 5e-4, 0.6 + 0.3 * 5e-4};
  const std::vector<double> strengths = firing_strengths(spec, x);
  const double weakest = *std::min_element(strengths.begin(), strengths.end(), [](double a, double b) {
    return (a > 0.0 ? a : 2.0) < (b > 0.0 ? b : 2.0);
  });
  EXPECT_GT(weakest, 0.0);
  EXPECT_LT(weakest, 1e-6);
  EXPECT_GT(std::abs(engine.evaluate(x) - fuzzylite.evaluate(x)), 1e-7);
  const ScopedMachEps exact(0.0);
  EXPECT_LE(std::abs(engine.evaluate(x) - fuzzylite.evaluate(x)), kTolerance);
}

// The bridge's term mapping, shape by shape, against flcgen::membership (exact comparisons).
struct TermRow {
  Shape shape;
  std::array<double, 4> points;
};

TEST(FuzzyliteBridge, TermsHaveFlcgensMembership) {
  const ScopedMachEps exact(0.0);
  const TermRow rows[] = {
      {Shape::kTriangle, {0.2, 0.5, 0.9, 0}},    {Shape::kTriangle, {0.2, 0.2, 0.9, 0}},
      {Shape::kTriangle, {0.2, 0.9, 0.9, 0}},    {Shape::kTrapezoid, {0.1, 0.3, 0.6, 0.8}},
      {Shape::kTrapezoid, {0.0, 0.0, 0.6, 0.8}}, {Shape::kTrapezoid, {0.1, 0.4, 1.0, 1.0}},
      {Shape::kTrapezoid, {0.1, 0.4, 0.4, 0.8}}, {Shape::kLeftShoulder, {0.3, 0.7, 0, 0}},
      {Shape::kLeftShoulder, {0.5, 0.5, 0, 0}},  {Shape::kLeftShoulder, {0.0, 0.0, 0, 0}},
      {Shape::kRightShoulder, {0.3, 0.7, 0, 0}}, {Shape::kRightShoulder, {0.5, 0.5, 0, 0}},
      {Shape::kRightShoulder, {1.0, 1.0, 0, 0}},
  };
  const double input_min = 0.0, input_max = 1.0;
  for (const TermRow& row : rows) {
    Term term;
    term.name = "T";
    term.shape = row.shape;
    term.points = row.points;
    const std::unique_ptr<fl::Term> theirs = oracle::make_fuzzylite_term(term, input_min, input_max);
    std::vector<double> xs;
    for (int k = 0; k <= 100; ++k) xs.push_back(k / 100.0);
    for (int k = 0; k < term.point_count(); ++k)
      for (double x : {std::nextafter(row.points[k], -1.0), row.points[k], std::nextafter(row.points[k], 2.0)})
        if (x >= input_min && x <= input_max) xs.push_back(x);
    for (double x : xs)
      EXPECT_EQ(theirs->membership(x), membership(term, x))
          << shape_name(row.shape) << " (" << row.points[0] << ", " << row.points[1] << ", " << row.points[2]
          << ", " << row.points[3] << ") at x = " << x << " as " << theirs->toString();
  }
}

TEST(FuzzyliteBridge, SmoothTermsHaveFlcgensMembership) {
  const ScopedMachEps exact(0.0);
  const TermRow rows[] = {
      {Shape::kGaussian, {0.4, 0.15, 0, 0}},           {Shape::kGaussian2, {0.3, 0.1, 0.6, 0.2}},
      {Shape::kGaussian2, {0.6, 0.1, 0.3, 0.2}},       {Shape::kBell, {0.5, 0.2, 2.5, 0}},
      {Shape::kBell, {0.5, -0.2, 1.0, 0}},             {Shape::kSigmoid, {0.5, 12.0, 0, 0}},
      {Shape::kSigmoid, {0.5, -7.0, 0, 0}},            {Shape::kSigmoidDifference, {0.3, 10.0, 10.0, 0.7}},
      {Shape::kSigmoidDifference, {0.7, 10.0, 10.0, 0.3}}, {Shape::kSigmoidProduct, {0.3, 10.0, -10.0, 0.7}},
      {Shape::kZShape, {0.2, 0.8, 0, 0}},              {Shape::kSShape, {0.2, 0.8, 0, 0}},
      {Shape::kPiShape, {0.1, 0.4, 0.5, 0.9}},         {Shape::kPiShape, {0.1, 0.4, 0.4, 0.9}},
  };
  for (const TermRow& row : rows) {
    Term term;
    term.name = "T";
    term.shape = row.shape;
    term.points = row.points;
    const std::unique_ptr<fl::Term> theirs = oracle::make_fuzzylite_term(term, 0.0, 1.0);
    for (int k = 0; k <= 1000; ++k) {
      const double x = k / 1000.0;
      EXPECT_NEAR(theirs->membership(x), membership(term, x), 1e-15)
          << shape_name(row.shape) << " at x = " << x << " as " << theirs->toString();
    }
  }
}

TEST(FuzzyliteBridge, WritesRulesWithoutTheUntestedInputs) {
  const Spec spec = load_spec(source_path("specs/examples/shoulders_rule_list.yaml"));
  ASSERT_EQ(spec.rules.size(), 7u);
  EXPECT_EQ(oracle::fuzzylite_rule_text(spec, spec.rules[0]), "if heading_error is NB then omega is PB");
  EXPECT_EQ(oracle::fuzzylite_rule_text(spec, spec.rules[1]),
            "if heading_error is NS and velocity is SLOW then omega is PS");
  oracle::FuzzyliteController fuzzylite(spec);
  ASSERT_EQ(fuzzylite.engine().numberOfRuleBlocks(), 1u);
  EXPECT_EQ(fuzzylite.engine().getRuleBlock(0)->numberOfRules(), 7u);
  EXPECT_EQ(fuzzylite.engine().getRuleBlock(0)->getConjunction()->className(), "AlgebraicProduct");
  const Spec min_spec = load_spec(source_path("specs/examples/min_and_trapezoids.yaml"));
  oracle::FuzzyliteController min_fuzzylite(min_spec);
  EXPECT_EQ(min_fuzzylite.engine().getRuleBlock(0)->getConjunction()->className(), "Minimum");
  EXPECT_EQ(min_fuzzylite.engine().getRuleBlock(0)->numberOfRules(), 15u);
}

TEST(FuzzyliteBridge, RejectsNamesFuzzyliteReadsAsKeywords) {
  Spec spec = load_spec(source_path("specs/examples/one_input_heading.yaml"));
  spec.inputs[0].terms[2].name = "very";  // a hedge
  EXPECT_THROW(oracle::FuzzyliteController{spec}, std::invalid_argument);
}

// Where no rule fires, both fall back to the output's default.
TEST(FuzzyliteBridge, BothUseTheDefaultWhereNoRuleFires) {
  Spec spec = load_spec(source_path("specs/examples/shoulders_rule_list.yaml"));
  const int zero = spec.inputs[0].term_index("ZE");
  ASSERT_GE(zero, 0);
  spec.rules.erase(std::remove_if(spec.rules.begin(), spec.rules.end(),
                                  [&](const Rule& rule) { return flat_antecedent(rule, 2)->terms[0] == zero; }),
                   spec.rules.end());
  spec.outputs[0].default_value = 0.75;
  validate_spec(spec);
  const Engine engine(spec);
  oracle::FuzzyliteController fuzzylite(spec);
  const double gap[2] = {0.0, 0.5};  // only ZE is active at a heading error of 0
  EXPECT_FALSE(engine.fires(gap, 0));
  EXPECT_EQ(engine.evaluate(gap), 0.75);
  EXPECT_EQ(fuzzylite.evaluate(gap), 0.75);
  const double covered[2] = {-0.15, 0.5};  // NS still fires here
  EXPECT_TRUE(engine.fires(covered, 0));
  EXPECT_NEAR(engine.evaluate(covered), fuzzylite.evaluate(covered), kTolerance);
  EXPECT_NE(engine.evaluate(covered), 0.75);
}

// Every operator fuzzylite has, against fuzzylite built through its API (oracle/fuzzylite_bridge):
// each T-norm as AND and implication, each S-norm as OR and aggregation, each hedge in an
// antecedent and a conclusion, each activation method, rule weights, several outputs (one Sugeno,
// one Mamdani, one Tsukamoto), a chained rule and lock_previous, at fuzzylite's own tolerance
// (1e-6, the spec's tolerance too) on a grid evaluated in order.
const char* const kOperatorsSpec = R"(flcgen: 1
name: operators
tolerance: 0.000001
inputs:
  - name: a
    range: [0, 1]
    terms:
      - {name: LO, shape: triangle, points: [0, 0, 0.6]}
      - {name: MID, shape: gaussian, mean: 0.5, sigma: 0.2}
      - {name: HI, shape: discrete, xy: [[0.3, 0], [0.8, 1], [1, 0.7]]}
  - name: b
    range: [-1, 1]
    terms:
      - {name: NEG, shape: z_shape, start: -1, end: 0.2}
      - {name: POS, shape: concave, inflection: 0.9, end: 0.2}
      - {name: ANY, shape: cosine, center: 0, width: 1.6}
outputs:
  - name: y
    type: sugeno
    range: [-2, 2]
    default: 0
    terms:
      - {name: DOWN, constant: -1}
      - {name: TILT, coefficients: {a: 1.5, b: -0.5}, constant: 0.25}
      - {name: CURVE, formula: "a * a - b"}
  - name: z
    type: mamdani
    range: [0, 1]
    default: nan
    lock_previous: true
    resolution: 60
    terms:
      - {name: SMALL, shape: triangle, points: [0, 0.2, 0.5], height: 0.8}
      - {name: LARGE, shape: bell, center: 0.75, width: 0.2, slope: 2}
  - name: t
    type: tsukamoto
    range: [0, 1]
    default: 0.5
    terms:
      - {name: RISE, shape: right_shoulder, points: [0.1, 0.9]}
      - {name: SIG, shape: sigmoid, inflection: 0.5, slope: -12}
      - {name: S, shape: s_shape, start: 0.2, end: 0.8}
inference:
  and: AND_NORM
  or: OR_NORM
  implication: IMPLICATION
  aggregation: AGGREGATION
  activation: ACTIVATION
rules:
  list:
    - {if: {a: LO, b: very NEG}, then: {y: DOWN, z: SMALL, t: SIG}}
    - {if_any: {a: somewhat MID, b: POS}, then: {y: TILT, z: extremely LARGE, t: RISE}, weight: 0.7}
    - {when: "(a is HI or b is not ANY) and a is seldom MID", then: {y: CURVE, t: S}}
    - {if: {a: HI}, then: {z: LARGE, t: RISE}, weight: 0.4}
    - {if: {z: LARGE}, then: {y: not DOWN}}
    - {if: {b: any}, then: {t: SIG}, weight: 0.05}
)";

TEST(FuzzyliteBridge, EveryNormHedgeAndActivationAgrees) {
  struct Variant {
    const char *and_norm, *or_norm, *implication, *aggregation, *activation;
  };
  // Each norm appears in each role at least once; the activations run with a few operators.
  const Variant variants[] = {
      {"min", "max", "min", "max", "general"},
      {"product", "probabilistic", "product", "sum", "general"},
      {"bounded_difference", "bounded_sum", "bounded_difference", "bounded_sum", "general"},
      {"drastic_product", "drastic_sum", "drastic_product", "drastic_sum", "general"},
      {"einstein_product", "einstein_sum", "einstein_product", "einstein_sum", "general"},
      {"hamacher_product", "hamacher_sum", "hamacher_product", "hamacher_sum", "general"},
      {"nilpotent_minimum", "nilpotent_maximum", "nilpotent_minimum", "nilpotent_maximum", "general"},
      {"min", "normalized_sum", "min", "normalized_sum", "general"},
      {"product", "max", "min", "max", "proportional"},
      {"min", "max", "product", "max", "{method: first, rules: 2, threshold: 0.1}"},
      {"min", "max", "product", "max", "{method: last, rules: 3, threshold: 0.05}"},
      {"min", "probabilistic", "min", "max", "{method: highest, rules: 2}"},
      {"product", "max", "min", "sum", "{method: lowest, rules: 3}"},
      {"min", "max", "min", "max", "{method: threshold, comparison: '>=', value: 0.3}"},
      {"min", "max", "min", "max", "{method: threshold, comparison: '<', value: 0.6}"},
  };
  const test_support::TempDir dir;
  int compared = 0;
  for (const Variant& v : variants) {
    std::string text = kOperatorsSpec;
    for (const auto& [key, value] : {std::pair{"AND_NORM", v.and_norm}, {"OR_NORM", v.or_norm},
                                     {"IMPLICATION", v.implication}, {"AGGREGATION", v.aggregation},
                                     {"ACTIVATION", v.activation}})
      text = test_support::replace_once(text, key, value);
    SCOPED_TRACE(std::string(v.and_norm) + " / " + v.or_norm + " / " + v.implication + " / " + v.aggregation + " / " +
                 v.activation);
    const Spec spec = load_spec(dir.write("operators.yaml", text));
    const Engine ours(spec);
    oracle::FuzzyliteController theirs(spec);
    EngineState state = ours.initial_state();
    std::vector<double> mine(3), fl(3);
    for (int i = 0; i <= 24; ++i)
      for (int j = 0; j <= 24; ++j) {
        const double x[2] = {i / 24.0, -1.0 + j / 12.0};
        ours.evaluate(x, mine.data(), &state);
        theirs.evaluate(x, fl.data());
        for (size_t o = 0; o < 3; ++o) {
          if (mine[o] != mine[o] || fl[o] != fl[o]) {
            EXPECT_TRUE(mine[o] != mine[o] && fl[o] != fl[o]) << spec.outputs[o].name << " at " << x[0] << ", " << x[1];
            continue;
          }
          EXPECT_NEAR(mine[o], fl[o], kTolerance) << spec.outputs[o].name << " at " << x[0] << ", " << x[1];
          ++compared;
        }
      }
  }
  EXPECT_GT(compared, 25000);
}

// The simulator's shortcut for the heading-error wrap, against its oracle std::remainder: the
// same bits (sign of zero included) for every angle, near the branch limits above all.
TEST(SimulatorWrapAngle, IsStdRemainderBitForBit) {
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
  std::vector<double> angles = {0.0, -0.0, std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::denorm_min(), 1e300};
  for (double limit : {0.5 * kTwoPi, kTwoPi, 1.25 * kTwoPi, 1.5 * kTwoPi, 2.0 * kTwoPi})
    for (double sign : {1.0, -1.0}) {
      double x = sign * limit;
      for (int k = 0; k < 4; ++k) x = std::nextafter(x, 0.0);
      for (int k = 0; k < 9; ++k, x = std::nextafter(x, sign * 100.0)) angles.push_back(x);
    }
  Uniform uniform(kSeed);
  for (int k = 0; k < 200'000; ++k) angles.push_back(uniform(-3.0 * kTwoPi, 3.0 * kTwoPi));
  long mismatches = 0;
  for (double angle : angles) {
    const double expected = std::remainder(angle, kTwoPi), got = detail::wrap_angle_fast(angle);
    const bool same = std::bit_cast<std::uint64_t>(expected) == std::bit_cast<std::uint64_t>(got) ||
                      (expected != expected && got != got);
    if (!same && mismatches++ < 5) ADD_FAILURE() << "wrap of " << angle << ": " << got << ", expected " << expected;
  }
  RecordProperty("angles_checked", std::to_string(angles.size()));
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(detail::wrap_angle_fast(-kTwoPi)), std::bit_cast<std::uint64_t>(-0.0));
}

}  // namespace
}  // namespace flcgen
