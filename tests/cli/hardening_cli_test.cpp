// Issue 13, the audit's findings as the binary shows them: a bounded cost refused before the run
// starts, output sets written whole or not at all, no write over a device or over an input,
// errors on standard output, inputs that are folders or devices, and strict CSV cells. Each test
// is named after the finding it covers (F01 ... F20 in the table).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "unit/test_files.hpp"

namespace flcgen {
namespace {

namespace fs = std::filesystem;
using test_support::read_text;
using test_support::TempDir;
const auto& quoted = test_support::shell_quoted;

struct Outcome {
  int exit_code;
  std::string out, err;
};

// `flcgen ARGS` in dir with stdout to `stdout_target` (a capture file when empty), under a
// timeout: a run that never ends is a failure here, not a hung test suite.
Outcome run(const TempDir& dir, const std::string& args, const std::string& stdout_target = "") {
  const std::string out = dir.file(".stdout"), err = dir.file(".stderr");
  const std::string command = "cd " + quoted(dir.path().string()) + " && timeout -k 5 60 " + quoted(FLCGEN_BINARY) +
                              " " + args + " >" + (stdout_target.empty() ? quoted(out) : stdout_target) + " 2>" +
                              quoted(err);
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) throw std::runtime_error("could not run: " + command);
  Outcome result{WEXITSTATUS(status), stdout_target.empty() ? read_text(out) : "", read_text(err)};
  fs::remove(out);
  fs::remove(err);
  return result;
}

// The names in a folder, the capture files left out.
std::vector<std::string> listing(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name != ".stdout" && name != ".stderr") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

const std::string& paper() { return test_support::paper_spec_path(); }
std::string scenario(const std::string& name) { return test_support::scenario_path(name); }

std::string line_scenario(double length_m) {
  return "name: long_line\nsegments:\n  - line: {length_m: " + std::to_string(length_m) + "}\n";
}

TEST(Hardening, F02_SimulateRefusesAStepCountThatOverflowsInsteadOfReportingZeros) {
  TempDir dir;
  const Outcome tiny = run(dir, "simulate " + quoted(paper()) + " --scenario " + quoted(scenario("s_curve_40m")) +
                                " --speeds 1e-300 --json");
  EXPECT_EQ(tiny.exit_code, 2);
  EXPECT_EQ(tiny.out, "");
  EXPECT_EQ(tiny.err, "flcgen: " + scenario("s_curve_40m") +
                          ": a run at 1e-300 m/s over the path's 40.381 m takes 4.04e+303 control periods of 0.01 s, "
                          "more than the limit of 1000000 (raise it with --max-steps)\n");
  // So fast that the path is over before the first period: no step would be measured at all.
  const Outcome huge = run(dir, "simulate " + quoted(paper()) + " --scenario " + quoted(scenario("s_curve_40m")) +
                                " --speeds 1e70 --csv traces");
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_EQ(huge.err, "flcgen: " + scenario("s_curve_40m") +
                          ": a run at 1e+70 m/s over the path's 40.381 m takes less than one control period of "
                          "0.01 s; nothing would be measured\n");
  EXPECT_FALSE(fs::exists(dir.file("traces")));
}

TEST(Hardening, F03_SimulateRefusesAnUnboundedRunBeforeItStarts) {
  TempDir dir;
  const std::string long_line = dir.write("long_line.yaml", line_scenario(1e9));
  const Outcome line = run(dir, "simulate " + quoted(paper()) + " --scenario long_line.yaml --json");
  EXPECT_EQ(line.exit_code, 2);
  EXPECT_EQ(line.out, "");
  EXPECT_EQ(line.err, "flcgen: long_line.yaml: a run at 0.3 m/s over the path's 1e+09 m takes 333333333334 control "
                      "periods of 0.01 s, more than the limit of 1000000 (raise it with --max-steps)\n");
  const Outcome slow = run(dir, "simulate " + quoted(paper()) + " --scenario " + quoted(scenario("paper_60m")) +
                                " --speeds 1e-7 --json");
  EXPECT_EQ(slow.exit_code, 2);
  EXPECT_NE(slow.err.find("takes 60000000000 control periods of 0.01 s, more than the limit of 1000000"),
            std::string::npos)
      << slow.err;

  // The limit is per run and --max-steps moves it: 15 km at 1.2 m/s are 1250000 periods.
  dir.write("line_15km.yaml", line_scenario(15000.0));
  const Outcome refused = run(dir, "simulate " + quoted(paper()) + " --scenario line_15km.yaml --speeds 1.2 --json");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("takes 1250000 control periods"), std::string::npos) << refused.err;
  const Outcome raised =
      run(dir, "simulate " + quoted(paper()) + " --scenario line_15km.yaml --speeds 1.2 --json --max-steps 1250000");
  ASSERT_EQ(raised.exit_code, 0) << raised.err;
  EXPECT_EQ(nlohmann::json::parse(raised.out).at("speeds").at(0).at("steps"), 1250000);
  const Outcome zero = run(dir, "simulate " + quoted(paper()) + " --scenario line_15km.yaml --max-steps 0");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("--max-steps"), std::string::npos) << zero.err;

  // tune and verify check their runs the same way, before tuning or compiling anything.
  const Outcome tune = run(dir, "tune " + quoted(paper()) + " --scenario long_line.yaml -o tuned.yaml");
  EXPECT_EQ(tune.exit_code, 2);
  EXPECT_NE(tune.err.find("long_line.yaml: a run at 0.3 m/s over the path's 1e+09 m takes"), std::string::npos)
      << tune.err;
  const Outcome verify = run(dir, "verify " + quoted(paper()) + " --skip-target --scenario long_line.yaml");
  EXPECT_EQ(verify.exit_code, 2);
  EXPECT_NE(verify.err.find("long_line.yaml: a run at 0.3 m/s over the path's 1e+09 m takes"), std::string::npos)
      << verify.err;
  EXPECT_EQ(listing(dir.path()), (std::vector<std::string>{"line_15km.yaml", "long_line.yaml"}));
}

