// `flcgen import` and `flcgen export`: formats from extensions or --from/--to, roles, exit codes,
// and nothing written on an error.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "interop/interop.hpp"
#include "interop_cases.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::read_text;
using test_support::run_flcgen;
using test_support::TempDir;

std::string quoted(const std::string& path) { return "'" + path + "'"; }

std::vector<std::string> files_in(const TempDir& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    const std::string name = entry.path().filename().string();
    if (name != "stdout.txt" && name != "stderr.txt") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ExportCommand, WritesTheFormatOfTheExtension) {
  TempDir dir;
  const Spec paper = load_spec(test_support::paper_spec_path());
  for (interop::Format format : {interop::Format::kFis, interop::Format::kFll, interop::Format::kFcl}) {
    const std::string name = std::string("paper.") + interop::format_name(format);
    const auto run = run_flcgen(dir, "export " + quoted(test_support::paper_spec_path()) + " -o " + name);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(read_text(dir.file(name)), interop::export_text(paper, format));
  }
  const auto run = run_flcgen(dir, "export " + quoted(test_support::paper_spec_path()) + " --to fcl -o paper.txt");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_text(dir.file("paper.txt")), interop::export_text(paper, interop::Format::kFcl));
}

TEST(ExportCommand, UnknownExtensionIsBadInputAndWritesNothing) {
  TempDir dir;
  const auto run = run_flcgen(dir, "export " + quoted(test_support::paper_spec_path()) + " -o paper.txt");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "paper.txt: cannot tell the format from the file name; expected a .fis, .fll or .fcl extension "
                     "(or say which with --from / --to)\n");
  EXPECT_TRUE(files_in(dir).empty());
  const auto bad_to = run_flcgen(dir, "export " + quoted(test_support::paper_spec_path()) + " --to yaml -o paper.fis");
  EXPECT_EQ(bad_to.exit_code, 2);
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(ExportCommand, WhatTheFormatCannotSayIsBadInputAndWritesNothing) {
  TempDir dir;
  Spec spec = interop_test::mamdani_spec(Defuzzifier::kCentroid, SNorm::kMaximum, /*endpoints=*/false);
  spec.source_path = "built";
  dir.write("mamdani.yaml", interop::spec_to_yaml(spec));
  const auto run = run_flcgen(dir, "export mamdani.yaml -o mamdani.fis");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("mamdani.yaml:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(": output 'y': MATLAB and Octave sample a Mamdani output at 101 points, both ends included, "
                         "and the spec samples 100 midpoints; expected resolution: 101 and sampling: endpoints"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"mamdani.yaml"});
  EXPECT_EQ(run_flcgen(dir, "export mamdani.yaml -o mamdani.fll").exit_code, 0);
}

TEST(ImportCommand, RolesMakeTheImportedSpecSimulatable) {
  TempDir dir;
  run_flcgen(dir, "export " + quoted(test_support::paper_spec_path()) + " -o paper.fll");
  const auto run =
      run_flcgen(dir, "import paper.fll -o paper.yaml --role heading_error=heading_error --role velocity=velocity");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "paper.fll: 2 inputs, 1 output, 45 rules (fuzzylite semantics) -> paper.yaml\n");
  const Spec imported = load_spec(dir.file("paper.yaml"));
  EXPECT_EQ(imported.input_with_role(InputRole::kHeadingError), 0);
  EXPECT_EQ(imported.input_with_role(InputRole::kVelocity), 1);
  EXPECT_NE(read_text(dir.file("paper.yaml")).find("# The robot and the look-ahead below come from no source file"),
            std::string::npos);
  const auto check = run_flcgen(dir, "check paper.yaml");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  const auto simulate = run_flcgen(dir, "simulate paper.yaml --scenario " +
                                            quoted(test_support::scenario_path("paper_60m")) + " --speeds 0.6 --json");
  EXPECT_EQ(simulate.exit_code, 0) << simulate.err;
  const auto eval = run_flcgen(dir, "eval paper.yaml --grid 3");
  EXPECT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(eval.out, run_flcgen(dir, "eval " + quoted(test_support::paper_spec_path()) + " --grid 3").out);
}

TEST(ImportCommand, FormatFromOptionAndMamdaniFcl) {
  TempDir dir;
  std::filesystem::copy_file(FLCGEN_SOURCE_DIR "/tests/interop/data/valid_tipper.fcl", dir.file("tipper.txt"));
  const auto run = run_flcgen(dir, "import tipper.txt --from fcl -o tipper.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Spec spec = load_spec(dir.file("tipper.yaml"));
  EXPECT_EQ(spec.outputs[0].kind, OutputKind::kMamdani);
  EXPECT_EQ(spec.rules.size(), 3u);
  EXPECT_EQ(flat_antecedent(spec.rules[0], spec.inputs.size())->connective, FlatAntecedent::Connective::kOr);
  const auto no_format = run_flcgen(dir, "import tipper.txt -o again.yaml");
  EXPECT_EQ(no_format.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("again.yaml")));
}

TEST(ImportCommand, BadRolesAreBadInputAndWriteNothing) {
  TempDir dir;
  run_flcgen(dir, "export " + quoted(test_support::paper_spec_path()) + " -o paper.fll");
  const auto unknown = run_flcgen(dir, "import paper.fll -o out.yaml --role speed=velocity");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err, "flcgen: --role speed=velocity: the controller has no input 'speed'; expected one of heading_error, "
                         "velocity\n");
  const auto bad_role = run_flcgen(dir, "import paper.fll -o out.yaml --role velocity=speed");
  EXPECT_EQ(bad_role.exit_code, 2);
  EXPECT_EQ(bad_role.err, "flcgen: --role velocity=speed: expected NAME=heading_error or NAME=velocity\n");
  const auto twice = run_flcgen(dir, "import paper.fll -o out.yaml --role velocity=velocity --role heading_error=velocity");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"paper.fll"});
}

}  // namespace
}  // namespace flcgen
