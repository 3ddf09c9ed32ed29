// `flcgen tune` end to end: byte-identical output for a seed and an evaluation budget whatever the
// thread count, a real improvement on a mistuned spec, a tuned spec that differs from its
// original only in the tuned numbers and the banner, and a clean stop on Ctrl-C.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;
using test_support::read_text;

using CommandResult = test_support::FlcgenRun;
using test_support::lines_of;
const auto& quoted = test_support::shell_quoted;

std::set<std::string> files_in(const std::filesystem::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

const std::string kScenario = test_support::scenario_path("paper_60m");

std::string tune_args(const std::string& spec, const std::string& output, const std::string& extra) {
  return "tune " + quoted(spec) + " --scenario " + quoted(kScenario) + " -o " + output + " " + extra;
}

TEST(TuneCli, SameSeedAndBudgetGiveTheSameBytesWhateverTheThreads) {
  TempDir dir, logs;
  const std::string spec = test_support::paper_spec_path();
  struct Run {
    const char* name;
    const char* options;
  };
  const std::vector<Run> runs = {{"a", "--max-evals 150 --seed 3 --threads 1"},
                                 {"b", "--max-evals 150 --seed 3 --threads 1"},
                                 {"c", "--max-evals 150 --seed 3 --threads 2"},
                                 {"d", "--max-evals 150 --seed 4 --threads 2"}};
  std::vector<std::string> tuned, reports;
  for (const Run& run : runs) {
    const CommandResult result = test_support::run_flcgen(dir, tune_args(spec, std::string(run.name) + ".yaml", run.options), &logs);
    ASSERT_EQ(result.exit_code, 0) << run.name << ": " << result.err;
    tuned.push_back(read_text(dir.file(std::string(run.name) + ".yaml")));
    reports.push_back(read_text(dir.file(std::string(run.name) + ".report.json")));
  }
  EXPECT_EQ(tuned[0], tuned[1]) << "same seed, same threads";
  EXPECT_EQ(reports[0], reports[1]) << "same seed, same threads";
  EXPECT_EQ(tuned[0], tuned[2]) << "1 thread vs 2 threads";
  EXPECT_EQ(reports[0], reports[2]) << "1 thread vs 2 threads";
  // GN_ISRES is stochastic: another seed walks elsewhere.
  EXPECT_NE(tuned[0], tuned[3]);
  const auto report_a = nlohmann::json::parse(reports[0]), report_d = nlohmann::json::parse(reports[3]);
  EXPECT_EQ(report_a["seed"], 3);
  EXPECT_EQ(report_d["seed"], 4);
  EXPECT_EQ(report_a["evaluations"], 150);
  EXPECT_EQ(report_a["stopped_by"], "max_evals");
  // The spec's algorithm is the one used; the seed check above needs a stochastic global stage.
  const std::string algorithm = load_spec(spec).tuning->algorithm;
  EXPECT_EQ(report_a["algorithm"], algorithm);
  EXPECT_TRUE(algorithm.rfind("GN_ISRES+", 0) == 0 || algorithm.rfind("GN_CRS2_LM+", 0) == 0) << algorithm;
  EXPECT_NE(report_a["parameters"], report_d["parameters"]);
  EXPECT_NE(report_a["objective"]["after"], report_d["objective"]["after"]);
  // Both start from the same spec.
  EXPECT_EQ(report_a["objective"]["before"], report_d["objective"]["before"]);
  EXPECT_LE(report_a["objective"]["after"].get<double>(), report_a["objective"]["before"].get<double>());
}

// The paper spec with its heading-error peaks squeezed towards +-pi and a look-ahead time of
// 1.4 s instead of 0.5 s: it still tracks, but cuts every corner.
std::string mistuned_text() {
  std::string text = read_text(test_support::paper_spec_path());
  text = test_support::replace_once(
      text, "peaks: [-3.141592653589793, -1.2, -0.6, -0.25, 0.0, 0.25, 0.6, 1.2, 3.141592653589793]",
      "peaks: [-3.141592653589793, -2.9, -2.7, -2.5, 0.0, 2.5, 2.7, 2.9, 3.141592653589793]");
  return test_support::replace_once(text, "lookahead_time_s: 0.5", "lookahead_time_s: 1.4");
}

TEST(TuneCli, MistunedSpecImprovesAndOnlyTheTunedNumbersChange) {
  TempDir dir, logs;
  const std::string original = mistuned_text();
  const std::string spec_path = dir.write("mistuned.yaml", original);
  const CommandResult run =
      test_support::run_flcgen(dir, tune_args(spec_path, "tuned.yaml", "--max-evals 300 --seed 1 --json"), &logs);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string report_text = read_text(dir.file("tuned.report.json"));
  EXPECT_EQ(run.out, report_text) << "--json prints the report it writes";
  const auto report = nlohmann::json::parse(report_text);

  // Measured with the spec's GN_ISRES+LN_SBPLX, seed 1: 143.74 -> 0.98 (seeds 2 and 3: 1.07,
  // 1.28; with LN_BOBYQA 0.95, 1.08, 0.99). The margins: at least a factor 0.6, and within 1.5x
  // of the paper's Table 3 on the worst weighted cell.
  const double before = report["objective"]["before"].get<double>();
  const double after = report["objective"]["after"].get<double>();
  EXPECT_GT(before, 10.0);
  EXPECT_LT(before, 1000.0);  // a bad controller, but not a diverging one
  EXPECT_LE(after, 0.6 * before);
  EXPECT_LE(after, 1.5);
  EXPECT_EQ(report["evaluations"], 300);
  EXPECT_EQ(report["objective"]["combine"], "minimax");
  EXPECT_EQ(report["objective"]["worst_cell_after"]["ratio"].get<double>(), after);  // equal weights
  EXPECT_LT(report["controller_after"]["lookahead_time_s"].get<double>(), 1.4);

  // The tuned spec loads, and holds the values the report says.
  const Spec tuned = load_spec(dir.file("tuned.yaml"));
  for (const InputVariable& input : tuned.inputs) {
    std::set<double> points;
    for (const Term& term : input.terms) points.insert(term.points.begin(), term.points.begin() + term.point_count());
    EXPECT_EQ(std::vector<double>(points.begin(), points.end()),
              report["controller_after"][input.name + ".breakpoints"].get<std::vector<double>>())
        << input.name;
  }
  for (const OutputTerm& term : tuned.outputs[0].terms)
    EXPECT_EQ(term.value, report["controller_after"]["omega.constants"][term.name].get<double>()) << term.name;
  EXPECT_EQ(tuned.guidance.lookahead_time_s, report["controller_after"]["lookahead_time_s"].get<double>());

  // The text: a banner of comment lines and a "#" line, then the original line for line, where a
  // line differs only in its numbers, and only on the lines that hold tuned values.
  const std::vector<std::string> tuned_lines = lines_of(read_text(dir.file("tuned.yaml")));
  const std::vector<std::string> original_lines = lines_of(original);
  size_t banner = 0;
  while (banner < tuned_lines.size() && tuned_lines[banner] != "#") {
    EXPECT_EQ(tuned_lines[banner].rfind("# ", 0), 0u) << tuned_lines[banner];
    ++banner;
  }
  ASSERT_LT(banner, tuned_lines.size());
  EXPECT_EQ(banner, 3u);
  EXPECT_NE(tuned_lines[0].find("Tuned by flcgen"), std::string::npos);
  EXPECT_NE(tuned_lines[1].find("300 evaluations, seed 1"), std::string::npos);
  ++banner;  // the "#"
  ASSERT_EQ(tuned_lines.size() - banner, original_lines.size());
  const std::regex number(R"(-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?)");
  const std::regex tuned_line(R"(^\s*(peaks:|terms: \{|lookahead_(distance_m|time_s|time_slope_s_per_mps):))");
  int changed = 0, comments = 0;
  for (size_t k = 0; k < original_lines.size(); ++k) {
    const std::string& before_line = original_lines[k];
    const std::string& after_line = tuned_lines[banner + k];
    if (before_line.find('#') != std::string::npos) {
      ++comments;
      EXPECT_EQ(after_line, before_line) << "comment line " << k + 1;
    }
    if (after_line == before_line) continue;
    ++changed;
    EXPECT_TRUE(std::regex_search(before_line, tuned_line)) << "line " << k + 1 << " should not change: " << before_line;
    EXPECT_EQ(std::regex_replace(after_line, number, "N"), std::regex_replace(before_line, number, "N"))
        << "line " << k + 1 << " differs in more than its numbers";
  }
  EXPECT_GT(comments, 20);
  EXPECT_GE(changed, 3);  // at least the peaks, the constants and the look-ahead time
  EXPECT_LE(changed, 6);  // two peaks lines, the constants line, three guidance lines

  const CommandResult check = test_support::run_flcgen(dir, "check tuned.yaml", &logs);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("0 errors"), std::string::npos) << check.out;
}