TEST(Hardening, F04_EvalRefusesAGridBeyondThePointLimit) {
  TempDir dir;
  const Outcome huge = run(dir, "eval " + quoted(paper()) + " --grid 100000 -o g.csv");
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_EQ(huge.err, "flcgen: eval: --grid 100000 on 2 inputs is 10000000000 points, more than the limit of 1000000 "
                      "(raise it with --max-points)\n");
  EXPECT_FALSE(fs::exists(dir.file("g.csv")));
  const Outcome lowered = run(dir, "eval " + quoted(paper()) + " --grid 8 --max-points 63");
  EXPECT_EQ(lowered.exit_code, 2);
  EXPECT_EQ(lowered.err, "flcgen: eval: --grid 8 on 2 inputs is 64 points, more than the limit of 63 (raise it with "
                         "--max-points)\n");
  const Outcome fits = run(dir, "eval " + quoted(paper()) + " --grid 8 --max-points 64");
  ASSERT_EQ(fits.exit_code, 0) << fits.err;
  EXPECT_EQ(test_support::lines_of(fits.out).size(), 65u);
}

// generate writes three files; the second cannot be written (a folder has its name). Before,
// the new header stayed beside the old source and model.
TEST(Hardening, F07_GenerateLeavesTheOldSetWhenAFileOfTheSetCannotBeWritten) {
  TempDir dir;
  fs::create_directory(dir.file("out"));
  dir.write("out/nv_flc.h", "old header\n");
  fs::create_directory(dir.file("out/nv_flc.c"));
  dir.write("out/nv_flc_model.hpp", "old model\n");
  dir.write("out/notes.txt", "the user's own file\n");
  const Outcome blocked = run(dir, "generate " + quoted(paper()) + " -o out");
  EXPECT_EQ(blocked.exit_code, 2);
  EXPECT_NE(blocked.err.find("out/nv_flc.c: cannot write an output over a folder"), std::string::npos) << blocked.err;
  EXPECT_EQ(read_text(dir.file("out/nv_flc.h")), "old header\n");
  EXPECT_EQ(read_text(dir.file("out/nv_flc_model.hpp")), "old model\n");
  EXPECT_TRUE(fs::is_directory(dir.file("out/nv_flc.c")));
  EXPECT_EQ(listing(dir.file("out")), (std::vector<std::string>{"notes.txt", "nv_flc.c", "nv_flc.h", "nv_flc_model.hpp"}));

  // With the folder out of the way the whole set is replaced, the user's file kept.
  fs::remove(dir.file("out/nv_flc.c"));
  const Outcome done = run(dir, "generate " + quoted(paper()) + " -q -o out");
  ASSERT_EQ(done.exit_code, 0) << done.err;
  EXPECT_NE(read_text(dir.file("out/nv_flc.h")), "old header\n");
  EXPECT_NE(read_text(dir.file("out/nv_flc_model.hpp")), "old model\n");
  EXPECT_EQ(read_text(dir.file("out/notes.txt")), "the user's own file\n");
  EXPECT_EQ(listing(dir.file("out")), (std::vector<std::string>{"notes.txt", "nv_flc.c", "nv_flc.h", "nv_flc_model.hpp"}));

  // A folder that does not exist yet appears whole, in a new parent folder too.
  const Outcome fresh = run(dir, "generate " + quoted(paper()) + " -q -o new/firmware");
  ASSERT_EQ(fresh.exit_code, 0) << fresh.err;
  EXPECT_EQ(listing(dir.file("new/firmware")), (std::vector<std::string>{"nv_flc.c", "nv_flc.h", "nv_flc_model.hpp"}));
  EXPECT_EQ(read_text(dir.file("new/firmware/nv_flc.c")), read_text(dir.file("out/nv_flc.c")));
  EXPECT_EQ(listing(dir.file("new")), (std::vector<std::string>{"firmware"}));
}

