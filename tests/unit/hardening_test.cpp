// Issue 13, the audit's findings in the library: numbers printed whole, located errors for
// huge .fis indices, a lint message that names its line, inputs that are folders, and loader
// checks that stay n log n however many terms and rules a file holds. Named after the findings
// (F01 ... F20 in the table); tests/cli/hardening_cli_test.cpp has the command-level ones.
#include <gtest/gtest.h>

#include <cfloat>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/number_format.hpp"
#include "interop/interop.hpp"
#include "lint/rule_lint.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;

std::string printf_fixed(double value, int decimals) {
  std::vector<char> buffer(400);
  std::snprintf(buffer.data(), buffer.size(), "%.*f", decimals, value);
  return buffer.data();
}

TEST(Hardening, F01_FormatFixedPrintsEveryDigitOfHugeValues) {
  for (double value : {1e62, 1e70, -1e300, DBL_MAX, -DBL_MAX}) {
    SCOPED_TRACE(value);
    for (int decimals : {0, 2, 4}) EXPECT_EQ(format_fixed(value, decimals), printf_fixed(value, decimals));
  }
  EXPECT_EQ(format_fixed(1e70, 2).size(), 71u + 3u);
  EXPECT_EQ(format_fixed(-0.0001, 2), "0.00");  // as before: no "-0.00"
  EXPECT_EQ(format_fixed(60.0, 2), "60.00");
}

// A spec with the paper's robot and one input `x`; the rest as given.
std::string one_input_spec(const std::string& input_terms, const std::string& output, const std::string& rules) {
  return "name: big\ninputs:\n  - name: x\n    range: [0, 100000]\n    terms:\n" + input_terms + "output:\n" + output +
         "rules:\n" + rules + "robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30}\n";
}

std::string triangle_terms(int count, const std::string& last_name) {
  std::string terms;
  for (int k = 0; k < count; ++k)
    terms += "      - {name: " + (k + 1 == count ? last_name : "T" + std::to_string(k)) + ", shape: triangle, points: [" +
             std::to_string(k) + ", " + std::to_string(k + 1) + ", " + std::to_string(k + 2) + "]}\n";
  return terms;
}

