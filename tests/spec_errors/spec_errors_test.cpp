// The malformed-input corpus: every file under cases/ (controller specs) and scenarios/ (scenario
// files) holds one mistake, and its first two lines say exactly what the loader must report:
//   # expect: <the message: everything after "file:line:col: ">
//   # at: LINE:COL
// A new case is a new file; nothing here needs to change.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "interop/interop.hpp"
#include "simulator/path.hpp"
#include "spec/spec_loader.hpp"

namespace flcgen {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = FLCGEN_SOURCE_DIR;
const std::string kCorpusDir = kSourceDir + "/tests/spec_errors";

enum class FileKind { kSpec, kScenario };

struct CorpusFile {
  std::string path;  // as handed to the loader, so the error must name exactly this path
  FileKind kind;
  std::string short_name;  // "cases/zero_width_triangle.yaml": the test's name in CTest
};

struct Expectation {
  std::string message;
  int line = 0;
  int column = 0;
};

std::vector<CorpusFile> corpus_files(const std::string& folder, FileKind kind) {
  std::vector<CorpusFile> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(kCorpusDir + "/" + folder))
    if (entry.path().extension() == ".yaml")
      files.push_back({entry.path().string(), kind, folder + "/" + entry.path().filename().string()});
  std::sort(files.begin(), files.end(), [](const CorpusFile& a, const CorpusFile& b) { return a.path < b.path; });
  return files;
}

std::vector<CorpusFile> all_corpus_files() {
  std::vector<CorpusFile> files = corpus_files("cases", FileKind::kSpec);
  const std::vector<CorpusFile> scenarios = corpus_files("scenarios", FileKind::kScenario);
  files.insert(files.end(), scenarios.begin(), scenarios.end());
  return files;
}

// Reads the two header lines; a malformed header fails the test rather than passing vacuously.
Expectation read_expectation(const std::string& path) {
  std::ifstream in(path);
  std::string expect_line, at_line;
  std::getline(in, expect_line);
  std::getline(in, at_line);
  const std::string expect_prefix = "# expect: ", at_prefix = "# at: ";
  Expectation expected;
  if (expect_line.rfind(expect_prefix, 0) != 0 || at_line.rfind(at_prefix, 0) != 0) {
    ADD_FAILURE() << path << ": the first two lines must be '# expect: MESSAGE' and '# at: LINE:COL'";
    return expected;
  }
  expected.message = expect_line.substr(expect_prefix.size());
  std::istringstream at(at_line.substr(at_prefix.size()));
  char colon = 0;
  if (!(at >> expected.line >> colon >> expected.column) || colon != ':' || !at.eof())
    ADD_FAILURE() << path << ": cannot read LINE:COL from '" << at_line << "'";
  return expected;
}

void load(const CorpusFile& file) {
  if (file.kind == FileKind::kSpec)
    load_spec(file.path);
  else
    load_scenario(file.path);
}

// CTest names each parameterised test after the printed parameter.
void PrintTo(const CorpusFile& file, std::ostream* out) { *out << file.short_name; }

class MalformedFile : public ::testing::TestWithParam<CorpusFile> {};

TEST_P(MalformedFile, ReportsTheExpectedMessageAndPlace) {
  const CorpusFile& file = GetParam();
  const Expectation expected = read_expectation(file.path);
  try {
    load(file);
  } catch (const SpecError& e) {
    EXPECT_EQ(e.where().file, file.path);
    EXPECT_EQ(e.where().line, expected.line);
    EXPECT_EQ(e.where().column, expected.column);
    EXPECT_EQ(e.message(), expected.message);
    EXPECT_EQ(std::string(e.what()), file.path + ":" + std::to_string(expected.line) + ":" +
                                         std::to_string(expected.column) + ": " + expected.message);
    return;
  }
  ADD_FAILURE() << file.path << " loaded without an error; expected: " << expected.message;
}