TEST(Hardening, F08_TuneWritesNothingWhenThePlotFolderCannotBeCreated) {
  TempDir dir;
  dir.write("notes.txt", "a file, not a folder\n");
  const Outcome blocked = run(dir, "tune " + quoted(paper()) + " --scenario " + quoted(scenario("paper_60m")) +
                                   " --max-evals 2 -o tuned.yaml --plot notes.txt/plots");
  EXPECT_EQ(blocked.exit_code, 2);
  EXPECT_NE(blocked.err.find("notes.txt/plots: cannot create the folder"), std::string::npos) << blocked.err;
  EXPECT_EQ(blocked.err.find("evaluations"), std::string::npos) << "refused before tuning: " << blocked.err;
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"notes.txt"});
}

TEST(Hardening, F09_AnOutputThatIsAnInputIsRefused) {
  TempDir dir;
  const std::string fis = read_text(test_support::data_path("../interop/data/valid_tipper.fis"));
  dir.write("in.fis", fis);
  const Outcome import_over = run(dir, "import in.fis -o ./in.fis");
  EXPECT_EQ(import_over.exit_code, 2);
  EXPECT_EQ(import_over.err, "flcgen: ./in.fis: is an input of this command; write the output to another file\n");
  EXPECT_EQ(read_text(dir.file("in.fis")), fis);

  const std::string spec_text = read_text(paper());
  dir.write("spec.yaml", spec_text);
  fs::create_hard_link(dir.file("spec.yaml"), dir.file("same_file.fis"));  // another name, the same inode
  const Outcome export_over = run(dir, "export spec.yaml -o same_file.fis");
  EXPECT_EQ(export_over.exit_code, 2);
  EXPECT_EQ(export_over.err, "flcgen: same_file.fis: is an input of this command; write the output to another file\n");
  const Outcome eval_over = run(dir, "eval spec.yaml --grid 3 -o spec.yaml");
  EXPECT_EQ(eval_over.exit_code, 2);
  EXPECT_EQ(read_text(dir.file("spec.yaml")), spec_text);

  dir.write("points.csv", "heading_error,velocity\n0.1,0.2\n");
  const Outcome points_over = run(dir, "eval spec.yaml --points points.csv -o points.csv");
  EXPECT_EQ(points_over.exit_code, 2);
  EXPECT_EQ(points_over.err, "flcgen: points.csv: is an input of this command; write the output to another file\n");
  EXPECT_EQ(read_text(dir.file("points.csv")), "heading_error,velocity\n0.1,0.2\n");
  fs::create_symlink("in.fis", dir.file("link.fis"));
  const Outcome symlinked = run(dir, "import in.fis -o link.fis");
  EXPECT_EQ(symlinked.exit_code, 2);
  EXPECT_EQ(symlinked.err, "flcgen: link.fis: is an input of this command; write the output to another file\n");
  EXPECT_EQ(read_text(dir.file("in.fis")), fis);
}

