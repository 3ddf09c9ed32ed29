// The tuner's parameterisation: the spec as written is the starting vector, and every vector,
// inside the bounds or clamped into them, decodes to a controller that passes the same checks
// as a hand-written spec (validate_spec, and lint_spec without errors: the domain stays covered).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lint/rule_lint.hpp"
#include "optimizer/parameter_coding.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;

constexpr double kPi = std::numbers::pi;
// Each decoded breakpoint is rounded to 1e-6, so a gap may lose up to one resolution step.
constexpr double kRounding = kTunedValueResolution;

const Spec& paper_spec() {
  static const Spec spec = load_spec(test_support::paper_spec_path());
  return spec;
}

std::vector<double> distinct_breakpoints(const InputVariable& input) {
  std::set<double> points;
  for (const Term& term : input.terms) points.insert(term.points.begin(), term.points.begin() + term.point_count());
  return {points.begin(), points.end()};
}

std::vector<double> constants_in_order(const Spec& spec) {
  std::vector<double> values;
  for (const OutputTerm& term : spec.outputs[0].terms) values.push_back(term.value);
  return values;
}

TEST(ParameterCoding, PaperSpecParametersAndTheirStartingValues) {
  const ParameterCoding coding(paper_spec());
  std::vector<std::string> names;
  for (const ParameterInfo& p : coding.parameters()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"heading_error.gap[1]", "heading_error.gap[2]", "heading_error.gap[3]",
                                             "velocity.gap[1]", "velocity.gap[2]", "velocity.gap[3]", "omega.gap[1]",
                                             "omega.gap[2]", "omega.gap[3]", "omega.scale", "lookahead_distance_m",
                                             "lookahead_time_s", "lookahead_time_slope_s_per_mps"}));

  // theta_k = log(slack_k / slack_0), slack = gap - min_gap * range width. Heading error codes
  // its upper half 0, 0.25, 0.6, 1.2, pi with min gap 0.02 * 2 pi.
  const double he_gap = 0.02 * 2.0 * kPi;
  const double he_slack0 = 0.25 - he_gap;
  const std::vector<double> expected_initial = {
      std::log((0.35 - he_gap) / he_slack0), std::log((0.6 - he_gap) / he_slack0),
      std::log((kPi - 1.2 - he_gap) / he_slack0),
      // velocity 0, 0.3, 0.6, 0.9, 1.2 with min gap 0.02 * 1.5: equal gaps
      0.0, 0.0, 0.0,
      // omega 0, 0.5, 1.75, 3, 5 with min gap 0.02 * 10
      std::log((1.25 - 0.2) / 0.3), std::log((1.25 - 0.2) / 0.3), std::log((2.0 - 0.2) / 0.3),
      1.0, 0.0, 0.5, 0.0};
  const std::vector<double> x0 = coding.initial();
  ASSERT_EQ(x0.size(), expected_initial.size());
  for (size_t k = 0; k < x0.size(); ++k) EXPECT_NEAR(x0[k], expected_initial[k], 1e-12) << names[k];

  // Gap bounds are +-log(gap_ratio), widened to include the spec's own gaps (heading_error.gap[3]
  // starts at log(1.8166 / 0.1243) = 2.68 > log 8).
  const double log8 = std::log(8.0);
  for (size_t k = 0; k < 9; ++k) {
    EXPECT_EQ(coding.parameters()[k].lower, std::min(-log8, expected_initial[k])) << names[k];
    EXPECT_EQ(coding.parameters()[k].upper, std::max(log8, expected_initial[k])) << names[k];
  }
  EXPECT_GT(coding.parameters()[2].upper, log8);
  EXPECT_EQ(coding.lower_bounds()[9], 0.5);
  EXPECT_EQ(coding.upper_bounds()[9], 1.0);
  EXPECT_EQ(coding.lower_bounds(), (std::vector<double>{coding.parameters()[0].lower, coding.parameters()[1].lower,
                                                        coding.parameters()[2].lower, -log8, -log8, -log8,
                                                        coding.parameters()[6].lower, coding.parameters()[7].lower,
                                                        coding.parameters()[8].lower, 0.5, 0.0, 0.05, 0.0}));
  EXPECT_EQ(coding.upper_bounds()[10], 0.5);
  EXPECT_EQ(coding.upper_bounds()[11], 1.5);
  EXPECT_EQ(coding.upper_bounds()[12], 1.0);
}

