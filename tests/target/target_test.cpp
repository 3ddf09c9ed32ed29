// The generated controller on the Cortex-M4F: run under QEMU mps2-an386 over a million vectors
// and compared bit for bit with the host model (flcgen::FixedController), linked and run for the
// STM32F405 map (netduinoplus2), sized, and its instructions counted in Unicorn; and the float
// baseline against flcgen::Engine, on the host and on the target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <set>

#include "common/sha256.hpp"
#include "emitter/c_emitter.hpp"
#include "emitter/float_baseline.hpp"
#include "fixed_point/resolved_model.hpp"
#include "fuzzy/engine.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"
#include "verify/instruction_count.hpp"
#include "verify/target_runner.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;
using verify::CallArguments;
using verify::InputVector;
using verify::OutputVector;

bool tool_runs(const std::string& program) {
  try {
    return verify::run_command({program, "--version"}, {}, std::chrono::seconds(30)).exit_status == 0;
  } catch (const verify::TargetError&) {
    return false;
  }
}

#define REQUIRE_TARGET_TOOLS()                                                                      \
  do {                                                                                              \
    if (!tool_runs("arm-none-eabi-gcc") || !tool_runs("qemu-system-arm"))                           \
      GTEST_SKIP() << "arm-none-eabi-gcc or qemu-system-arm missing: run scripts/setup.sh";         \
  } while (0)

// A spec generated into a private folder: the fixed-point sources and the float baseline.
struct Generated {
  TempDir dir;
  Spec spec;
  ResolvedModel model;

  explicit Generated(const std::string& spec_path) : spec(load_spec(spec_path)) {
    const std::string sha = sha256_hex(test_support::read_text(spec_path));
    model = resolve_fixed_point(spec, sha);
    for (const GeneratedFile& file : emit_c_sources(model, spec)) dir.write(file.name, file.contents);
    for (const GeneratedFile& file : emit_float_baseline(spec, sha)) dir.write(file.name, file.contents);
  }
  verify::TargetJob job() const { return verify::target_job(model, dir.path()); }
};

const Generated& paper() {
  static const Generated generated(test_support::paper_spec_path());
  return generated;
}

std::string describe(const verify::MismatchReport& report) {
  std::string text;
  for (const verify::Mismatch& m : report.first) {
    text += "vector " + std::to_string(m.index) + " (" + std::to_string(m.input[0]) + ", " + std::to_string(m.input[1]) +
            ", " + std::to_string(m.input[2]) + ", " + std::to_string(m.input[3]) + "): target " +
            std::to_string(m.target[0]) + "/" + std::to_string(m.target[1]) + "/" + std::to_string(m.target[2]) +
            ", model " + std::to_string(m.model[0]) + "/" + std::to_string(m.model[1]) + "/" +
            std::to_string(m.model[2]) + "\n";
  }
  return text;
}

TEST(TargetVectors, HoldEveryKnotItsNeighboursTheLimitsAndTheInt16Extremes) {
  const ResolvedModel& model = paper().model;
  const std::vector<InputVector> vectors = verify::verification_vectors(model, 1'000'000);
  ASSERT_GE(vectors.size(), 1'000'000u);
  for (size_t a = 0; a < model.axes.size(); ++a) {
    std::set<int> seen;
    for (const InputVector& v : vectors) seen.insert(v[a]);
    const FixedAxis& axis = model.axes[a];
    for (const std::int32_t knot : axis.knots)
      for (int d = -1; d <= 1; ++d) EXPECT_TRUE(seen.count(knot + d)) << axis.name << " code " << knot + d;
    for (const int code : {-32768, 32767, axis.min_code - 1, axis.min_code, axis.max_code, axis.max_code + 1})
      EXPECT_TRUE(seen.count(code)) << axis.name << " code " << code;
  }
}