// The text entry points (what the fuzz targets call) report the same message at the same place.
TEST_P(MalformedFile, TheTextLoaderReportsWhatTheFileLoaderReports) {
  const CorpusFile& file = GetParam();
  const Expectation expected = read_expectation(file.path);
  std::ifstream in(file.path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  try {
    if (file.kind == FileKind::kSpec)
      load_spec_text(text.str(), file.path);
    else
      load_scenario_text(text.str(), file.path);
  } catch (const SpecError& e) {
    EXPECT_EQ(std::string(e.what()), file.path + ":" + std::to_string(expected.line) + ":" +
                                         std::to_string(expected.column) + ": " + expected.message);
    return;
  }
  ADD_FAILURE() << file.path << " loaded from text without an error; expected: " << expected.message;
}

INSTANTIATE_TEST_SUITE_P(spec_errors, MalformedFile, ::testing::ValuesIn(all_corpus_files()));

TEST(spec_errors_corpus, HasThePromisedSize) {
  EXPECT_GE(corpus_files("cases", FileKind::kSpec).size(), 30u);
  EXPECT_GE(corpus_files("scenarios", FileKind::kScenario).size(), 3u);
}

// Every case starts from these files, so they must load: the mistake in a case is the only one.
TEST(spec_errors_corpus, TheFilesTheCasesStartFromAreValid) {
  const Spec spec = load_spec(kSourceDir + "/specs/nguyen_vu_2021.yaml");
  EXPECT_EQ(spec.name, "nguyen_vu_2021");
  EXPECT_EQ(spec.rules.size(), 45u);
  const Scenario scenario = load_scenario(kSourceDir + "/specs/scenarios/paper_60m.yaml");
  EXPECT_EQ(scenario.name, "paper_60m");
  EXPECT_EQ(scenario.path.segments().size(), 3u);
  // The cases of smooth shapes, linear and Mamdani outputs, OR rules start from these.
  for (const char* example : {"gaussian_heading", "sigmoid_linear_or", "mamdani_heading", "mamdani_smooth"})
    EXPECT_NO_THROW(load_spec(kSourceDir + "/specs/examples/" + example + ".yaml")) << example;
}

// A valid file read from text is the same spec (every field spec_to_yaml writes) and the same path.
TEST(spec_errors_corpus, TheTextLoadersReadValidFilesAsTheFileLoadersDo) {
  for (const char* name : {"nguyen_vu_2021", "examples/mamdani_smooth", "examples/sigmoid_linear_or",
                           "examples/three_input_cross_track"}) {
    const std::string path = kSourceDir + "/specs/" + name + ".yaml";
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const Spec from_text = load_spec_text(text.str(), path);
    EXPECT_EQ(from_text.source_path, path);
    EXPECT_EQ(interop::spec_to_yaml(from_text), interop::spec_to_yaml(load_spec(path))) << name;
  }
  const std::string path = kSourceDir + "/specs/scenarios/s_curve_40m.yaml";
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const Scenario from_text = load_scenario_text(text.str(), path), from_file = load_scenario(path);
  EXPECT_EQ(from_text.name, from_file.name);
  ASSERT_EQ(from_text.path.segments().size(), from_file.path.segments().size());
  EXPECT_EQ(from_text.path.length_m(), from_file.path.length_m());
  for (size_t k = 0; k < from_file.path.segments().size(); ++k) {
    EXPECT_EQ(from_text.path.segments()[k].start_heading_rad, from_file.path.segments()[k].start_heading_rad);
    EXPECT_EQ(from_text.path.segments()[k].curvature_per_m, from_file.path.segments()[k].curvature_per_m);
  }
}

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `cd working_dir && flcgen ARGS`, capturing both streams. The process id keeps the capture
// files apart when several build trees run this test at once.
CommandResult run_flcgen(const std::string& working_dir, const std::string& args, const std::string& tag) {
  const std::string stem = ::testing::TempDir() + "spec_errors_" + std::to_string(getpid()) + "_" + tag;
  const std::string out_path = stem + ".out", err_path = stem + ".err";
  const std::string command = "cd '" + working_dir + "' && '" FLCGEN_BINARY "' " + args + " >'" + out_path +
                              "' 2>'" + err_path + "'";
  const int status = std::system(command.c_str());
  CommandResult result;
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  result.out = read_all(out_path);
  result.err = read_all(err_path);
  fs::remove(out_path);
  fs::remove(err_path);
  return result;
}

std::string expected_stderr(const std::string& shown_path, const Expectation& expected) {
  return shown_path + ":" + std::to_string(expected.line) + ":" + std::to_string(expected.column) + ": " +
         expected.message + "\n";
}

std::vector<CorpusFile> some_spec_cases() {
  std::vector<CorpusFile> picked;
  for (const CorpusFile& file : corpus_files("cases", FileKind::kSpec))
    for (const char* name : {"unknown_key_input_typo", "yaml_syntax_error", "duplicate_term_partition",
                             "two_inputs_same_role", "negative_control_period"})
      if (file.short_name == std::string("cases/") + name + ".yaml") picked.push_back(file);
  return picked;
}

class CheckCommand : public ::testing::TestWithParam<CorpusFile> {};

// The message names the file as the user typed it: relative here, run from the source folder.
TEST_P(CheckCommand, ExitsWithTwoAndPrintsOnlyTheLocatedMessage) {
  const std::string relative_path = "tests/spec_errors/" + GetParam().short_name;
  const Expectation expected = read_expectation(GetParam().path);
  const CommandResult result =
      run_flcgen(kSourceDir, "check '" + relative_path + "'", fs::path(GetParam().path).stem().string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "");
  const std::string prefix = relative_path + ":" + std::to_string(expected.line) + ":" +
                             std::to_string(expected.column) + ": ";
  EXPECT_EQ(result.err.substr(0, prefix.size()), prefix);
  EXPECT_EQ(result.err, expected_stderr(relative_path, expected));
}

INSTANTIATE_TEST_SUITE_P(spec_errors, CheckCommand, ::testing::ValuesIn(some_spec_cases()));

TEST(spec_errors_cli, EveryCaseItNamesExists) { EXPECT_EQ(some_spec_cases().size(), 5u); }

TEST(spec_errors_cli, CheckNamesAnAbsolutePathAsGiven) {
  const std::string path = kCorpusDir + "/cases/matrix_missing_row.yaml";
  const Expectation expected = read_expectation(path);
  const CommandResult result = run_flcgen(kSourceDir, "check '" + path + "'", "absolute");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err, expected_stderr(path, expected));
}

TEST(spec_errors_cli, SimulateReportsABadScenarioWithExitTwo) {
  const std::string relative_path = "tests/spec_errors/scenarios/zero_arc_angle.yaml";
  const Expectation expected = read_expectation(kSourceDir + "/" + relative_path);
  const CommandResult result =
      run_flcgen(kSourceDir, "simulate specs/nguyen_vu_2021.yaml --scenario '" + relative_path + "'", "scenario");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err, expected_stderr(relative_path, expected));
}

}  // namespace
}  // namespace flcgen
