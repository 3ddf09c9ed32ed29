// The float engine against numbers worked out by hand from the paper's Tables 1 and 2 and from
// the spec's breakpoints, plus the engine's contract: clamping, the default, NaN, min vs product,
// and the dense path agreeing with the general rule path.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Spec& paper_spec() {
  static const Spec spec = load_spec(test_support::paper_spec_path());
  return spec;
}

// Two inputs on [0, 1], each a two-term partition, so at (x, y) the degrees are LO = 1 - x,
// HI = x; rules LO LO -> 0, LO HI -> 1, HI LO -> 2, HI HI -> 4. `AND` and `RULES` are filled in.
constexpr const char* kSmallSpec = R"(flcgen: 1
name: small
inputs:
  - name: x
    role: heading_error
    range: [0.0, 1.0]
    terms:
      partition: {names: [LO, HI], peaks: [0.0, 1.0]}
  - name: y
    role: velocity
    range: [0.0, 1.0]
    terms:
      partition: {names: [LO, HI], peaks: [0.0, 1.0]}
output:
  name: u
  range: [0.0, 4.0]
  default: 0.25
  terms: {A: 0.0, B: 1.0, C: 2.0, D: 4.0}
inference:
  and: AND
rules:
RULES
robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30.0}
)";

constexpr const char* kSmallMatrix = R"(  matrix:
    rows: x
    columns: y
    column_terms: [LO, HI]
    table:
      LO: [A, B]
      HI: [C, D])";

// The same spec without the HI HI rule: a gap at the corner x = y = 1, and not a full grid, so
// the engine takes its general rule path.
constexpr const char* kSmallListWithGap = R"(  list:
    - if: {x: LO, y: LO}
      then: A
    - if: {x: LO, y: HI}
      then: B
    - if: {x: HI, y: LO}
      then: C)";

Spec load_small(const TempDir& dir, const std::string& and_operator, const std::string& rules) {
  const std::string text =
      test_support::replace_once(test_support::replace_once(kSmallSpec, "AND", and_operator), "RULES", rules);
  return load_spec(dir.write("small_" + and_operator + ".yaml", text));
}

// The paper spec with its rules block replaced (by the same rules written as a list, say).
std::string paper_with_rules(const std::string& rules_block) {
  const std::string text = test_support::read_text(test_support::paper_spec_path());
  const size_t begin = text.find("\nrules:\n"), end = text.find("\nconventions:");
  if (begin == std::string::npos || end == std::string::npos) throw std::runtime_error("paper spec layout changed");
  return text.substr(0, begin) + "\nrules:\n" + rules_block + text.substr(end);
}

// The paper's rules as `list:` entries; collapse_z_row writes the Z row (Z for every velocity)
// as one rule that does not test the velocity.
std::string paper_rule_list(bool collapse_z_row) {
  const Spec& spec = paper_spec();
  const InputVariable& heading = spec.inputs[0];
  const InputVariable& velocity = spec.inputs[1];
  std::string out = "  list:\n";
  bool z_written = false;
  for (const Rule& rule : spec.rules) {
    const FlatAntecedent flat = *flat_antecedent(rule, 2);
    const std::string& h = heading.terms[static_cast<size_t>(flat.terms[0])].name;
    const std::string& v = velocity.terms[static_cast<size_t>(flat.terms[1])].name;
    const std::string& then = spec.outputs[0].terms[static_cast<size_t>(rule.conclusions[0].term)].name;
    if (collapse_z_row && h == "Z") {
      if (!z_written) out += "    - if: {heading_error: Z}\n      then: Z\n";
      z_written = true;
      continue;
    }
    out += "    - if: {heading_error: " + h + ", velocity: " + v + "}\n      then: " + then + "\n";
  }
  return out;
}

struct PointRow {
  const char* what;
  double heading_error_rad, velocity_mps;
  double expected_radps;
  double tolerance;  // 0: the engine must give the exact double
};