// A rename over a device node replaces the node (as root); a FIFO shows the same without
// privileges, so it is tried first and /dev/full only once the FIFO is refused.
TEST(Hardening, F10_AnOutputOverADeviceOrFifoIsRefused) {
  TempDir dir;
  ASSERT_EQ(mkfifo(dir.file("pipe").c_str(), 0644), 0);
  const Outcome fifo = run(dir, "eval " + quoted(paper()) + " --grid 3 -o pipe");
  EXPECT_EQ(fifo.exit_code, 2);
  EXPECT_EQ(fifo.err, "flcgen: pipe: cannot write an output over a FIFO (expected a regular file, or a path that does "
                      "not exist yet)\n");
  struct stat st;
  ASSERT_EQ(stat(dir.file("pipe").c_str(), &st), 0);
  ASSERT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced; not trying /dev/full";

  const Outcome device = run(dir, "eval " + quoted(paper()) + " --grid 3 -o /dev/full");
  EXPECT_EQ(device.exit_code, 2);
  EXPECT_EQ(device.err, "flcgen: /dev/full: cannot write an output over a character device (expected a regular file, "
                        "or a path that does not exist yet)\n");
  ASSERT_EQ(stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  const Outcome folder = run(dir, "export " + quoted(paper()) + " -o " + quoted(dir.path().string() + "/.") + " --to fis");
  EXPECT_EQ(folder.exit_code, 2);
}

TEST(Hardening, F11_AWriteErrorOnStandardOutputIsAnError) {
  TempDir dir;
  for (const std::string& args : {"eval " + quoted(paper()) + " --grid 3", "check " + quoted(paper()),
                                  "simulate " + quoted(paper()) + " --scenario " + quoted(scenario("paper_60m")),
                                  "export " + quoted(paper()) + " -o tipper.fis"}) {
    SCOPED_TRACE(args);
    const Outcome full = run(dir, args, "/dev/full");
    EXPECT_EQ(full.exit_code, 2);
    EXPECT_EQ(full.err, "flcgen: cannot write to standard output: No space left on device\n");
  }
}

// The MATLAB semantics behind this case are being fixed elsewhere; whatever a reader lets
// through, import never writes a spec that does not load back.
TEST(Hardening, F13_ImportWritesNoSpecThatDoesNotLoadBack) {
  TempDir dir;
  const std::string fis = test_support::replace_once(read_text(test_support::data_path("../interop/data/valid_tipper.fis")),
                                                     "MF2='generous':'constant',[25]", "MF2='generous':'constant',[45]");
  dir.write("tipper.fis", fis);
  // MATLAB does not bound a Sugeno output's constants by its range: the import keeps the constant
  // and writes a spec that loads back (issue 10), with MATLAB's semantics.
  const Outcome imported = run(dir, "import tipper.fis -o tipper.yaml");
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  const Outcome checked = run(dir, "check tipper.yaml");
  EXPECT_EQ(checked.exit_code, 0) << checked.err;
  EXPECT_NE(read_text(dir.file("tipper.yaml")).find("45"), std::string::npos);
  fs::remove(dir.file("tipper.yaml"));

  const std::string fcl = test_support::replace_once(read_text(test_support::data_path("../interop/data/valid_tipper.fcl")),
                                                     "DEFAULT := 0", "DEFAULT := 1e308");
  dir.write("tipper.fcl", fcl);
  const Outcome default_out = run(dir, "import tipper.fcl -o tipper.yaml");
  EXPECT_EQ(default_out.exit_code, 2);
  EXPECT_NE(default_out.err.find("so tipper.yaml is not written"), std::string::npos) << default_out.err;
  EXPECT_NE(default_out.err.find("the default 1e+308 is outside the output's range"), std::string::npos)
      << default_out.err;
  EXPECT_EQ(listing(dir.path()), (std::vector<std::string>{"tipper.fcl", "tipper.fis"}));
}

TEST(Hardening, F14_APointsFileWithAByteOrderMarkReadsAsWithout) {
  TempDir dir;
  const std::string rows = "heading_error,velocity\n0.1,0.2\n-1.0,1.1\n";
  dir.write("plain.csv", rows);
  dir.write("bom.csv", "\xEF\xBB\xBF" + rows);
  const Outcome plain = run(dir, "eval " + quoted(paper()) + " --points plain.csv");
  const Outcome bom = run(dir, "eval " + quoted(paper()) + " --points bom.csv");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(bom.exit_code, 0) << bom.err;
  EXPECT_EQ(bom.out, plain.out);
  EXPECT_EQ(test_support::lines_of(bom.out).size(), 3u);
}

TEST(Hardening, F15_AFolderAsAnInputFileIsRefusedWithItsPath) {
  TempDir dir;
  fs::create_directory(dir.file("some_dir"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"check some_dir/", "some_dir/"},
      {"eval " + quoted(paper()) + " --points some_dir", "some_dir"},
      {"simulate " + quoted(paper()) + " --scenario some_dir", "some_dir"},
      {"import some_dir --from fis -o spec.yaml", "some_dir"},
  };
  for (const auto& [args, path] : cases) {
    SCOPED_TRACE(args);
    const Outcome folder = run(dir, args);
    EXPECT_EQ(folder.exit_code, 2);
    EXPECT_EQ(folder.out, "");
    EXPECT_EQ(folder.err, path + ": is a folder; expected a file\n");
  }
}

TEST(Hardening, F17_NegativeThreadsAndSeedsAreRefusedWithAPlainMessage) {
  TempDir dir;
  const std::string simulate = "simulate " + quoted(paper()) + " --scenario " + quoted(scenario("paper_60m"));
  const std::string tune = "tune " + quoted(paper()) + " --scenario " + quoted(scenario("paper_60m")) + " -o t.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {simulate + " --threads -1", "--threads: expected a whole number from 0 (one per core) to 1024, got -1"},
      {simulate + " --seed -1", "--seed: expected a whole number from 0 to 18446744073709551615, got -1"},
      {simulate + " --seed 18446744073709551616",
       "--seed: expected a whole number from 0 to 18446744073709551615, got 18446744073709551616"},
      {tune + " --threads -1", "--threads: expected a whole number from 0 (one per core) to 1024, got -1"},
      {tune + " --seed -1", "--seed: expected a whole number from 0 to 4294967295, got -1"},
      {tune + " --max-evals -1", "--max-evals: expected a whole number from 1 to 2147483647, got -1"},
      {tune + " --max-time -1", "--max-time: expected a number of seconds >= 0, got -1"},
      {"verify " + quoted(paper()) + " --threads 1.5", "--threads: expected a whole number from 0 (one per core) to 1024, got 1.5"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const Outcome bad = run(dir, args);
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_EQ(bad.out, "");
    EXPECT_NE(bad.err.find(message), std::string::npos) << bad.err;
    EXPECT_EQ(bad.err.find("17976931348623157"), std::string::npos) << bad.err;
  }
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{});
}