TEST(TargetQemu, Mps2An386MatchesTheHostModelOnAMillionVectors) {
  REQUIRE_TARGET_TOOLS();
  const ResolvedModel& model = paper().model;
  verify::TargetJob job = paper().job();
  job.vectors = verify::verification_vectors(model, 1'000'000);
  const verify::TargetResult run = verify::run_on_qemu(job);
  ASSERT_EQ(run.outputs.size(), job.vectors.size());
  EXPECT_EQ(run.exit_status, 0);
  const verify::MismatchReport report = verify::compare_with_model(model, job.vectors, run.outputs);
  EXPECT_EQ(report.compared, job.vectors.size());
  EXPECT_EQ(report.mismatches, 0u) << describe(report);
  EXPECT_LT(run.run_seconds, 60.0);
  EXPECT_NE(run.compile_command.find("-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -std=c99 -Wall "
                                     "-Wextra -Wconversion -Werror -pedantic"),
            std::string::npos)
      << run.compile_command;
  std::cout << "qemu mps2-an386: " << run.outputs.size() << " vectors in " << run.run_seconds << " s ("
            << run.vectors_per_second() << " vectors/s), " << report.mismatches << " mismatches\n"
            << run.qemu_command << "\n";
  RecordProperty("vectors_per_second", std::to_string(run.vectors_per_second()));
}

TEST(TargetQemu, Netduinoplus2LinksInTheStm32F405MapAndRuns) {
  REQUIRE_TARGET_TOOLS();
  verify::TargetJob job = paper().job();
  job.vectors = verify::verification_vectors(paper().model, 5000, 7);
  const verify::LinkCheckResult check = verify::link_check(job, verify::kNetduinoPlus2, 5000);
  EXPECT_GT(check.image.flash, 0u);
  EXPECT_LE(check.image.flash, 1024u * 1024u);
  EXPECT_LE(check.image.ram, 128u * 1024u);
  ASSERT_EQ(check.vectors_run, job.vectors.size());
  const verify::MismatchReport report = verify::compare_with_model(paper().model, job.vectors, check.run.outputs);
  EXPECT_EQ(report.mismatches, 0u) << describe(report);
  std::cout << "netduinoplus2 image: " << check.image.flash << " bytes flash, " << check.image.ram << " bytes RAM\n";
}