void expect_output(const Engine& engine, const PointRow& row) {
  const double got = engine.evaluate(row.heading_error_rad, row.velocity_mps);
  if (row.tolerance == 0.0) {
    EXPECT_EQ(got, row.expected_radps) << row.what;
  } else {
    EXPECT_NEAR(got, row.expected_radps, row.tolerance) << row.what;
  }
}

TEST(EnginePaper, AtThePeaksOfTwoTermsTheOutputIsTheTableCell) {
  const Engine engine(paper_spec());
  const std::vector<PointRow> rows = {
      {"Z, M -> Z", 0.0, 0.6, 0.0, 0},
      {"VBL, VS -> BR", -kPi, 0.0, 3.0, 0},
      {"VBL, S -> VBR", -kPi, 0.3, 5.0, 0},
      {"VBL, VF -> VBL (the odd cell, as printed)", -kPi, 1.2, -5.0, 0},
      {"BL, S -> BR", -1.2, 0.3, 3.0, 0},
      {"L, M -> BR", -0.6, 0.6, 3.0, 0},
      {"SL, M -> R", -0.25, 0.6, 1.75, 0},
      {"SL, VS -> SR", -0.25, 0.0, 0.5, 0},
      {"SR, S -> SL", 0.25, 0.3, -0.5, 0},
      {"SR, F -> L", 0.25, 0.9, -1.75, 0},
      {"R, F -> BL", 0.6, 0.9, -3.0, 0},
      {"BR, M -> VBL", 1.2, 0.6, -5.0, 0},
      {"VBR, VS -> BL", kPi, 0.0, -3.0, 0},
      {"VBR, S -> VBL", kPi, 0.3, -5.0, 0},
  };
  for (const PointRow& row : rows) expect_output(engine, row);
}

// Halfway between two neighbouring heading peaks, at a velocity peak, both heading terms have
// degree 1/2: the output is the mean of the two cells.
TEST(EnginePaper, HalfwayBetweenTwoHeadingPeaksIsTheMeanOfTheCells) {
  const Engine engine(paper_spec());
  const std::vector<PointRow> rows = {
      {"SL|Z at M: (R + Z) / 2", -0.125, 0.6, 0.5 * (1.75 + 0.0), 0},  // dyadic: exact
      {"Z|SR at VS: (Z + SL) / 2", 0.125, 0.0, 0.5 * (0.0 - 0.5), 0},
      {"L|SL at S: (R + SR) / 2", -0.425, 0.3, 0.5 * (1.75 + 0.5), 1e-12},
      {"BL|L at M: (VBR + BR) / 2", -0.9, 0.6, 0.5 * (5.0 + 3.0), 1e-12},
      {"R|BR at F: (BL + VBL) / 2", 0.9, 0.9, 0.5 * (-3.0 - 5.0), 1e-12},
      {"BR|VBR at VS: (BL + BL) / 2", 0.5 * (1.2 + kPi), 0.0, -3.0, 1e-12},
      {"VBL|BL at VF: (VBL + VBR) / 2", 0.5 * (-kPi - 1.2), 1.2, 0.5 * (-5.0 + 5.0), 1e-12},
  };
  for (const PointRow& row : rows) expect_output(engine, row);
}