TEST(ParameterCoding, DecodingTheStartingVectorGivesTheSpecBack) {
  const Spec& spec = paper_spec();
  const ParameterCoding coding(spec);
  const Spec decoded = coding.decode(coding.initial());
  ASSERT_EQ(decoded.inputs.size(), spec.inputs.size());
  for (size_t i = 0; i < spec.inputs.size(); ++i)
    for (size_t t = 0; t < spec.inputs[i].terms.size(); ++t)
      for (int k = 0; k < spec.inputs[i].terms[t].point_count(); ++k)
        EXPECT_EQ(decoded.inputs[i].terms[t].points[k], spec.inputs[i].terms[t].points[k])
            << spec.inputs[i].name << " term " << spec.inputs[i].terms[t].name << " point " << k;
  EXPECT_EQ(constants_in_order(decoded), constants_in_order(spec));
  EXPECT_EQ(decoded.guidance.lookahead_distance_m, 0.0);
  EXPECT_EQ(decoded.guidance.lookahead_time_s, 0.5);
  EXPECT_EQ(decoded.guidance.lookahead_time_slope_s_per_mps, 0.0);
  EXPECT_EQ(distinct_breakpoints(decoded.inputs[0]),
            (std::vector<double>{-kPi, -1.2, -0.6, -0.25, 0.0, 0.25, 0.6, 1.2, kPi}));
  EXPECT_EQ(distinct_breakpoints(decoded.inputs[1]), (std::vector<double>{0.0, 0.3, 0.6, 0.9, 1.2}));
}

// An even count of symmetric breakpoints (no breakpoint at the centre), explicit terms with a
// trapezoid and shared points, and an even count of symmetric constants with a wide scale range.
constexpr const char* kSmallSpec = R"(flcgen: 1
name: small
inputs:
  - name: e
    role: heading_error
    range: [-1.0, 1.0]
    terms:
      partition: {names: [N, NZ, PZ, P], peaks: [-1.0, -0.3, 0.3, 1.0]}
  - name: d
    role: velocity
    range: [0.0, 2.0]
    terms:
      - {name: LO, shape: left_shoulder, points: [0.2, 0.6]}
      - {name: MID, shape: trapezoid, points: [0.2, 0.6, 1.0, 1.5]}
      - {name: HI, shape: right_shoulder, points: [1.0, 1.5]}
output:
  name: u
  range: [-2.0, 2.0]
  terms: {NB: -2.0, NS: -0.5, PS: 0.5, PB: 2.0}
rules:
  matrix:
    rows: e
    columns: d
    column_terms: [LO, MID, HI]
    table:
      N: [PB, PB, PB]
      NZ: [PS, PS, PS]
      PZ: [NS, NS, NS]
      P: [NB, NB, NB]
robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30.0}
guidance: {lookahead_time_s: 0.5}
tuning:
  breakpoints:
    e: {symmetric: true}
    d: {}
  output: {symmetric: true, scale: [0.25, 1.0]}
  lookahead_time_s: [0.1, 1.0]
  min_gap: 0.05
)";

struct SetRule {
  bool symmetric;
  double center;
  double min_gap;  // absolute
};

// Empty when the decoded set keeps the original's count, ends, order, gaps and mirror symmetry.
std::string check_ordered_set(const std::vector<double>& original, const std::vector<double>& decoded,
                              const SetRule& rule, double scale) {
  std::ostringstream why;
  if (decoded.size() != original.size()) {
    why << "count " << decoded.size() << " instead of " << original.size() << " (breakpoints merged)";
    return why.str();
  }
  // Unscaled ends stay bit for bit; scaled ones are rounded to the resolution.
  const double low = scale == 1.0 ? original.front() : rule.center + scale * (original.front() - rule.center);
  const double high = scale == 1.0 ? original.back() : rule.center + scale * (original.back() - rule.center);
  if (scale == 1.0 ? decoded.front() != low || decoded.back() != high
                   : std::abs(decoded.front() - low) > kRounding || std::abs(decoded.back() - high) > kRounding) {
    why << "ends moved: " << decoded.front() << ", " << decoded.back();
    return why.str();
  }
  const double min_gap = scale * rule.min_gap - 2.0 * kRounding;
  for (size_t k = 1; k < decoded.size(); ++k)
    if (!(decoded[k] - decoded[k - 1] >= min_gap)) {
      why << "gap " << k << " is " << decoded[k] - decoded[k - 1] << " < " << min_gap;
      return why.str();
    }
  if (rule.symmetric)
    for (size_t k = 0; k < decoded.size(); ++k)
      if (decoded[k] - rule.center != -(decoded[decoded.size() - 1 - k] - rule.center)) {
        why << "not mirror-symmetric: " << decoded[k] << " vs " << decoded[decoded.size() - 1 - k];
        return why.str();
      }
  return "";
}

