#include "verify/verilog_check.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "emitter/template_render.hpp"
#include "verify/target_runner.hpp"
#include "verify/toolchain.hpp"

namespace flcgen {
namespace {

std::string joined_codes(const std::vector<std::int16_t>& codes) {
  std::string out;
  for (size_t i = 0; i < codes.size(); ++i) out += (i ? ", " : "") + std::to_string(codes[i]);
  return out;
}

std::string hex16(std::int32_t code) {
  char text[8];
  std::snprintf(text, sizeof text, "%04x", static_cast<unsigned>(code) & 0xffffu);
  return text;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The Verilator harness: the module against the host model, `vectors` of them.
void build_and_run_verilator(const ResolvedModel& model, const VerilogPipeline& pipeline, const std::string& dir,
                             std::uint64_t vectors, VerilogCheckResult& result) {
  const bool separate_velocity = model.kinematics.velocity_axis < 0;
  std::map<std::string, std::string> values = {{"version", model.generator_version},
                                               {"prefix", model.prefix},
                                               {"latency", std::to_string(pipeline.latency)}};
  kainjow::mustache::data d;
  for (const auto& [key, value] : values) d.set(key, value);
  kainjow::mustache::list inputs;
  std::string ranges, arguments;
  const size_t count = model.axes.size() + (separate_velocity ? 1 : 0);
  for (size_t a = 0; a < count; ++a) {
    const bool axis = a < model.axes.size();
    kainjow::mustache::data input;
    input.set("name", axis ? model.axes[a].name : std::string("linear_velocity"));
    input.set("port", axis ? model.axes[a].name + "_q" : std::string("linear_velocity_q"));
    input.set("index", std::to_string(a));
    input.set("specials", axis ? joined_codes(verilog_special_codes(model.axes[a]))
                               : std::string("-32768, -32767, -16384, -1, 0, 1, 16384, 32766, 32767"));
    inputs.push_back(input);
    const int lo = axis ? std::max(-32768, model.axes[a].min_code - 4) : -32768;
    const int hi = axis ? std::min(32767, model.axes[a].max_code + 4) : 32767;
    ranges += (a ? ", " : "") + std::string("{") + std::to_string(lo) + ", " + std::to_string(hi) + "}";
    arguments += (a ? ", " : "") + std::string("v.code[") + std::to_string(a) + "]";
  }
  d.set("inputs", inputs);
  d.set("input_count", std::to_string(count));
  d.set("ranges", ranges);
  d.set("model_arguments", arguments);
  write_file_atomically(dir + "/verify_verilator.cpp", render_template("verify_verilator.cpp", d));

  const std::string top = model.prefix + "_flc";
  const std::vector<std::string> build = {
      "verilator", "--cc", "--exe", "--build", "-j", "2", "-Wall", "-O3", "--top-module", top, "-CFLAGS",
      "-O2 -std=c++17 -I" + std::filesystem::absolute(dir).string(), "-MAKEFLAGS", "-s", top + ".v",
      "verify_verilator.cpp", "-o", "verify_verilator"};
  result.verilator_command = "verilator";
  for (size_t i = 1; i < build.size(); ++i) result.verilator_command += " " + build[i];
  auto start = std::chrono::steady_clock::now();
  run_checked(build, dir, 900);
  result.build_seconds = seconds_since(start);

  start = std::chrono::steady_clock::now();
  const verify::CommandResult run =
      verify::run_command({"obj_dir/verify_verilator", std::to_string(vectors)}, dir, std::chrono::hours(2));
  result.run_seconds = seconds_since(start);
  unsigned long long compared = 0, mismatches = 0, latency_errors = 0, idle = 0;
  const size_t summary = run.output.rfind("vectors ");
  if (summary == std::string::npos ||
      std::sscanf(run.output.c_str() + summary, "vectors %llu mismatches %llu latency_errors %llu idle %llu", &compared,
                  &mismatches, &latency_errors, &idle) != 4 ||
      (run.exit_status != 0 && run.exit_status != 1))
    throw std::runtime_error("verify: the Verilator harness failed (exit " + std::to_string(run.exit_status) + "):\n" +
                             run.output);
  result.vectors = compared;
  result.mismatches = mismatches;
  result.latency_errors = latency_errors;
  result.idle_clocks = idle;
  const size_t first = run.output.find("first mismatch at ");
  if (first != std::string::npos)
    result.first_mismatch = run.output.substr(first + 18, run.output.find('\n', first) - first - 18);
}

// The Icarus Verilog bench: a few thousand vectors and their model outputs in a hex file.
void run_iverilog(const ResolvedModel& model, const std::string& dir, std::size_t count, VerilogCheckResult& result) {
  const bool separate_velocity = model.kinematics.velocity_axis < 0;
  const size_t inputs = model.axes.size() + (separate_velocity ? 1 : 0);
  const std::vector<verify::InputVector> vectors = verify::verification_vectors(model, count, 3);
  const FixedController controller(model);
  std::string hex;
  for (const verify::InputVector& v : vectors) {
    const fixed::Output out = controller.step(v.data(), separate_velocity ? v[model.axes.size()] : std::int16_t{0});
    for (size_t a = 0; a < inputs; ++a) hex += hex16(v[a]);
    hex += hex16(out.omega) + hex16(out.wheel_left) + hex16(out.wheel_right) + "\n";
  }
  write_file_atomically(dir + "/vectors.hex", hex);

  kainjow::mustache::data d;
  d.set("version", model.generator_version);
  d.set("prefix", model.prefix);
  d.set("count", std::to_string(vectors.size()));
  d.set("width", std::to_string(16 * inputs + 48));
  kainjow::mustache::list ports;
  std::string bus;
  for (size_t a = 0; a < inputs; ++a) {
    const std::string port = a < model.axes.size() ? model.axes[a].name + "_q" : std::string("linear_velocity_q");
    kainjow::mustache::data p;
    p.set("port", port);
    ports.push_back(p);
    bus += (a ? ", " : "") + port;
  }
  d.set("inputs", ports);
  d.set("input_bus", bus);
  const std::string tb = model.prefix + "_flc_tb.v";
  write_file_atomically(dir + "/" + tb, render_template("verify_iverilog_tb.v", d));
  result.iverilog_output = run_checked({"iverilog", "-g2005", "-Wall", "-o", "tb.vvp", tb, model.prefix + "_flc.v"}, dir);
  const std::string output = run_checked({"vvp", "-n", "tb.vvp"}, dir, 900);
  result.iverilog_output += output;
  unsigned long long received = 0, mismatches = 0;
  const size_t summary = output.rfind("vectors ");
  if (summary == std::string::npos ||
      std::sscanf(output.c_str() + summary, "vectors %llu mismatches %llu", &received, &mismatches) != 2)
    throw std::runtime_error("verify: the Icarus Verilog bench printed no summary:\n" + output);
  result.iverilog_vectors = received;
  result.iverilog_mismatches = mismatches + (received == vectors.size() ? 0 : vectors.size() - received);
}

}  // namespace

std::vector<std::int16_t> verilog_special_codes(const FixedAxis& axis) {
  std::set<std::int32_t> codes = {-32768, -32767, -1, 0, 1, 32766, 32767};
  for (int delta = -4; delta <= 4; ++delta) {
    codes.insert(axis.min_code + delta);
    codes.insert(axis.max_code + delta);
  }
  for (std::int32_t knot : axis.knots)
    for (int delta = -2; delta <= 2; ++delta) codes.insert(knot + delta);
  if (!axis.uniform)
    for (std::int32_t start = -32768; start <= 32767; start += std::int32_t{1} << axis.bin_shift)
      if (start >= axis.min_code - 1 && start <= axis.max_code + 1) {
        codes.insert(start - 1);
        codes.insert(start);
      }
  std::vector<std::int16_t> out;
  for (std::int32_t code : codes)
    if (code >= -32768 && code <= 32767) out.push_back(static_cast<std::int16_t>(code));
  return out;
}

VerilogCheckResult run_verilog_check(const ResolvedModel& model, const VerilogPipeline& pipeline,
                                     const std::string& sources_dir, std::uint64_t vectors, std::size_t iverilog_vectors) {
  VerilogCheckResult result;
  result.latency = pipeline.latency;
  const std::string module = model.prefix + "_flc.v";
  const verify::CommandResult lint =
      verify::run_command({"verilator", "--lint-only", "-Wall", "--top-module", model.prefix + "_flc", module}, sources_dir);
  result.lint_output = lint.output;
  result.lint_clean = lint.exit_status == 0 && lint.output.empty();
  if (!result.lint_clean) return result;  // the build below would stop at the same warnings
  build_and_run_verilator(model, pipeline, sources_dir, vectors, result);
  if (iverilog_vectors > 0) run_iverilog(model, sources_dir, iverilog_vectors, result);
  return result;
}

nlohmann::ordered_json verilog_check_json(const VerilogCheckResult& r) {
  return {{"latency_clocks", r.latency},
          {"lint_clean", r.lint_clean},
          {"lint_output", r.lint_output},
          {"verilator", {{"vectors", r.vectors},
                         {"mismatches", r.mismatches},
                         {"latency_errors", r.latency_errors},
                         {"idle_clocks", r.idle_clocks},
                         {"first_mismatch", r.first_mismatch},
                         {"build_seconds", r.build_seconds},
                         {"run_seconds", r.run_seconds},
                         {"command", r.verilator_command}}},
          {"iverilog", {{"vectors", r.iverilog_vectors}, {"mismatches", r.iverilog_mismatches}}},
          {"passed", r.passed()}};
}

std::string verilog_check_summary(const VerilogCheckResult& r) {
  if (!r.lint_clean) return "verilog: verilator --lint-only -Wall is not clean:\n" + r.lint_output;
  char line[600];
  std::snprintf(line, sizeof line,
                "verilog: lint clean (verilator -Wall); Verilator: %llu vectors, %llu mismatches, %llu latency errors "
                "(latency %d clocks, %llu idle clocks mixed in; built in %.1f s, ran in %.1f s)%s%s; Icarus Verilog: "
                "%llu vectors, %llu mismatches",
                static_cast<unsigned long long>(r.vectors), static_cast<unsigned long long>(r.mismatches),
                static_cast<unsigned long long>(r.latency_errors), r.latency,
                static_cast<unsigned long long>(r.idle_clocks), r.build_seconds, r.run_seconds,
                r.first_mismatch.empty() ? "" : "; first mismatch at ", r.first_mismatch.c_str(),
                static_cast<unsigned long long>(r.iverilog_vectors), static_cast<unsigned long long>(r.iverilog_mismatches));
  return line;
}

}  // namespace flcgen