SpecError load_error(const std::string& path) {
  try {
    load_spec(path);
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << path << " loaded without an error";
  return SpecError({}, "");
}

// Every duplicate check of the loader used to compare each name with every earlier one; with
// tens of thousands of terms or rules that was minutes. The errors are what these assert.
constexpr int kMany = 80000;

TEST(Hardening, F18_ADuplicateAmongManyInputTermsIsFoundAndLocated) {
  TempDir dir;
  const std::string text = one_input_spec(triangle_terms(kMany, "T0"), "  name: y\n  range: [0, 1]\n  terms: {Z: 0}\n",
                                          "  list:\n    - {if: {x: T0}, then: Z}\n");
  const std::string path = dir.write("terms.yaml", text);
  const SpecError e = load_error(path);
  EXPECT_EQ(e.where().line, 5 + kMany);
  EXPECT_EQ(e.where().column, 16);
  EXPECT_EQ(e.message(), "duplicate term name 'T0' in input 'x' (first at line 6)");
}

TEST(Hardening, F18_ADuplicateAmongManyOutputTermsIsFoundAndLocated) {
  TempDir dir;
  std::string output = "  name: y\n  type: linear\n  range: [-1, 1]\n  terms:\n";
  for (int k = 0; k < kMany; ++k)
    output += "    - {name: " + (k + 1 == kMany ? std::string("Y0") : "Y" + std::to_string(k)) +
              ", coefficients: {x: 0}, constant: 0}\n";
  const std::string path = dir.write(
      "outputs.yaml", one_input_spec(triangle_terms(2, "T1"), output, "  list:\n    - {if: {x: T0}, then: Y0}\n"));
  const SpecError e = load_error(path);
  EXPECT_EQ(e.where().line, 12 + kMany);
  EXPECT_EQ(e.where().column, 14);
  EXPECT_EQ(e.message(), "duplicate term name 'Y0' in output 'y' (first at line 13)");
}

TEST(Hardening, F18_ARepeatedRuleAmongManyRulesIsFoundAndLocated) {
  TempDir dir;
  // 300 x 300 terms: 90000 distinct conditions, then the first one again.
  constexpr int kTerms = 300;
  std::string text = "name: big\ninputs:\n";
  for (const char* input : {"a", "b"})
    text += std::string("  - name: ") + input + "\n    range: [0, 301]\n    terms:\n" + triangle_terms(kTerms, "T" + std::to_string(kTerms - 1));
  text += "output:\n  name: y\n  range: [0, 1]\n  terms: {Z: 0}\nrules:\n  list:\n";
  for (int i = 0; i < kTerms; ++i)
    for (int j = 0; j < kTerms; ++j)
      text += "    - {if: {a: T" + std::to_string(i) + ", b: T" + std::to_string(j) + "}, then: Z}\n";
  text += "    - {if: {b: T0, a: T0}, then: Z}\n";
  text += "robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30}\n";
  const std::string path = dir.write("rules.yaml", text);
  const int first_rule_line = 2 + 2 * (3 + kTerms) + 6 + 1;
  const SpecError e = load_error(path);
  EXPECT_EQ(e.where().line, first_rule_line + kTerms * kTerms);
  EXPECT_EQ(e.where().column, 7);
  EXPECT_EQ(e.message(), "rule repeats the condition of the rule at line " + std::to_string(first_rule_line));
}

TEST(Hardening, F12_AHugeFisSectionOrMfIndexIsALocatedError) {
  const std::string valid = test_support::read_text(test_support::data_path("../interop/data/valid_tipper.fis"));
  const std::vector<std::tuple<std::string, std::string, int, int, std::string>> cases = {
      {"[Input2]", "[Input99999999999]", 21, 2,
       "section [Input99999999999]: index 99999999999 is too large; expected at most 1000000"},
      {"[Output1]", "[Output2147483648]", 28, 2,
       "section [Output2147483648]: index 2147483648 is too large; expected at most 1000000"},
      {"MF2='tasty'", "MF99999999999='tasty'", 26, 1, "MF99999999999: index 99999999999 is too large; expected at most 1000000"},
  };
  for (const auto& [from, to, line, column, message] : cases) {
    SCOPED_TRACE(to);
    try {
      interop::import_text(test_support::replace_once(valid, from, to), "huge.fis", interop::Format::kFis);
      ADD_FAILURE() << "imported without an error";
    } catch (const SpecError& e) {
      EXPECT_EQ(e.where().str(), "huge.fis:" + std::to_string(line) + ":" + std::to_string(column));
      EXPECT_EQ(e.message(), message);
    }
  }
}

TEST(Hardening, F15_AFolderGivenAsASpecIsRefusedWithItsPath) {
  TempDir dir;
  const std::string folder = dir.path().string() + "/";
  try {
    load_spec(folder);
    ADD_FAILURE() << "a folder loaded";
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()), folder + ": is a folder; expected a file");
  }
}

TEST(Hardening, F16_TheMonotonicityMessageOfAOneInputSpecNamesNoEmptyLine) {
  TempDir dir;
  const std::string path = dir.write("one_input.yaml",
                                     "name: one_input\n"
                                     "inputs:\n"
                                     "  - name: x\n"
                                     "    range: [0, 4]\n"
                                     "    terms:\n"
                                     "      partition: {names: [A, B, C, D, E], peaks: [0, 1, 2, 3, 4]}\n"
                                     "output:\n"
                                     "  name: y\n"
                                     "  range: [-2, 2]\n"
                                     "  terms: {NB: -2, N: -1, Z: 0, P: 1, PB: 2}\n"
                                     "rules:\n"
                                     "  list:\n"
                                     "    - {if: {x: A}, then: NB}\n"
                                     "    - {if: {x: B}, then: N}\n"
                                     "    - {if: {x: C}, then: Z}\n"
                                     "    - {if: {x: D}, then: PB}\n"
                                     "    - {if: {x: E}, then: P}\n"
                                     "robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30}\n");
  const std::vector<LintFinding> findings = lint_spec(load_spec(path));
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].where.str(), path + ":17:7");
  EXPECT_EQ(findings[0].message, "rule (x E) -> P (1) breaks the monotone pattern of the rule table: along x, the "
                                 "other 4 cells are non-decreasing");
}

}  // namespace
}  // namespace flcgen