// Empty when the decoded spec passes every check the property promises.
std::string check_decoded(const Spec& original, const ParameterCoding& coding, const std::vector<double>& raw,
                          const Spec& decoded) {
  try {
    validate_spec(decoded);
  } catch (const SpecError& e) {
    return std::string("validate_spec: ") + e.what();
  }
  for (const LintFinding& finding : lint_spec(decoded))
    if (finding.severity == LintFinding::Severity::kError) return "lint: " + finding.str();

  const TuningSection& tuning = *original.tuning;
  std::vector<double> x(raw.size());
  for (size_t k = 0; k < raw.size(); ++k)
    x[k] = std::clamp(raw[k], coding.parameters()[k].lower, coding.parameters()[k].upper);

  for (const FreeBreakpoints& free : tuning.breakpoints) {
    const int i = original.input_with_name(free.input);
    const InputVariable& before = original.inputs[static_cast<size_t>(i)];
    const InputVariable& after = decoded.inputs[static_cast<size_t>(i)];
    const std::vector<double> original_set = distinct_breakpoints(before), decoded_set = distinct_breakpoints(after);
    const std::string why = check_ordered_set(
        original_set, decoded_set, {free.symmetric, 0.5 * (before.min + before.max), tuning.min_gap * (before.max - before.min)},
        1.0);
    if (!why.empty()) return before.name + ": " + why;
    // Every point keeps its rank, so the terms overlap as before.
    for (size_t t = 0; t < before.terms.size(); ++t)
      for (int k = 0; k < before.terms[t].point_count(); ++k) {
        const auto rank = [](const std::vector<double>& set, double v) {
          return std::find(set.begin(), set.end(), v) - set.begin();
        };
        if (rank(original_set, before.terms[t].points[k]) != rank(decoded_set, after.terms[t].points[k]))
          return before.name + " term " + before.terms[t].name + ": point " + std::to_string(k) + " changed rank";
      }
  }

  if (tuning.output) {
    double scale = 1.0;
    for (size_t k = 0; k < coding.size(); ++k)
      if (coding.parameters()[k].name == original.outputs[0].name + ".scale") scale = x[k];
    std::vector<double> original_set = constants_in_order(original), decoded_set = constants_in_order(decoded);
    // validate_spec checks the inputs' terms only; the range of the constants is checked here.
    for (double value : decoded_set)
      if (!(value >= original.outputs[0].min && value <= original.outputs[0].max))
        return original.outputs[0].name + ": constant " + std::to_string(value) + " outside the output range";
    // The constants keep the order they had, term by term.
    std::vector<size_t> order(original_set.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return original_set[a] < original_set[b]; });
    std::vector<double> sorted_before, sorted_after;
    for (size_t k : order) {
      sorted_before.push_back(original_set[k]);
      sorted_after.push_back(decoded_set[k]);
    }
    const double center = 0.5 * (original.outputs[0].min + original.outputs[0].max);
    const std::string why =
        check_ordered_set(sorted_before, sorted_after,
                          {tuning.output->symmetric, center, tuning.min_gap * (original.outputs[0].max - original.outputs[0].min)},
                          scale);
    if (!why.empty()) return original.outputs[0].name + ": " + why;
    const double outermost = std::max(std::abs(sorted_after.front() - center), std::abs(sorted_after.back() - center));
    const double original_outermost =
        std::max(std::abs(sorted_before.front() - center), std::abs(sorted_before.back() - center));
    if (outermost > tuning.output->max_scale * original_outermost + kRounding ||
        outermost < tuning.output->min_scale * original_outermost - kRounding)
      return original.outputs[0].name + ": outermost constant " + std::to_string(outermost) + " outside the scale range";
  }

  for (const auto& [key, bounds] : tuning.guidance)
    for (const GuidanceField& field : kGuidanceFields) {
      if (key != field.key) continue;
      const double value = decoded.guidance.*field.member;
      size_t k = 0;
      while (coding.parameters()[k].name != key) ++k;
      if (value < bounds.min || value > bounds.max || std::abs(value - x[k]) > 0.5 * kRounding + 1e-15)
        return key + " = " + std::to_string(value) + " for parameter " + std::to_string(x[k]);
    }
  return "";
}

