// Issue 13, the audit's findings in the library: numbers printed whole, located errors for
// huge .fis indices, a lint message that names its line, inputs that are folders, and loader
// checks that stay n log n however many terms and rules a file holds. Named after the findings
// (F01 ... F20 in the table); tests/cli/hardening_cli_test.cpp has the command-level ones.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "common/atomic_file.hpp"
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
  EXPECT_EQ(e.message(), "rules.list[" + std::to_string(kTerms * kTerms) +
                             "]: rule repeats the condition of the rule at line " + std::to_string(first_rule_line));
}

// check on a valid spec of tens of thousands of terms and rules: the lint's loops are n log n and
// its coverage probe, whose cost is probes x (terms + rules), is skipped with a warning when that
// is beyond its budget.
TEST(Hardening, F18_CheckOnTensOfThousandsOfTermsAndRulesStaysBounded) {
  constexpr int kTerms = 50000, kOdd = 100;
  std::string names, peaks, rules;
  for (int k = 0; k < kTerms; ++k) {
    names += (k ? ", T" : "T") + std::to_string(k);
    peaks += (k ? ", " : "") + std::to_string(k);
    rules += "    - {if: {x: T" + std::to_string(k) + "}, then: " + (k < kTerms / 2 && k != kOdd ? "N" : "P") + "}\n";
  }
  TempDir dir;
  const std::string path = dir.write(
      "many.yaml", "name: many\ninputs:\n  - name: x\n    range: [0, " + std::to_string(kTerms - 1) +
                       "]\n    terms:\n      partition: {names: [" + names + "], peaks: [" + peaks +
                       "]}\noutput:\n  name: y\n  range: [-1, 1]\n  terms: {N: -1, P: 1}\nrules:\n  list:\n" + rules +
                       "robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30}\n");
  const std::vector<LintFinding> findings = lint_spec(load_spec(path));
  ASSERT_EQ(findings.size(), 2u);
  EXPECT_EQ(findings[0].str(), path + ": warning: coverage not checked: 99999 probe points of 150000 operations each "
                                      "is more than 2000000000 operations");
  EXPECT_EQ(findings[1].where.line, 13 + kOdd);
  EXPECT_EQ(findings[1].message, "rule (x T100) -> P (1) breaks the monotone pattern of the rule table: along x, the "
                                 "other 49999 cells are non-decreasing");
}

// The lint's longest monotone line, now n log n, keeps the cells the quadratic search kept: the
// same flagged rules on lines with many ties, checked against that search written out here.
std::vector<bool> quadratic_longest_monotone(const std::vector<double>& values, int direction) {
  const size_t n = values.size();
  std::vector<int> length(n, 1), previous(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < i; ++j)
      if ((values[i] - values[j]) * direction >= 0 && length[j] + 1 > length[i]) {
        length[i] = length[j] + 1;
        previous[i] = static_cast<int>(j);
      }
  std::vector<bool> kept(n, false);
  for (int at = static_cast<int>(std::max_element(length.begin(), length.end()) - length.begin()); at >= 0;
       at = previous[static_cast<size_t>(at)])
    kept[static_cast<size_t>(at)] = true;
  return kept;
}

