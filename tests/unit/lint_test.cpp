// `flcgen check`'s lint: the one anomaly of the paper's Table 2, coverage gaps, unused terms.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "lint/rule_lint.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;
using Severity = LintFinding::Severity;

// The row of Table 2 as the spec prints it, and with the odd cell turned like its neighbours.
constexpr const char* kVblRow = "VBL: [BR, VBR, VBR, VBR, VBL]";
constexpr const char* kVblRowFixed = "VBL: [BR, VBR, VBR, VBR, VBR]";

int count(const std::vector<LintFinding>& findings, Severity severity) {
  int n = 0;
  for (const LintFinding& f : findings) n += f.severity == severity ? 1 : 0;
  return n;
}

std::string all_text(const std::vector<LintFinding>& findings) {
  std::string out;
  for (const LintFinding& f : findings) out += f.str() + "\n";
  return out;
}

TEST(LintPaper, ExactlyOneWarningOnTheVblVfCell) {
  const std::string path = test_support::paper_spec_path();
  const std::vector<LintFinding> findings = lint_spec(load_spec(path));
  ASSERT_EQ(findings.size(), 1u) << all_text(findings);
  const LintFinding& finding = findings[0];
  EXPECT_EQ(finding.severity, Severity::kWarning);
  EXPECT_EQ(finding.message,
            "rule (heading_error VBL, velocity VF) -> VBL (-5) breaks the monotone pattern of the rule table: "
            "along heading_error, the other 8 cells of velocity VF are non-increasing; "
            "every other cell of heading_error VBL turns the other way (positive omega)");

  // The location is the cell itself: the last entry of the VBL row of the table.
  const auto [line, column] = test_support::locate(test_support::read_text(path), kVblRow, "VBL]");
  EXPECT_EQ(finding.where.file, path);
  EXPECT_EQ(finding.where.line, line);
  EXPECT_EQ(finding.where.column, column);
  EXPECT_EQ(finding.str(), path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": warning: " +
                               finding.message);
}

TEST(LintPaper, TurningTheOddCellLikeItsRowLeavesNoWarning) {
  TempDir dir;
  const std::string text =
      test_support::replace_once(test_support::read_text(test_support::paper_spec_path()), kVblRow, kVblRowFixed);
  const std::vector<LintFinding> findings = lint_spec(load_spec(dir.write("fixed.yaml", text)));
  EXPECT_TRUE(findings.empty()) << all_text(findings);
}

struct GapRow {
  const char* what;
  std::string spec_path;
  std::string expected_error;
};

void expect_gap_error(const GapRow& row) {
  const std::vector<LintFinding> findings = lint_spec(load_spec(row.spec_path));
  ASSERT_EQ(count(findings, Severity::kError), 1) << row.what << "\n" << all_text(findings);
  for (const LintFinding& f : findings) {
    if (f.severity != Severity::kError) continue;
    EXPECT_EQ(f.message, row.expected_error) << row.what;
    EXPECT_EQ(f.where.file, row.spec_path) << row.what;
    EXPECT_EQ(f.where.line, 0) << row.what << ": a finding about the whole spec has no line";
    EXPECT_EQ(f.str(), row.spec_path + ": error: " + row.expected_error) << row.what;
  }
}

// Two inputs, each a two-term partition of [0, 1]; the HI HI rule is missing, so nothing fires
// at the corner (1, 1).
constexpr const char* kMissingRuleSpec = R"(flcgen: 1
name: missing_rule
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
  terms: {A: 0.0, B: 1.0, C: 2.0}
rules:
  list:
    - if: {x: LO, y: LO}
      then: A
    - if: {x: LO, y: HI}
      then: B
    - if: {x: HI, y: LO}
      then: C
robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30.0}
)";

TEST(LintCoverage, GapsAreErrors) {
  TempDir dir;
  const std::vector<GapRow> rows = {
      // Terms NEAR (ends at 1.5) and FAR (starts at 2.5): probes 1.5, 2 and 2.5 of heading_error's
      // 11, times velocity's 3, are holes.
      {"a hole between input terms", test_support::data_path("coverage_gap.yaml"),
       "no rule fires at heading_error = 1.5, velocity = 0 (9 of 33 probe points; the output falls back to the "
       "default 0.25)"},
      // Only the corner probe (1, 1) of the 3 x 3 is a hole.
      {"a missing rule", dir.write("missing_rule.yaml", kMissingRuleSpec),
       "no rule fires at x = 1, y = 1 (1 of 9 probe points; the output falls back to the default 0.25)"},
  };
  for (const GapRow& row : rows) expect_gap_error(row);
}

// A right shoulder with a vertical edge exactly where its neighbour's slope reaches 0: at
// x = 0.5 LOW is 0 and HIGH steps to 1, so every point fires a rule.
constexpr const char* kStepEdgeSpec = R"(flcgen: 1
name: step_edge
inputs:
  - name: x
    role: heading_error
    range: [0.0, 1.0]
    terms:
      - {name: LOW, shape: left_shoulder, points: [0.2, 0.5]}
      - {name: HIGH, shape: right_shoulder, points: [0.5, 0.5]}
output:
  name: u
  range: [0.0, 1.0]
  default: 0.5
  terms: {A: 0.0, B: 1.0}
rules:
  list:
    - if: {x: LOW}
      then: A
    - if: {x: HIGH}
      then: B
robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30.0}
)";

