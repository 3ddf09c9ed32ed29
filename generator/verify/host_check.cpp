#include "verify/host_check.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/parallel.hpp"
#include "verify/target_runner.hpp"
#include "verify/toolchain.hpp"

namespace flcgen {

const std::vector<std::string>& strict_c_flags() {
  static const std::vector<std::string> flags = {"-std=c99", "-pedantic", "-Wall", "-Wextra", "-Wconversion",
                                                 "-Wsign-conversion", "-Wshadow", "-Wstrict-prototypes",
                                                 "-Wmissing-prototypes", "-Wcast-qual", "-Werror"};
  return flags;
}

namespace {

// Compiles the emitted C with the strict flags and the harness beside the model header.
void build_harness(const ResolvedModel& model, const std::string& sources_dir, bool sanitizers, HostCheckResult& result) {
  std::vector<std::string> flags = strict_c_flags();
  const std::vector<std::string> sanitize = {"-fsanitize=undefined,address", "-fno-sanitize-recover=all",
                                             "-fno-omit-frame-pointer"};
  if (sanitizers) flags.insert(flags.end(), sanitize.begin(), sanitize.end());
  flags.push_back("-O2");
  for (const std::string& flag : flags) result.compile_flags += (result.compile_flags.empty() ? "" : " ") + flag;
  std::vector<std::string> c_command = {host_c_compiler()};
  c_command.insert(c_command.end(), flags.begin(), flags.end());
  c_command.insert(c_command.end(), {"-c", model.prefix + "_flc.c", "-o", "flc_host.o"});
  run_checked(c_command, sources_dir);
  // The harness and the model header at -O3 for the host's own CPU: the model then costs a third
  // of the C step, and the exhaustive run stays within a minute on two cores.
  std::vector<std::string> cxx_command = {host_cxx_compiler(), "-std=c++17", "-O3", "-march=native", "-Wall", "-Wextra",
                                          "-Werror", "-pthread", "verify_host.cpp", "flc_host.o", "-o", "verify_host"};
  // Only the C under test is instrumented; the harness is linked with the sanitizer runtimes.
  if (sanitizers) cxx_command.insert(cxx_command.end() - 2, sanitize.begin(), sanitize.end());
  run_checked(cxx_command, sources_dir);
}

}  // namespace

HostCheckResult run_host_check(const ResolvedModel& model, const std::string& sources_dir, int threads,
                               std::uint64_t random_vectors, bool sanitizers) {
  if (model.has_kinematics) throw std::logic_error("run_host_check: the robot's firmware has run_host_exhaustive");
  const size_t n = model.axes.size();
  if (random_vectors == 0 && n > 2)
    throw std::invalid_argument("verify: every combination of codes is checked for 1 or 2 inputs; this controller has " +
                                std::to_string(n) + ", so give a number of random vectors");
  std::string arguments, compare;
  for (size_t a = 0; a < n; ++a) arguments += (a ? ", " : "") + std::string("codes[") + std::to_string(a) + "]";
  for (const ResolvedOutput& o : model.outputs)
    compare += (compare.empty() ? "" : " || ") + std::string("c.") + o.name + "_q != m." + o.name;
  write_file_atomically(sources_dir + "/verify_host.cpp",
                        render_flat_template("verify_host_generic.cpp", {{"version", model.generator_version},
                                                                          {"prefix", model.prefix},
                                                                          {"axis_count", std::to_string(n)},
                                                                          {"c_arguments", arguments},
                                                                          {"compare", compare}}));
  HostCheckResult result;
  build_harness(model, sources_dir, sanitizers, result);
  const auto start = std::chrono::steady_clock::now();
  const verify::CommandResult run = verify::run_command(
      {"./verify_host", std::to_string(resolve_thread_count(threads)), std::to_string(random_vectors)}, sources_dir,
      std::chrono::hours(1));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  unsigned long long vectors = 0, mismatches = 0;
  if (std::sscanf(run.output.c_str(), "vectors %llu mismatches %llu", &vectors, &mismatches) != 2 ||
      (run.exit_status != 0 && run.exit_status != 1))
    throw std::runtime_error("verify: the host harness failed (exit " + std::to_string(run.exit_status) + "):\n" + run.output);
  result.vectors = vectors;
  result.mismatches = mismatches;
  const size_t first = run.output.find(" first ");
  if (first != std::string::npos) {
    long code = 0;
    const char* at = run.output.c_str() + first + 7;
    for (size_t a = 0; a < n; ++a) {
      int used = 0;
      if (std::sscanf(at, "%ld%n", &code, &used) != 1) break;
      at += used;
      result.first_mismatch += (a ? ", " : "") + model.axes[a].name + "_q=" + std::to_string(code);
    }
  }
  return result;
}

HostCheckResult run_host_exhaustive(const ResolvedModel& model, const std::string& sources_dir, int threads,
                                    bool sanitizers) {
  const bool separate_velocity = model.kinematics.velocity_axis < 0;
  const size_t arguments = model.axes.size() + (separate_velocity ? 1 : 0);
  if (arguments != 2)
    throw std::invalid_argument("verify: the exhaustive host check covers controllers whose step takes 2 codes; this "
                                "one takes " + std::to_string(arguments));
  const std::string harness = render_flat_template(
      "verify_host.cpp", {{"version", model.generator_version},
                          {"prefix", model.prefix},
                          {"c_arguments", "static_cast<std::int16_t>(outer), static_cast<std::int16_t>(inner)"},
                          {"model_arguments", "static_cast<std::int16_t>(outer), static_cast<std::int16_t>(inner)"}});
  write_file_atomically(sources_dir + "/verify_host.cpp", harness);

  HostCheckResult result;
  build_harness(model, sources_dir, sanitizers, result);

  const auto start = std::chrono::steady_clock::now();
  const verify::CommandResult run =
      verify::run_command({"./verify_host", std::to_string(resolve_thread_count(threads))}, sources_dir, std::chrono::hours(1));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  unsigned long long vectors = 0, mismatches = 0;
  long first_outer = 0, first_inner = 0;
  const int fields = std::sscanf(run.output.c_str(), "vectors %llu mismatches %llu first %ld %ld", &vectors, &mismatches,
                                 &first_outer, &first_inner);
  if (fields < 2 || (run.exit_status != 0 && run.exit_status != 1))
    throw std::runtime_error("verify: the host harness failed (exit " + std::to_string(run.exit_status) + "):\n" + run.output);
  result.vectors = vectors;
  result.mismatches = mismatches;
  if (fields == 4) {
    const std::string first = model.axes[0].name + "_q";
    const std::string second = model.axes.size() > 1 ? model.axes[1].name + "_q" : "linear_velocity_q";
    result.first_mismatch = first + "=" + std::to_string(first_outer) + ", " + second + "=" + std::to_string(first_inner);
  }
  return result;
}

}  // namespace flcgen