TEST(Hardening, F18_TheFasterMonotonicityLintFlagsTheCellsItFlaggedBefore) {
  const std::vector<std::string> outputs = {"M3", "M2", "M1", "Z", "P1", "P2", "P3"};
  std::uint32_t state = 12345;
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE(trial);
    const int terms = 4 + trial;
    std::string names, peaks, rules;
    std::vector<double> values;
    for (int k = 0; k < terms; ++k) {
      state = state * 1664525u + 1013904223u;  // a fixed LCG: the same lines on every run
      const int pick = static_cast<int>((state >> 16) % 7);
      names += (k ? ", T" : "T") + std::to_string(k);
      peaks += (k ? ", " : "") + std::to_string(k);
      rules += "    - {if: {x: T" + std::to_string(k) + "}, then: " + outputs[static_cast<size_t>(pick)] + "}\n";
      values.push_back(pick - 3);
    }
    TempDir dir;
    const std::string path = dir.write(
        "line.yaml", "name: line\ninputs:\n  - name: x\n    range: [0, " + std::to_string(terms - 1) +
                         "]\n    terms:\n      partition: {names: [" + names + "], peaks: [" + peaks +
                         "]}\noutput:\n  name: y\n  range: [-3, 3]\n  terms: {M3: -3, M2: -2, M1: -1, Z: 0, P1: 1, P2: 2, "
                         "P3: 3}\nrules:\n  list:\n" + rules +
                         "robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30}\n");
    std::vector<int> flagged;
    for (const LintFinding& f : lint_spec(load_spec(path)))
      if (f.message.find("other " + std::to_string(terms - 1) + " cells are") != std::string::npos)
        flagged.push_back(f.where.line - 13);
    const std::vector<bool> up = quadratic_longest_monotone(values, +1), down = quadratic_longest_monotone(values, -1);
    const long kept_up = std::count(up.begin(), up.end(), true), kept_down = std::count(down.begin(), down.end(), true);
    std::vector<int> expected;
    if (std::max(kept_up, kept_down) < terms && kept_up != kept_down && std::max(kept_up, kept_down) >= 3)
      for (int k = 0; k < terms; ++k)
        if (!(kept_up > kept_down ? up : down)[static_cast<size_t>(k)]) expected.push_back(k);
    EXPECT_EQ(flagged, expected);
  }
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

// An OutputSet whose n-th write or rename fails, as a full disk or a vanished folder would.
class FailingOutputSet : public OutputSet {
 public:
  FailingOutputSet(int failing_write, int failing_rename) : failing_write_(failing_write), failing_rename_(failing_rename) {}

 protected:
  long write_some(int fd, const char* data, unsigned long size) override {
    if (++writes_ == failing_write_) {
      errno = ENOSPC;
      return -1;
    }
    return OutputSet::write_some(fd, data, size);
  }
  int rename_entry(const char* from, const char* to) override {
    if (++renames_ == failing_rename_) {
      errno = EIO;
      return -1;
    }
    return OutputSet::rename_entry(from, to);
  }

 private:
  int failing_write_, failing_rename_, writes_ = 0, renames_ = 0;
};

// Everything under a folder, hidden staging folders included, as "name=contents" lines.
std::vector<std::string> tree(const std::filesystem::path& folder) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    const std::string relative = entry.path().lexically_relative(folder).string();
    out.push_back(entry.is_directory() ? relative + "/" : relative + "=" + test_support::read_text(entry.path().string()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<std::string> kOldSet = {"a.h=old a", "b.c=old b", "c.hpp=old c", "notes.txt=mine"};

std::string old_set(const TempDir& dir) {
  std::filesystem::create_directory(dir.file("out"));
  dir.write("out/a.h", "old a");
  dir.write("out/b.c", "old b");
  dir.write("out/c.hpp", "old c");
  dir.write("out/notes.txt", "mine");
  return dir.file("out");
}

void add_new_set(OutputSet& set, const std::string& folder) {
  set.add_file(folder + "/a.h", "new a");
  set.add_file(folder + "/b.c", "new b");
  set.add_file(folder + "/c.hpp", "new c");
}

TEST(Hardening, F07_AWriteThatFailsOnTheSecondFileLeavesTheOldSet) {
  TempDir dir;
  const std::string out = old_set(dir);
  {
    FailingOutputSet set(2, 0);  // the first write of b.c: a full disk
    set.add_file(out + "/a.h", "new a");
    try {
      set.add_file(out + "/b.c", "new b");
      ADD_FAILURE() << "the write did not fail";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), out + "/b.c: write failed: No space left on device");
    }
  }
  EXPECT_EQ(tree(out), kOldSet);  // and no staging folder left behind
}

