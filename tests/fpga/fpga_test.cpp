// The Verilog backend (docs/fpga.md): the module equals the host model bit for bit under
// Verilator (10 million vectors for the paper's controller) and Icarus Verilog, for 1, 2 and 3
// inputs, knots and uniform grids and every pipeline latency; it is lint-clean under
// verilator -Wall, reproducible, committed in generated/, and synthesizes for the iCE40.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <ostream>
#include <regex>

#include "common/sha256.hpp"
#include "emitter/verilog_emitter.hpp"
#include "fixed_point/resolved_model.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"
#include "verify/target_runner.hpp"
#include "verify/verilog_check.hpp"

namespace flcgen {
namespace {

using test_support::read_text;
using test_support::replace_once;
using test_support::run_flcgen;
using test_support::TempDir;

const std::string kTunedSpec = "tuning/nguyen_vu_2021.tuned.yaml";
const std::string kPaperSpec = "specs/nguyen_vu_2021.yaml";

struct Generated {
  Spec spec;
  ResolvedModel model;
  VerilogPipeline pipeline;
  std::vector<GeneratedFile> files;
};

Generated generate(const std::string& spec_path, int latency = 0) {
  Spec spec = load_spec(spec_path);
  ResolvedModel model = resolve_fixed_point(spec, sha256_hex(read_text(spec_path)));
  VerilogPipeline pipeline = verilog_pipeline(model, {latency});
  std::vector<GeneratedFile> files = emit_verilog_sources(model, spec, {latency});
  return {std::move(spec), std::move(model), std::move(pipeline), std::move(files)};
}

void write_all(const Generated& g, const TempDir& dir) {
  for (const GeneratedFile& file : g.files) dir.write(file.name, file.contents);
}

const std::string& module_text(const Generated& g) { return g.files.front().contents; }

void expect_clean_pass(const VerilogCheckResult& r, std::uint64_t vectors) {
  EXPECT_TRUE(r.lint_clean) << r.lint_output;
  EXPECT_EQ(r.vectors, vectors);
  EXPECT_EQ(r.mismatches, 0u) << r.first_mismatch;
  EXPECT_EQ(r.latency_errors, 0u);
  EXPECT_GT(r.idle_clocks, 0u);  // the valid handshake was exercised
  EXPECT_GE(r.iverilog_vectors, 2000u) << r.iverilog_output;  // at least: every combination of special codes
  EXPECT_EQ(r.iverilog_mismatches, 0u) << r.iverilog_output;
}

TEST(VerilogModule, PaperControllerEqualsTheHostModelOnTenMillionVectors) {
  const Generated g = generate(kTunedSpec);
  const TempDir dir;
  write_all(g, dir);
  const VerilogCheckResult r = run_verilog_check(g.model, g.pipeline, dir.path().string(), 10'000'000, 2000);
  expect_clean_pass(r, 10'000'000);
  EXPECT_EQ(r.latency, 6);
  RecordProperty("verilator_run_seconds", std::to_string(r.run_seconds));
}

TEST(VerilogModule, PaperControllerAtFourClocksEqualsTheHostModelOnTenMillionVectors) {
  const Generated g = generate(kTunedSpec, 4);
  const TempDir dir;
  write_all(g, dir);
  const VerilogCheckResult r = run_verilog_check(g.model, g.pipeline, dir.path().string(), 10'000'000, 2000);
  expect_clean_pass(r, 10'000'000);
  EXPECT_EQ(r.latency, 4);
}

// The other controllers and pipeline depths, a million vectors each.
struct Case {
  std::string spec;
  int latency;  // 0: every stage registered
};
void PrintTo(const Case& c, std::ostream* out) { *out << c.spec << " at latency " << c.latency; }
class VerilogCases : public ::testing::TestWithParam<Case> {};

TEST_P(VerilogCases, EqualTheHostModelOnAMillionVectors) {
  const Generated g = generate(GetParam().spec, GetParam().latency);
  const TempDir dir;
  write_all(g, dir);
  const VerilogCheckResult r = run_verilog_check(g.model, g.pipeline, dir.path().string(), 1'000'000, 2000);
  expect_clean_pass(r, 1'000'000);
  EXPECT_EQ(r.latency, g.pipeline.latency);
}

INSTANTIATE_TEST_SUITE_P(Specs, VerilogCases,
                         ::testing::Values(Case{kPaperSpec, 0}, Case{kTunedSpec, 2},
                                           Case{"specs/examples/three_input_cross_track.yaml", 4},
                                           Case{"tests/fpga/specs/one_input_knots.yaml", 0},
                                           Case{"tests/fpga/specs/one_input_uniform.yaml", 3},
                                           Case{"tests/fpga/specs/two_input_uniform.yaml", 0}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           std::string name = std::filesystem::path(param_info.param.spec).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name + "_latency" + std::to_string(param_info.param.latency);
                         });

// The checks can fail: a module whose first-axis rounding is one LSB short disagrees.
TEST(VerilogModule, AWrongRoundingIsCaught) {
  Generated g = generate(kTunedSpec);
  g.files.front().contents = replace_once(module_text(g), "+ 49'sd4294967296;", "+ 49'sd4294967295;");
  const TempDir dir;
  write_all(g, dir);
  const VerilogCheckResult r = run_verilog_check(g.model, g.pipeline, dir.path().string(), 100'000, 0);
  EXPECT_TRUE(r.lint_clean);
  EXPECT_GT(r.mismatches, 0u);
}

TEST(VerilogModule, PipelineIsDocumentedAndBounded) {
  const Generated deepest = generate(kTunedSpec);
  EXPECT_EQ(deepest.pipeline.min_latency, 2);
  EXPECT_EQ(deepest.pipeline.max_latency, 6);
  EXPECT_NE(module_text(deepest).find("a latency of 6 clocks"), std::string::npos);
  EXPECT_NE(module_text(deepest).find("locate | fraction | blend velocity | blend heading_error | wheel products | kinematics"),
            std::string::npos);
  const Generated four = generate(kTunedSpec, 4);
  EXPECT_NE(module_text(four).find("a latency of 4 clocks"), std::string::npos);
  EXPECT_NE(module_text(four).find("locate + fraction | blend velocity | blend heading_error | wheel products + kinematics"),
            std::string::npos);
  EXPECT_THROW(generate(kTunedSpec, 1), std::invalid_argument);
  EXPECT_THROW(generate(kTunedSpec, 7), std::invalid_argument);
  EXPECT_EQ(generate("specs/examples/three_input_cross_track.yaml").pipeline.max_latency, 7);
  EXPECT_EQ(generate("tests/fpga/specs/one_input_knots.yaml").pipeline.max_latency, 5);
}

TEST(VerilogModule, IsByteIdenticalRunToRunAndNamesItsSource) {
  const Generated first = generate(kTunedSpec), second = generate(kTunedSpec);
  ASSERT_EQ(first.files.size(), 2u);
  EXPECT_EQ(first.files[0].name, "nv_flc.v");
  EXPECT_EQ(first.files[1].name, "nv_flc_model.hpp");
  for (size_t i = 0; i < first.files.size(); ++i) EXPECT_EQ(first.files[i].contents, second.files[i].contents);
  const std::string& v = module_text(first);
  EXPECT_FALSE(std::regex_search(v, std::regex("20[0-9][0-9]-[01][0-9]-[0-3][0-9]|[0-2][0-9]:[0-5][0-9]:[0-5][0-9]")));
  EXPECT_NE(v.find("Generated by flcgen " FLCGEN_VERSION " from " + kTunedSpec + " (sha256 " + first.model.spec_sha256 + ")"),
            std::string::npos);
  // Verilog-2005 and no vendor primitives: nothing instantiated but plain logic.
  EXPECT_EQ(v.find("SB_"), std::string::npos);
  EXPECT_EQ(v.find("always_ff"), std::string::npos);
  EXPECT_EQ(v.find("logic "), std::string::npos);
}

TEST(CommittedModule, RegeneratesByteForByte) {
  const Generated g = generate(kTunedSpec);
  for (const GeneratedFile& file : g.files)
    EXPECT_EQ(file.contents, read_text("generated/nguyen_vu_2021/" + file.name))
        << "generated/nguyen_vu_2021/" << file.name << " is stale: run build/flcgen generate " << kTunedSpec
        << " --target verilog -o generated/nguyen_vu_2021";
}

// One quick synthesis: yosys maps the module to iCE40 cells, with no latch, within the HX8K.
TEST(VerilogModule, SynthesizesForTheIce40WithoutLatches) {
  const Generated g = generate(kTunedSpec);
  const TempDir dir;
  write_all(g, dir);
  const verify::CommandResult synth = verify::run_command(
      {"yosys", "-q", "-l", "yosys.log", "-p", "synth_ice40 -top nv_flc; select -assert-none t:$dlatch t:SB_DFFN*; stat", "nv_flc.v"},
      dir.path(), std::chrono::minutes(5));
  ASSERT_EQ(synth.exit_status, 0) << synth.output;
  const std::string log = read_text(dir.file("yosys.log"));
  std::smatch luts;
  ASSERT_TRUE(std::regex_search(log, luts, std::regex("SB_LUT4 +([0-9]+)")));
  EXPECT_GT(std::stoi(luts[1]), 500);
  EXPECT_LT(std::stoi(luts[1]), 7680);  // the HX8K's logic cells
}

TEST(VerilogCli, GenerateWritesTheModuleAndModelAndRefusesBadLatencies) {
  const TempDir dir;
  const std::string spec = std::string(FLCGEN_SOURCE_DIR) + "/" + kTunedSpec;
  const auto ok = run_flcgen(dir, "generate " + spec + " --target verilog --latency 4 -o out");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.err.find("latency 4 clocks"), std::string::npos) << ok.err;
  EXPECT_NE(read_text(dir.file("out/nv_flc.v")).find("a latency of 4 clocks"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/nv_flc_model.hpp")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/nv_flc.c")));

  const auto deep = run_flcgen(dir, "generate " + spec + " --target verilog --latency 9 -o bad");
  EXPECT_EQ(deep.exit_code, 2);
  EXPECT_NE(deep.err.find("--latency 9 is outside 2 to 6"), std::string::npos) << deep.err;
  const auto c_latency = run_flcgen(dir, "generate " + spec + " --latency 4 -o bad");
  EXPECT_EQ(c_latency.exit_code, 2);
  EXPECT_NE(c_latency.err.find("--target verilog only"), std::string::npos) << c_latency.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad")));
  const auto target = run_flcgen(dir, "generate " + spec + " --target vhdl -o bad");
  EXPECT_EQ(target.exit_code, 2);
}

}  // namespace
}  // namespace flcgen