TEST(Hardening, F19_ADeviceAsAnInputFileIsRefusedAtOnce) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"check /dev/zero", "/dev/zero"},
      {"eval " + quoted(paper()) + " --points /dev/zero", "/dev/zero"},
      {"simulate " + quoted(paper()) + " --scenario /dev/zero", "/dev/zero"},
      {"import /dev/zero --from fcl -o spec.yaml", "/dev/zero"},
  };
  for (const auto& [args, path] : cases) {
    SCOPED_TRACE(args);
    const Outcome device = run(dir, args);
    EXPECT_EQ(device.exit_code, 2);
    EXPECT_EQ(device.err, path + ": is a character device; expected a regular file\n");
  }
  // A pipe is an input like a file (a shell's <(...) is one), read to its end.
  ASSERT_EQ(mkfifo(dir.file("spec_pipe").c_str(), 0644), 0);
  ASSERT_EQ(std::system(("cat " + quoted(paper()) + " > " + quoted(dir.file("spec_pipe")) + " &").c_str()), 0);
  const Outcome piped = run(dir, "check spec_pipe");
  EXPECT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_NE(piped.out.find("spec_pipe: 2 inputs, 45 rules: 0 errors, 1 warnings"), std::string::npos) << piped.out;
}

TEST(Hardening, F20_ACsvCellWithANulByteOrTrailingGarbageIsAnError) {
  TempDir dir;
  struct Bad {
    std::string text;
    int line, column;
    std::string got;
  };
  const std::vector<Bad> cases = {
      {std::string("heading_error,velocity\n1\0,0.5\n", 30), 2, 1, "'1\\x00'"},
      {std::string("heading_error,velocity\n0.5,0.25\0 9\n", 35), 2, 5, "'0.25\\x00 9'"},
      {"heading_error,velocity\n0.5,0.25x\n", 2, 5, "'0.25x'"},
      {"heading_error,velocity\n0.5 1,0.25\n", 2, 1, "'0.5 1'"},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(k);
    const std::string path = dir.write("bad" + std::to_string(k) + ".csv", cases[k].text);
    const Outcome bad = run(dir, "eval " + quoted(paper()) + " --points " + quoted(path));
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_EQ(bad.out, "");
    EXPECT_EQ(bad.err, path + ":" + std::to_string(cases[k].line) + ":" + std::to_string(cases[k].column) +
                           ": expected a finite number, got " + cases[k].got + "\n");
  }
  // Spaces around a number are no garbage: "0.1, 0.2" is how people write CSV.
  dir.write("spaced.csv", "heading_error, velocity\n0.1, 0.2\n");
  const Outcome spaced = run(dir, "eval " + quoted(paper()) + " --points spaced.csv");
  EXPECT_EQ(spaced.exit_code, 0) << spaced.err;
}

}  // namespace
}  // namespace flcgen