TEST(Hardening, F07_ARenameThatFailsHalfwayPutsTheReplacedFilesBack) {
  TempDir dir;
  const std::string out = old_set(dir);
  {
    FailingOutputSet set(0, 2);  // a.h is replaced, then b.c fails
    add_new_set(set, out);
    try {
      set.commit();
      ADD_FAILURE() << "the commit did not fail";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), out + "/b.c: cannot move the written file into place: Input/output error; "
                                             "nothing written, the old files are in place");
    }
  }
  EXPECT_EQ(tree(out), kOldSet);
  {
    OutputSet set;  // and without a failure the new set replaces the old, the user's file kept
    add_new_set(set, out);
    set.commit();
  }
  EXPECT_EQ(tree(out), (std::vector<std::string>{"a.h=new a", "b.c=new b", "c.hpp=new c", "notes.txt=mine"}));
}

TEST(Hardening, F07_ANewFolderAppearsWholeOrNotAtAll) {
  TempDir dir;
  const std::string out = dir.file("new/deep/out");
  {
    FailingOutputSet set(3, 0);
    set.add_file(out + "/a.h", "new a");
    set.add_file(out + "/b.c", "new b");
    EXPECT_TRUE(std::filesystem::exists(dir.file("new/deep")));  // the parents, made for the staging folder
    EXPECT_FALSE(std::filesystem::exists(out));                   // but not the folder itself
    EXPECT_THROW(set.add_file(out + "/c.hpp", "new c"), std::runtime_error);
  }
  EXPECT_EQ(tree(dir.path()), std::vector<std::string>{});  // the parents it made are gone again
  {
    OutputSet set;
    add_new_set(set, out);
    const std::string figures = set.stage_folder(out + "/plots");  // filled by someone else
    std::filesystem::create_directory(figures + "/gnuplot");
    std::ofstream(figures + "/gnuplot/plot.gp") << "plot x";
    std::ofstream(figures + "/surface.png") << "png";
    set.commit();
  }
  EXPECT_EQ(tree(dir.file("new")),
            (std::vector<std::string>{"deep/", "deep/out/", "deep/out/a.h=new a", "deep/out/b.c=new b",
                                      "deep/out/c.hpp=new c", "deep/out/plots/", "deep/out/plots/gnuplot/",
                                      "deep/out/plots/gnuplot/plot.gp=plot x", "deep/out/plots/surface.png=png"}));
  struct stat st;
  ASSERT_EQ(stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0755u);
  ASSERT_EQ(stat((out + "/a.h").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(Hardening, F08_AFolderThatCannotBeCreatedFailsWhenStagedNotAtCommit) {
  TempDir dir;
  dir.write("notes.txt", "a file");
  OutputSet set;
  set.reserve_file(dir.file("tuned.yaml"));
  try {
    set.stage_folder(dir.file("notes.txt/plots"));
    ADD_FAILURE() << "staged below a file";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.file("notes.txt/plots") + ": cannot create the folder: " + dir.file("notes.txt") + " is a file, not a folder");
  }
  EXPECT_THROW(set.reserve_file(dir.file("./tuned.yaml")), std::runtime_error);  // one file, two outputs
}

TEST(Hardening, F09_F10_TargetsThatAreInputsOrNotRegularFilesAreRefused) {
  TempDir dir;
  const std::string input = dir.write("in.fis", "input");
  std::filesystem::create_hard_link(input, dir.file("alias.fis"));
  ASSERT_EQ(mkfifo(dir.file("fifo").c_str(), 0644), 0);
  OutputSet set;
  set.add_input(input);
  for (const std::string& target : {input, dir.file("alias.fis"), dir.path().string() + "/./in.fis"})
    EXPECT_THROW(set.add_file(target, "output"), std::runtime_error) << target;
  EXPECT_THROW(set.add_file(dir.file("fifo"), "output"), std::runtime_error);
  EXPECT_THROW(set.add_file("/dev/full", "output"), std::runtime_error);
  EXPECT_THROW(set.add_file(dir.path().string(), "output"), std::runtime_error);
  EXPECT_EQ(test_support::read_text(input), "input");
}

}  // namespace
}  // namespace flcgen