TEST(TuneCli, CtrlCStopsCleanlyAndWritesTheBestSoFar) {
  TempDir dir, logs;
  const std::string spec = test_support::paper_spec_path();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // In the child only async-signal-safe calls until exec.
    if (chdir(dir.path().c_str()) != 0) _exit(126);
    const int out = open(logs.file("stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(logs.file("stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0) _exit(126);
    signal(SIGINT, SIG_DFL);
    execl(FLCGEN_BINARY, FLCGEN_BINARY, "tune", spec.c_str(), "--scenario", kScenario.c_str(), "-o", "tuned.yaml",
          "--max-evals", "1000000", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(kill(child, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0) << read_text(logs.file("stderr.txt"));

  // Only the two outputs: no temporary file left behind.
  EXPECT_EQ(files_in(dir.path()), (std::set<std::string>{"tuned.yaml", "tuned.report.json"}));
  const auto report = nlohmann::json::parse(read_text(dir.file("tuned.report.json")));
  EXPECT_EQ(report["stopped_by"], "interrupted");
  EXPECT_EQ(report["max_evals"], 1000000);
  const int evaluations = report["evaluations"].get<int>();
  EXPECT_GE(evaluations, 2);
  EXPECT_LT(evaluations, 1000000);
  EXPECT_LE(report["objective"]["after"].get<double>(), report["objective"]["before"].get<double>());
  const Spec tuned = load_spec(dir.file("tuned.yaml"));
  EXPECT_EQ(tuned.name, "nguyen_vu_2021");
  const std::string text = read_text(dir.file("tuned.yaml"));
  EXPECT_NE(text.find(std::to_string(evaluations) + " evaluations"), std::string::npos);
  EXPECT_NE(text.find("(interrupted)"), std::string::npos);
  EXPECT_NE(read_text(logs.file("stderr.txt")).find("stopped by interrupted"), std::string::npos);
}

}  // namespace
}  // namespace flcgen