TEST(TargetQemu, ThreeInputsAndASeparateVelocityRunThroughTheSameHarness) {
  REQUIRE_TARGET_TOOLS();
  // Three inputs, velocity among them.
  const Generated three(FLCGEN_SOURCE_DIR "/specs/examples/three_input_cross_track.yaml");
  // One input, so the step takes linear_velocity_q separately, and another prefix.
  TempDir scratch;
  const std::string one_input_spec = scratch.write("one_input.yaml", R"(flcgen: 1
name: one_input_separate_velocity
prefix: oisv
description: Omega from heading error alone; the velocity reaches the kinematics as its own argument
inputs:
  - name: heading_error
    unit: rad
    role: heading_error
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      partition:
        names: [NB, NS, ZE, PS, PB]
        peaks: [-1.2, -0.5, 0.0, 0.5, 1.2]
output:
  name: omega
  unit: rad/s
  type: constant
  range: [-3.0, 3.0]
  default: 0.0
  terms: {NB: -3.0, NS: -1.0, ZE: 0.0, PS: 1.0, PB: 3.0}
inference:
  and: product
  defuzzification: weighted_average
rules:
  list:
    - {if: {heading_error: NB}, then: PB}
    - {if: {heading_error: NS}, then: PS}
    - {if: {heading_error: ZE}, then: ZE}
    - {if: {heading_error: PS}, then: NS}
    - {if: {heading_error: PB}, then: NB}
conventions:
  heading_error: robot_minus_target
  omega: clockwise_positive
robot:
  wheel_radius_m: 0.05
  track_width_m: 0.30
  wheel_speed_limit_radps: 20.0
control_period_s: 0.01
guidance:
  lookahead_time_s: 0.5
  lookahead_distance_m: 0.0
)");
  const Generated one(one_input_spec);
  ASSERT_EQ(one.model.kinematics.velocity_axis, -1);
  for (const Generated* generated : {&three, &one}) {
    verify::TargetJob job = generated->job();
    job.vectors = verify::verification_vectors(generated->model, 200'000, 3);
    const verify::TargetResult run = verify::run_on_qemu(job);
    const verify::MismatchReport report = verify::compare_with_model(generated->model, job.vectors, run.outputs);
    EXPECT_EQ(report.compared, job.vectors.size());
    EXPECT_EQ(report.mismatches, 0u) << generated->model.prefix << ":\n" << describe(report);
  }
}

TEST(TargetSize, ControllerObjectHoldsItsTablesAndNeedsABoundedStack) {
  REQUIRE_TARGET_TOOLS();
  const ResolvedModel& model = paper().model;
  const verify::ObjectSize size = verify::controller_size(paper().job());
  std::uint64_t const_bytes = model.table_bytes();
  for (const FixedAxis& axis : model.axes)
    const_bytes += axis.knots.size() * 2 + axis.reciprocals.size() * 4 + axis.cell_of_bin.size();
  EXPECT_GE(size.rodata, const_bytes);
  EXPECT_LT(size.rodata, const_bytes + 16);  // alignment padding only
  EXPECT_GT(size.text, 100u);
  EXPECT_EQ(size.data, 0u);  // no mutable state
  EXPECT_EQ(size.bss, 0u);
  EXPECT_TRUE(size.stack_bounded);
  EXPECT_GT(size.stack_bytes, 0);
  EXPECT_LE(size.stack_bytes, 64);
  std::cout << "nv_flc.o: text " << size.text << ", rodata " << size.rodata << ", data " << size.data << ", bss "
            << size.bss << " bytes; nv_flc_step stack " << size.stack_bytes << " bytes\n";
}

void print(const verify::InstructionReport& r) {
  std::cout << r.function << ": " << r.calls << " calls, instructions min/median/max " << r.instructions.min << "/"
            << r.instructions.median << "/" << r.instructions.max;
  if (r.cycles) std::cout << ", estimated cycles " << r.cycles->min << "/" << r.cycles->median << "/" << r.cycles->max;
  std::cout << "\n  ";
  for (const auto& [mnemonic, count] : r.family_histogram) std::cout << mnemonic << " " << count << "  ";
  std::cout << "\n  (" << r.timing_assumptions << ")\n";
}

TEST(TargetInstructions, LookupStepCountIsPositiveRepeatableAndItsOutputsMatchTheModel) {
  REQUIRE_TARGET_TOOLS();
  const ResolvedModel& model = paper().model;
  TempDir build;
  const auto elf = verify::build_function_elf({paper().dir.path() / "nv_flc.c"}, "nv_flc_step", build.path());
  const std::vector<InputVector> vectors = verify::verification_vectors(model, 3000, 11);
  const auto calls = verify::step_calls(model, vectors);
  const verify::InstructionReport first = verify::count_instructions(elf, "nv_flc_step", calls);
  const verify::InstructionReport second = verify::count_instructions(elf, "nv_flc_step", calls);
  EXPECT_EQ(first.calls, calls.size());
  EXPECT_GT(first.instructions.min, 10u);
  EXPECT_LT(first.instructions.max, 200u);
  EXPECT_EQ(first.per_call_instructions, second.per_call_instructions);
  EXPECT_TRUE(first.unknown_mnemonics.empty()) << first.unknown_mnemonics.begin()->first;
  ASSERT_TRUE(first.cycles.has_value());
  EXPECT_GE(first.cycles->min, first.instructions.min);
  EXPECT_EQ(first.per_call_cycles, second.per_call_cycles);
  // What Unicorn computed is what the model computes.
  const FixedController controller(model);
  for (size_t i = 0; i < vectors.size(); ++i) {
    OutputVector got;
    std::memcpy(got.data(), first.outputs[i].data(), sizeof got);
    const fixed::Output want = controller.step(vectors[i].data());
    ASSERT_EQ(got, (OutputVector{want.omega, want.wheel_left, want.wheel_right})) << "vector " << i;
  }
  print(first);
  RecordProperty("nv_flc_step_instructions_median", std::to_string(first.instructions.median));
}

// An IT block whose instructions pass or fail: each still issues (1 cycle when it fails), a
// failed load does not pipeline the store behind it, and BX LR costs 1 + P.
TEST(TargetInstructions, IfThenBlocksCountEveryInstructionWhetherItsConditionPassesOrNot) {
  REQUIRE_TARGET_TOOLS();
  TempDir build;
  build.write("it_probe.c", R"(typedef int it_probe_file_is_not_empty;
__asm__(".syntax unified\n.thumb\n.text\n.global it_probe\n.type it_probe, %function\n.thumb_func\n"
        "it_probe:\n"
        "  cmp r0, #0\n"
        "  itt eq\n"
        "  ldreq r3, [r1]\n"
        "  addeq r3, r3, #1\n"
        "  str r3, [r1]\n"
        "  bx lr\n"
        ".size it_probe, .-it_probe\n");
)");
  const auto elf = verify::build_function_elf({build.path() / "it_probe.c"}, "it_probe", build.path() / "out");
  const verify::InstructionReport r = verify::count_instructions(elf, "it_probe", {{{0}, {}}, {{1}, {}}});
  EXPECT_EQ(r.per_call_instructions, (std::vector<std::uint64_t>{6, 6}));
  // cmp 1, itt 1, ldreq 2 or 1 (failed), addeq 1, str 2, bx lr 1 + 2.
  EXPECT_EQ(r.per_call_cycles, (std::vector<std::uint64_t>{10, 9}));
  EXPECT_EQ(r.outputs[0][0], 1);  // the block ran: 0 + 1
  EXPECT_EQ(r.outputs[1][0], 0);  // it did not: r3 stayed 0
}

// The float baseline compiled for the host (strict flags, -Wdouble-promotion), run over points.
std::vector<std::array<float, 3>> run_float_baseline_on_host(const TempDir& work, const Generated& generated,
                                                             const std::vector<std::array<float, 4>>& points) {
  const std::string prefix = generated.model.prefix;
  const size_t n = generated.spec.inputs.size();
  std::string arguments;
  for (size_t a = 0; a < n; ++a) arguments += "p[" + std::to_string(a) + "], ";
  if (generated.spec.input_with_role(InputRole::kVelocity) < 0) arguments += "p[" + std::to_string(n) + "], ";
  const std::string driver = "#include <stdio.h>\n#include \"" + prefix + "_flc_float.h\"\n" +
                             "int main(int argc, char **argv)\n{\n  float p[4];\n  FILE *in, *out;\n"
                             "  if (argc != 3) return 2;\n  in = fopen(argv[1], \"rb\");\n  out = fopen(argv[2], \"wb\");\n"
                             "  if (in == NULL || out == NULL) return 3;\n"
                             "  while (fread(p, sizeof p, 1, in) == 1) {\n    " +
                             prefix + "_flc_float_output_t r;\n    " + prefix + "_flc_float_step(" + arguments +
                             "&r);\n    if (fwrite(&r, sizeof r, 1, out) != 1) return 4;\n  }\n"
                             "  fclose(in);\n  return fclose(out) == 0 ? 0 : 4;\n}\n";
  work.write("driver.c", driver);
  const auto compiled = verify::run_command({"cc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Wconversion",
                                             "-Wdouble-promotion", "-Werror", "-O2", "-I", generated.dir.path().string(),
                                             work.file("driver.c"), (generated.dir.path() / (prefix + "_flc_float.c")).string(),
                                             "-o", work.file("driver")});
  EXPECT_EQ(compiled.exit_status, 0) << compiled.command << "\n" << compiled.output;
  std::string bytes(points.size() * sizeof(points[0]), '\0');
  std::memcpy(bytes.data(), points.data(), bytes.size());
  work.write("points.bin", bytes);
  const auto ran = verify::run_command({work.file("driver"), work.file("points.bin"), work.file("results.bin")});
  EXPECT_EQ(ran.exit_status, 0) << ran.output;
  const std::string results = test_support::read_text(work.file("results.bin"));
  std::vector<std::array<float, 3>> out(results.size() / sizeof(std::array<float, 3>));
  std::memcpy(out.data(), results.data(), out.size() * sizeof(out[0]));
  return out;
}

std::vector<std::array<float, 4>> grid_over(const Spec& spec, int steps) {
  std::vector<std::array<float, 4>> points;
  const InputVariable &a = spec.inputs[0], &b = spec.inputs[1];
  // 5 % beyond each range, so the clamps are exercised too.
  const double a_margin = 0.05 * (a.max - a.min), b_margin = 0.05 * (b.max - b.min);
  for (int i = 0; i <= steps; ++i)
    for (int j = 0; j <= steps; ++j)
      points.push_back({static_cast<float>(a.min - a_margin + (a.max - a.min + 2 * a_margin) * i / steps),
                        static_cast<float>(b.min - b_margin + (b.max - b.min + 2 * b_margin) * j / steps), 0.0f, 0.0f});
  return points;
}

// omega and the wheel speeds in double, from flcgen::Engine and the kinematics of the spec.
std::array<double, 3> reference(const Spec& spec, const Engine& engine, const std::array<float, 4>& p) {
  const double x[2] = {static_cast<double>(p[0]), static_cast<double>(p[1])};
  const double omega = std::clamp(engine.evaluate(x), spec.outputs[0].min, spec.outputs[0].max);
  const double v = static_cast<double>(p[static_cast<size_t>(spec.input_with_role(InputRole::kVelocity))]);
  const double turn = omega * spec.robot->track_width_m / (2 * spec.robot->wheel_radius_m);
  const double limit = spec.robot->wheel_speed_limit_radps;
  return {omega, std::clamp(v / spec.robot->wheel_radius_m - turn, -limit, limit),
          std::clamp(v / spec.robot->wheel_radius_m + turn, -limit, limit)};
}

TEST(FloatBaseline, AgreesWithTheEngineWithin1e4RadPerSecondOnTheHost) {
  const Generated& generated = paper();
  const Engine engine(generated.spec);
  TempDir work;
  const auto points = grid_over(generated.spec, 200);
  const auto results = run_float_baseline_on_host(work, generated, points);
  ASSERT_EQ(results.size(), points.size());
  double worst_omega = 0, worst_wheel = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const std::array<double, 3> want = reference(generated.spec, engine, points[i]);
    const auto error = [&](size_t k) { return std::abs(static_cast<double>(results[i][k]) - want[k]); };
    worst_omega = std::max(worst_omega, error(0));
    worst_wheel = std::max({worst_wheel, error(1), error(2)});
  }
  EXPECT_LE(worst_omega, 1e-4);
  EXPECT_LE(worst_wheel, 1e-3);  // 30 rad/s in float: one ulp is 2e-6
  std::cout << "float baseline vs engine on " << points.size() << " points: max |omega error| " << worst_omega
            << " rad/s, max |wheel error| " << worst_wheel << " rad/s\n";
}