// Between the peaks, product AND over two partitions interpolates the four cells bilinearly.
TEST(EnginePaper, BilinearInterpolationBetweenFourCells) {
  const Engine engine(paper_spec());
  // heading -0.1: SL 0.4, Z 0.6; velocity 0.4: S 2/3, M 1/3. Cells SR, R (SL row), Z, Z.
  const double at_a = 0.4 * (2.0 / 3.0 * 0.5 + 1.0 / 3.0 * 1.75);
  // heading -2.0: VBL (left shoulder -pi..-1.2) 0.8 / (pi - 1.2), BL the rest; velocity 1.1:
  // F 1/3, VF 2/3. Cells: VBL row VBR, VBL; BL row VBR, VBR. Only (VBL, VF) is not +5.
  const double mu_vbl = 0.8 / (kPi - 1.2);
  const double at_b = 5.0 - 10.0 * mu_vbl * (2.0 / 3.0);
  // heading 0.4: SR (0.6 - 0.4) / 0.35, R the rest; velocity 0.15: VS 1/2, S 1/2. Cells SL, SL
  // (SR row), L, L (R row).
  const double mu_sr = 0.2 / 0.35;
  const double at_c = mu_sr * -0.5 + (1.0 - mu_sr) * -1.75;
  const std::vector<PointRow> rows = {
      {"(-0.1, 0.4)", -0.1, 0.4, at_a, 1e-12},
      {"(-2.0, 1.1), next to the odd cell", -2.0, 1.1, at_b, 1e-12},
      {"(0.4, 0.15)", 0.4, 0.15, at_c, 1e-12},
  };
  for (const PointRow& row : rows) expect_output(engine, row);
  EXPECT_NEAR(at_a, 1.1 / 3.0, 1e-15);  // the hand arithmetic itself
}

// Inputs are clamped to the declared ranges: beyond a limit the output is the limit's output.
TEST(EnginePaper, InputsBeyondTheRangeGiveTheRangeLimitsOutput) {
  const Engine engine(paper_spec());
  struct ClampRow {
    double heading, velocity, heading_limit, velocity_limit;
  };
  const std::vector<ClampRow> rows = {
      {10.0, 0.6, kPi, 0.6},      {-10.0, 0.6, -kPi, 0.6},   {0.4, 3.0, 0.4, 1.5},      {0.4, -1.0, 0.4, 0.0},
      {-7.0, 2.0, -kPi, 1.5},     {1e300, -1e300, kPi, 0.0},
  };
  for (const ClampRow& row : rows) {
    EXPECT_EQ(engine.evaluate(row.heading, row.velocity), engine.evaluate(row.heading_limit, row.velocity_limit))
        << "(" << row.heading << ", " << row.velocity << ")";
  }
  // And the limits' outputs are the saturated shoulders' cells.
  EXPECT_EQ(engine.evaluate(-10.0, 5.0), -5.0);  // VBL, VF
  EXPECT_EQ(engine.evaluate(10.0, -5.0), -3.0);  // VBR, VS
  EXPECT_EQ(engine.evaluate(0.0, 1.5), 0.0);     // Z, VF
  EXPECT_EQ(engine.evaluate(-0.6, 1.4), 3.0);    // L, VF: the velocity shoulder is flat above 1.2
}