TEST(LintCoverage, VerticalEdgeMeetingASlopeIsNotAGap) {
  TempDir dir;
  const Spec spec = load_spec(dir.write("step_edge.yaml", kStepEdgeSpec));
  const std::vector<LintFinding> findings = lint_spec(spec);
  EXPECT_TRUE(findings.empty()) << all_text(findings);
  const Engine engine(spec);
  const double edge = 0.5;
  EXPECT_TRUE(engine.fires(&edge, 0));
  EXPECT_EQ(engine.evaluate(&edge), 1.0);  // HIGH alone, not the default 0.5
}

// A third input term that no rule tests and an output term that no rule concludes.
constexpr const char* kUnusedSpec = R"(flcgen: 1
name: unused_terms
inputs:
  - name: x
    role: heading_error
    range: [0.0, 1.0]
    terms:
      - {name: LO, shape: left_shoulder, points: [0.0, 1.0]}
      - {name: MID, shape: triangle, points: [0.25, 0.5, 0.75]}
      - {name: HI, shape: right_shoulder, points: [0.0, 1.0]}
  - name: y
    role: velocity
    range: [0.0, 1.0]
    terms:
      partition: {names: [LO, HI], peaks: [0.0, 1.0]}
output:
  name: u
  range: [0.0, 4.0]
  terms: {A: 0.0, B: 1.0, C: 2.0, D: 4.0, SPARE: 3.0}
rules:
  list:
    - if: {x: LO, y: LO}
      then: A
    - if: {x: LO, y: HI}
      then: B
    - if: {x: HI, y: LO}
      then: C
    - if: {x: HI, y: HI}
      then: D
robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30.0}
)";

TEST(LintUnused, UnusedInputAndOutputTermsAreWarnings) {
  TempDir dir;
  const std::string path = dir.write("unused.yaml", kUnusedSpec);
  const std::vector<LintFinding> findings = lint_spec(load_spec(path));
  ASSERT_EQ(findings.size(), 2u) << all_text(findings);

  struct Expected {
    std::string message;
    std::pair<int, int> at;
  };
  const std::vector<Expected> expected = {
      {"term 'MID' of input 'x' is not used by any rule", test_support::locate(kUnusedSpec, "name: MID", "MID")},
      {"output term 'SPARE' is not used by any rule", test_support::locate(kUnusedSpec, "SPARE: 3.0", "SPARE")},
  };
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(findings[i].severity, Severity::kWarning) << expected[i].message;
    EXPECT_EQ(findings[i].message, expected[i].message);
    EXPECT_EQ(findings[i].where.file, path);
    EXPECT_EQ(findings[i].where.line, expected[i].at.first) << expected[i].message;
    EXPECT_EQ(findings[i].where.column, expected[i].at.second) << expected[i].message;
  }
}

// The missing-rule spec also leaves its output term D out: both findings come together.
TEST(LintUnused, GapSpecReportsItsUnusedOutputTermToo) {
  TempDir dir;
  const std::string text = test_support::replace_once(kMissingRuleSpec, "C: 2.0}", "C: 2.0, D: 4.0}");
  const std::vector<LintFinding> findings = lint_spec(load_spec(dir.write("gap_unused.yaml", text)));
  ASSERT_EQ(findings.size(), 2u) << all_text(findings);
  EXPECT_EQ(findings[0].severity, Severity::kError);
  EXPECT_EQ(findings[1].severity, Severity::kWarning);
  EXPECT_EQ(findings[1].message, "output term 'D' is not used by any rule");
}

// Mamdani: the monotonicity lint compares the centroids of the output sets. In
// specs/examples/mamdani_heading.yaml row PB is [NS, NB, NB]; making its SLOW cell PB (centroid
// about +4.3) turns it against every other cell of the SLOW column (all negative past ZE).
TEST(LintMamdani, ComparesTheCentroidsOfTheOutputSets) {
  TempDir dir;
  const std::string path = std::string(FLCGEN_SOURCE_DIR) + "/specs/examples/mamdani_heading.yaml";
  EXPECT_TRUE(lint_spec(load_spec(path)).empty());
  const std::string text = test_support::replace_once(test_support::read_text(path), "PB: [NS, NB, NB]", "PB: [PB, NB, NB]");
  const std::vector<LintFinding> findings = lint_spec(load_spec(dir.write("odd.yaml", text)));
  ASSERT_EQ(count(findings, Severity::kWarning), 1) << all_text(findings);
  EXPECT_NE(findings[0].message.find("rule (heading_error PB, velocity SLOW) -> PB (centroid 4."), std::string::npos)
      << findings[0].message;
}

// A z_shape is 0 from its end on: with no other term there, no rule fires.
TEST(LintSmooth, CoverageSeesWhereASplineShapeEnds) {
  TempDir dir;
  const std::string path = std::string(FLCGEN_SOURCE_DIR) + "/specs/examples/sigmoid_linear_or.yaml";
  std::string text = test_support::read_text(path);
  const size_t begin = text.find("  list:\n"), end = text.find("\nconventions:");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  // Only SLOW (z_shape, 0 from 0.7 on) and FAST (s_shape, 0 up to 0.7) are tested: nothing fires
  // at velocity 0.7 itself.
  text = text.substr(0, begin) +
         "  list:\n    - {if: {velocity: SLOW}, then: HOLD}\n    - {if: {velocity: FAST}, then: TURN_R}\n" +
         text.substr(end);
  const std::vector<LintFinding> findings = lint_spec(load_spec(dir.write("gap.yaml", text)));
  ASSERT_EQ(count(findings, Severity::kError), 1) << all_text(findings);
  EXPECT_NE(findings[0].message.find("velocity = 0.7"), std::string::npos) << findings[0].message;
}

}  // namespace
}  // namespace flcgen