TEST(FloatBaseline, RendersFloatLiteralsOnly) {
  EXPECT_EQ(float_literal(5.0), "5.0f");
  EXPECT_EQ(float_literal(-1.2), "-1.2f");
  EXPECT_EQ(float_literal(0.0), "0.0f");
  EXPECT_EQ(float_literal(3.141592653589793), "3.1415927f");
  EXPECT_EQ(float_literal(1e-7), "1e-07f");
  const std::vector<GeneratedFile> files = emit_float_baseline(paper().spec, "0");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].name, "nv_flc_float.h");
  EXPECT_EQ(files[1].name, "nv_flc_float.c");
  EXPECT_NE(files[0].contents.find("void nv_flc_float_step(float heading_error, float velocity, nv_flc_float_output_t *out);"),
            std::string::npos);
  // 45 rules, each one weight, one product, two sums.
  size_t rules = 0;
  const std::string& source = files[1].contents;
  for (size_t at = source.find("\n  weight = "); at != std::string::npos; at = source.find("\n  weight = ", at + 1)) ++rules;
  EXPECT_EQ(rules, paper().spec.rules.size());
}

TEST(FloatBaseline, CompilesForTheTargetAndItsInstructionsAreCounted) {
  REQUIRE_TARGET_TOOLS();
  const Generated& generated = paper();
  const Engine engine(generated.spec);
  TempDir build;
  const auto elf = verify::build_function_elf({generated.dir.path() / "nv_flc_float.c"}, "nv_flc_float_step",
                                              build.path(), {"-Wdouble-promotion"});
  // Every exported symbol carries the prefix: the helpers are static.
  const auto symbols = verify::run_command({"arm-none-eabi-nm", "-g", "--defined-only", (build.path() / "nv_flc_float.o").string()});
  ASSERT_EQ(symbols.exit_status, 0) << symbols.output;
  EXPECT_EQ(symbols.output, "00000000 T nv_flc_float_step\n");
  const auto points = grid_over(generated.spec, 40);
  std::vector<CallArguments> calls;
  for (const auto& p : points) calls.push_back({{}, {p[0], p[1]}});
  const verify::InstructionReport report = verify::count_instructions(elf, "nv_flc_float_step", calls);
  EXPECT_TRUE(report.unknown_mnemonics.empty()) << report.unknown_mnemonics.begin()->first;
  ASSERT_TRUE(report.cycles.has_value());
  EXPECT_GT(report.instructions.min, 100u);
  EXPECT_GT(report.family_histogram.count("vdiv"), 0u);
  for (size_t i = 0; i < points.size(); ++i) {
    float got[3];
    std::memcpy(got, report.outputs[i].data(), sizeof got);
    EXPECT_NEAR(got[0], reference(generated.spec, engine, points[i])[0], 1e-4) << "point " << i;
  }
  // The LUT step beats it: the comparison flcgen verify reports.
  const auto lut_elf = verify::build_function_elf({generated.dir.path() / "nv_flc.c"}, "nv_flc_step", build.path() / "lut");
  const auto lut = verify::count_instructions(lut_elf, "nv_flc_step",
                                              verify::step_calls(generated.model, verify::verification_vectors(generated.model, 1000, 5)));
  EXPECT_LT(lut.instructions.max, report.instructions.min);
  // The same vectors as real values: the call lists flcgen verify builds.
  const auto vectors = verify::verification_vectors(generated.model, 500, 9);
  const auto same_points = verify::count_instructions(elf, "nv_flc_float_step", verify::float_step_calls(generated.model, vectors));
  EXPECT_EQ(same_points.calls, vectors.size());
  EXPECT_TRUE(same_points.cycles.has_value());
  const verify::ObjectSize size = verify::object_size(generated.dir.path() / "nv_flc_float.c", "nv_flc_float_step",
                                                      {"-Wdouble-promotion"});
  EXPECT_GT(size.text, 1000u);
  EXPECT_EQ(size.data + size.bss, 0u);
  EXPECT_TRUE(size.stack_bounded);
  print(report);
  std::cout << "nv_flc_float.o: text " << size.text << ", rodata " << size.rodata << " bytes; stack " << size.stack_bytes
            << " bytes\n";
  RecordProperty("nv_flc_float_step_instructions_median", std::to_string(report.instructions.median));
}

}  // namespace
}  // namespace flcgen