// A weighted average of constants inside [-5, 5] is inside [-5, 5], but the rounded sums were not
// always: at heading -pi and 0.3495 m/s only 5 rad/s cells fire and the average came out as
// 5 + 1 ulp, and 33,027 points of a 1001 x 1001 grid left the range by 1 or 2 ulp (the
// property test over random specs found it). The average is clamped to the range now.
TEST(EnginePaper, TheWeightedAverageStaysInsideTheOutputRange) {
  const Engine engine(paper_spec());
  EXPECT_EQ(engine.evaluate(-kPi, 0.3495), 5.0);
  long outside = 0, at_limits = 0;
  for (int i = 0; i <= 1000; ++i)
    for (int j = 0; j <= 1000; ++j) {
      const double y = engine.evaluate(-kPi + 2 * kPi * i / 1000, 1.5 * j / 1000);
      outside += y < -5.0 || y > 5.0;
      at_limits += y == -5.0 || y == 5.0;
    }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(at_limits, 33'027);  // the clamped points and those that were exact already
}

TEST(EngineSmall, MinAndProductAnd) {
  TempDir dir;
  const Engine product(load_small(dir, "product", kSmallMatrix));
  const Engine min(load_small(dir, "min", kSmallMatrix));
  struct AndRow {
    double x, y, product_expected, min_expected;
  };
  // Worked by hand from LO = 1 - t, HI = t; all values are dyadic, so exact.
  const std::vector<AndRow> rows = {
      // (0.25, 0.75): product weights 3/16, 9/16, 1/16, 3/16 (sum 1): 9/16 + 2/16 + 12/16.
      //               min weights 1/4, 3/4, 1/4, 1/4 (sum 3/2): (3/4 + 1/2 + 1) / (3/2).
      {0.25, 0.75, 23.0 / 16.0, 1.5},
      // (0.5, 0.5): all degrees 1/2; product weights 1/4 each, min weights 1/2 each: the mean.
      {0.5, 0.5, 1.75, 1.75},
      // (0.75, 0.5): product 1/8, 1/8, 3/8, 3/8 -> (1 + 6 + 12) / 8; min 1/4, 1/4, 1/2, 1/2
      //              (sum 3/2) -> (1/4 + 1 + 2) / (3/2) = 13/6.
      {0.75, 0.5, 19.0 / 8.0, 13.0 / 6.0},
      // At the corners one rule fires alone with weight 1, whatever the AND.
      {0.0, 0.0, 0.0, 0.0},
      {0.0, 1.0, 1.0, 1.0},
      {1.0, 0.0, 2.0, 2.0},
      {1.0, 1.0, 4.0, 4.0},
      // On an edge (x = 1) only the HI row fires: min and product agree.
      {1.0, 0.25, 2.5, 2.5},
  };
  for (const AndRow& row : rows) {
    EXPECT_EQ(product.evaluate(row.x, row.y), row.product_expected) << "product at (" << row.x << ", " << row.y << ")";
    // 13/6 is not a double: the engine's 3.25 / 1.5 may round differently from the literal.
    EXPECT_NEAR(min.evaluate(row.x, row.y), row.min_expected, row.min_expected == 13.0 / 6.0 ? 1e-15 : 0.0)
        << "min at (" << row.x << ", " << row.y << ")";
  }
}

TEST(EngineSmall, DefaultWhenNoRuleFires) {
  TempDir dir;
  for (const char* and_operator : {"product", "min"}) {
    const Engine engine(load_small(dir, and_operator, kSmallListWithGap));
    const double corner[2] = {1.0, 1.0};
    EXPECT_FALSE(engine.fires(corner, 0)) << and_operator;
    EXPECT_EQ(engine.evaluate(1.0, 1.0), 0.25) << and_operator << ": the declared default";
    EXPECT_EQ(engine.evaluate(5.0, 7.0), 0.25) << and_operator << ": clamped into the gap";
    // Next to the gap the remaining rules fire and the default plays no part.
    EXPECT_EQ(engine.evaluate(1.0, 0.0), 2.0) << and_operator;
    EXPECT_EQ(engine.evaluate(0.0, 1.0), 1.0) << and_operator;
  }
  // product at (0.75, 0.75): weights 1/16 (A), 3/16 (B), 3/16 (C); (3/16 + 6/16) / (7/16).
  const Engine product(load_small(dir, "product", kSmallListWithGap));
  EXPECT_NEAR(product.evaluate(0.75, 0.75), 9.0 / 7.0, 1e-15);
}

TEST(EngineSmall, NaNInputGivesNaNOutput) {
  TempDir dir;
  struct NaNRow {
    const char* rules_name;
    const char* rules;
  };
  const std::vector<NaNRow> specs = {{"matrix (dense path)", kSmallMatrix}, {"list with a gap (rule path)", kSmallListWithGap}};
  const std::vector<std::array<double, 2>> points = {{kNaN, 0.5}, {0.5, kNaN}, {kNaN, kNaN}, {kNaN, 1.0}, {1.0, kNaN}};
  for (const NaNRow& rules : specs) {
    for (const char* and_operator : {"product", "min"}) {
      const Engine engine(load_small(dir, and_operator, rules.rules));
      for (const auto& p : points)
        EXPECT_TRUE(std::isnan(engine.evaluate(p[0], p[1])))
            << rules.rules_name << ", and: " << and_operator << ", at (" << p[0] << ", " << p[1] << ")";
    }
  }
  const Engine paper(paper_spec());
  EXPECT_TRUE(std::isnan(paper.evaluate(kNaN, 0.6)));
  EXPECT_TRUE(std::isnan(paper.evaluate(0.1, kNaN)));
}

// The same 45 rules written as a list load to the same engine, bit for bit.
TEST(EnginePaper, RuleListAndMatrixGiveTheSameSurface) {
  TempDir dir;
  const Spec listed = load_spec(dir.write("paper_list.yaml", paper_with_rules(paper_rule_list(false))));
  ASSERT_EQ(listed.rules.size(), 45u);
  const Engine matrix_engine(paper_spec()), list_engine(listed);
  for (int i = 0; i <= 60; ++i)
    for (int j = 0; j <= 30; ++j) {
      const double h = -3.5 + 7.0 * i / 60.0, v = -0.1 + 1.7 * j / 30.0;
      ASSERT_EQ(list_engine.evaluate(h, v), matrix_engine.evaluate(h, v)) << "(" << h << ", " << v << ")";
    }
}

// A full grid of rules takes the engine's dense path; the same controller with its Z row written
// as one rule that ignores the velocity is not a full grid and takes the general rule path. With
// product AND over a velocity partition (degrees sum to one) the two are the same function.
TEST(EnginePaper, DensePathAndRulePathAgree) {
  TempDir dir;
  const Spec collapsed = load_spec(dir.write("paper_collapsed.yaml", paper_with_rules(paper_rule_list(true))));
  ASSERT_EQ(collapsed.rules.size(), 41u);
  ASSERT_EQ(flat_antecedent(collapsed.rules[20], 2)->terms[1], Rule::kAnyTerm);  // the Z row rule, written 5th
  const Engine dense(paper_spec()), general(collapsed);
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 40; ++j) {
      const double h = -3.3 + 6.6 * i / 80.0, v = -0.05 + 1.6 * j / 40.0;
      ASSERT_NEAR(dense.evaluate(h, v), general.evaluate(h, v), 1e-12) << "(" << h << ", " << v << ")";
    }
  // Where the velocity sits on a peak the partition sum is exactly 1 and the paths agree exactly.
  for (double h : {-2.0, -0.9, -0.1, 0.0, 0.2, 0.9, 2.5})
    for (double v : {0.0, 0.3, 0.6, 0.9, 1.2})
      EXPECT_EQ(dense.evaluate(h, v), general.evaluate(h, v)) << "(" << h << ", " << v << ")";
}

}  // namespace
}  // namespace flcgen