void expect_every_vector_decodes_to_a_valid_spec(const Spec& spec, unsigned seed) {
  const ParameterCoding coding(spec);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kVectors = 2000;
  int outside = 0;
  for (int n = 0; n < kVectors; ++n) {
    // One vector in four reaches up to half the box's width beyond it on each side.
    const bool beyond = n % 4 == 3;
    std::vector<double> x;
    for (const ParameterInfo& p : coding.parameters()) {
      const double width = p.upper - p.lower, margin = beyond ? 0.5 * width : 0.0;
      x.push_back(p.lower - margin + unit(random) * (width + 2.0 * margin));
    }
    const Spec decoded = coding.decode(x);
    const std::string why = check_decoded(spec, coding, x, decoded);
    ASSERT_EQ(why, "") << "vector " << n;
    if (beyond) {
      std::vector<double> clamped = x;
      bool any = false;
      for (size_t k = 0; k < x.size(); ++k) {
        clamped[k] = std::clamp(x[k], coding.parameters()[k].lower, coding.parameters()[k].upper);
        any = any || clamped[k] != x[k];
      }
      outside += any;
      // Clamping is the whole story: out-of-box vectors decode as their clamped image.
      const Spec image = coding.decode(clamped);
      for (size_t i = 0; i < decoded.inputs.size(); ++i)
        ASSERT_EQ(distinct_breakpoints(decoded.inputs[i]), distinct_breakpoints(image.inputs[i])) << "vector " << n;
      ASSERT_EQ(constants_in_order(decoded), constants_in_order(image)) << "vector " << n;
      ASSERT_EQ(decoded.guidance.lookahead_time_s, image.guidance.lookahead_time_s) << "vector " << n;
    }
  }
  EXPECT_GT(outside, kVectors / 8);  // the clamping branch was exercised
}

TEST(ParameterCoding, EveryVectorDecodesToAValidPaperController) {
  expect_every_vector_decodes_to_a_valid_spec(paper_spec(), 20210611);
}

TEST(ParameterCoding, EveryVectorDecodesToAValidSmallController) {
  TempDir dir;
  const Spec spec = load_spec(dir.write("small.yaml", kSmallSpec));
  const ParameterCoding coding(spec);
  // e: only gap[1] (0 -> 0.3 -> 1, halved first gap); d: 0.2, 0.6, 1.0, 1.5; u: 0 -> 0.5 -> 2.
  std::vector<std::string> names;
  for (const ParameterInfo& p : coding.parameters()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"e.gap[1]", "d.gap[1]", "d.gap[2]", "u.gap[1]", "u.scale",
                                             "lookahead_time_s"}));
  EXPECT_NEAR(coding.initial()[0], std::log((0.7 - 0.1) / (0.3 - 0.05)), 1e-12);
  EXPECT_NEAR(coding.initial()[3], std::log((1.5 - 0.2) / (0.5 - 0.1)), 1e-12);
  expect_every_vector_decodes_to_a_valid_spec(spec, 7);

  // The extremes of the box: the middle gap of e shrinks to (nearly) min_gap, never below.
  std::vector<double> x = coding.lower_bounds();
  x[0] = coding.upper_bounds()[0];
  const Spec squeezed = coding.decode(x);
  const std::vector<double> e = distinct_breakpoints(squeezed.inputs[0]);
  EXPECT_GE(e[2] - e[1], 0.1 - 2 * kRounding);
  EXPECT_EQ(e[1], -e[2]);
  // With the scale at its minimum the outermost constants sit at 0.25 x 2.
  EXPECT_EQ(constants_in_order(squeezed).front(), -0.5);
  EXPECT_EQ(constants_in_order(squeezed).back(), 0.5);
}