namespace flcgen {
namespace {

// `x: not any` in an `if:` map is the hedge not over any, 0 whatever x, as in a `when:`
// expression; it read as `any` (the hedges before `any` were dropped), so the rule fired
// everywhere.
TEST(EngineHedges, NotAnyInAnIfMapIsTheWhenExpressionsNotAny) {
  TempDir dir;
  const std::string if_map = R"(  list:
    - if: {x: LO, y: LO}
      then: A
    - if: {x: HI, y: not any}
      then: D)";
  const std::string when = R"(  list:
    - if: {x: LO, y: LO}
      then: A
    - when: "x is HI and y is not any"
      then: D)";
  const Engine from_map(load_small(dir, "product", if_map));
  TempDir other;
  const Engine from_when(load_small(other, "product", when));
  for (double x : {0.0, 0.3, 1.0})
    for (double y : {0.0, 0.6, 1.0}) EXPECT_EQ(from_map.evaluate(x, y), from_when.evaluate(x, y)) << x << ", " << y;
  // Only the LO LO rule fires: at x = 1 no rule does, and the output is its default.
  EXPECT_EQ(from_map.evaluate(1.0, 0.0), 0.25);
  EXPECT_EQ(from_map.evaluate(0.3, 0.0), 0.0);
}

}  // namespace
}  // namespace flcgen