// The property above is only as good as its checker: it must reject each kind of damage.
TEST(ParameterCoding, TheCheckerRejectsDamagedControllers) {
  const Spec& spec = paper_spec();
  const ParameterCoding coding(spec);
  const std::vector<double> x = coding.initial();
  const Spec good = coding.decode(x);
  ASSERT_EQ(check_decoded(spec, coding, x, good), "");

  const auto damaged = [&](auto&& edit) {
    Spec copy = good;
    edit(copy);
    return check_decoded(spec, coding, x, copy);
  };
  // BR's peak moved alone (its neighbours' points with it): no longer the mirror of BL's.
  EXPECT_NE(damaged([](Spec& s) {
              for (Term& term : s.inputs[0].terms)
                for (int k = 0; k < term.point_count(); ++k)
                  if (term.points[k] == 1.2) term.points[k] = 1.25;
            }).find("not mirror-symmetric"),
            std::string::npos);
  // velocity's S peak pushed to within 0.01 of VS's (min gap 0.03).
  EXPECT_NE(damaged([](Spec& s) {
              for (Term& term : s.inputs[1].terms)
                for (int k = 0; k < term.point_count(); ++k)
                  if (term.points[k] == 0.3) term.points[k] = 0.01;
            }).find("velocity: gap 1 is"),
            std::string::npos);
  // An end moved.
  EXPECT_NE(damaged([](Spec& s) {
              for (Term& term : s.inputs[1].terms)
                for (int k = 0; k < term.point_count(); ++k)
                  if (term.points[k] == 1.2) term.points[k] = 1.3;
            }).find("ends moved"),
            std::string::npos);
  // Constants out of antisymmetry, and out of the output range (validate_spec).
  EXPECT_NE(damaged([](Spec& s) { s.outputs[0].terms[1].value = -2.9; }).find("omega: not mirror-symmetric"),
            std::string::npos);
  EXPECT_NE(damaged([](Spec& s) { s.outputs[0].terms[0].value = -4.9; }).find("omega: ends moved"), std::string::npos);
  EXPECT_NE(damaged([](Spec& s) { s.outputs[0].terms[0].value = -6.0; }).find("outside the output range"),
            std::string::npos);
  EXPECT_NE(damaged([](Spec& s) { s.guidance.lookahead_time_s = 0.51; }).find("lookahead_time_s"), std::string::npos);
}

struct CodingErrorRow {
  const char* what;
  const char* from;
  const char* to;
  std::string message;
  const char* located_at;  // the first line containing this marks the line the error names
  const char* token;       // and this the column
};

TEST(ParameterCoding, ImpossibleRequestsAreSpecErrors) {
  const std::string original = test_support::read_text(test_support::paper_spec_path());
  const std::vector<CodingErrorRow> rows = {
      {"min_gap too large for heading_error's 4 gaps in pi", "min_gap: 0.02", "min_gap: 0.2",
       "heading_error: tuning.min_gap 0.2 of the range (1.2566370614359172) leaves no room for 4 gaps in a span of "
       "3.141592653589793; lower min_gap",
       "heading_error: {symmetric: true}", "heading_error"},
      {"velocity is not symmetric about 0.75", "velocity: {}", "velocity: {symmetric: true}",
       "velocity: breakpoints are not symmetric about 0.75 (0 has no mirror image); drop 'symmetric' or fix the spec",
       "velocity: {symmetric: true}", "velocity"},
      {"an asymmetric constant", "VBR: 5.0}", "VBR: 4.5}",
       "omega: breakpoints are not symmetric about 0 (-5 has no mirror image); drop 'symmetric' or fix the spec",
       "  breakpoints:", "breakpoints"},
  };
  TempDir dir;
  for (const CodingErrorRow& row : rows) {
    SCOPED_TRACE(row.what);
    const std::string text = test_support::replace_once(original, row.from, row.to);
    const std::string path = dir.write("spec.yaml", text);
    const Spec spec = load_spec(path);  // the loader accepts it: only the coding can tell
    try {
      const ParameterCoding coding(spec);
      ADD_FAILURE() << "expected a SpecError";
    } catch (const SpecError& e) {
      EXPECT_EQ(e.message(), row.message);
      const auto [line, column] = test_support::locate(text, row.located_at, row.token);
      EXPECT_EQ(e.where().file, path);
      EXPECT_EQ(e.where().line, line) << e.what();
      EXPECT_EQ(e.where().column, column) << e.what();
    }
  }
}

TEST(ParameterCoding, SpecWithoutTuningSectionIsASpecError) {
  Spec spec = paper_spec();
  spec.tuning.reset();
  try {
    const ParameterCoding coding(spec);
    ADD_FAILURE() << "expected a SpecError";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.message(), "the spec has no 'tuning' section: nothing is free to tune");
    EXPECT_EQ(e.where().str(), test_support::paper_spec_path() + ":1:1");
  }
}

}  // namespace
}  // namespace flcgen
