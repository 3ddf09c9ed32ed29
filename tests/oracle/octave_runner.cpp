#include "oracle/octave_runner.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "verify/target_runner.hpp"
#include "verify/toolchain.hpp"

namespace flcgen::oracle {
namespace {

namespace fs = std::filesystem;

std::string driver_path() { return std::string(FLCGEN_SOURCE_DIR) + "/tests/oracle/octave_evalfis.m"; }

std::string full_precision(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

void write_points(const fs::path& path, const std::vector<std::vector<double>>& points) {
  std::ofstream out(path);
  for (const std::vector<double>& point : points) {
    for (size_t i = 0; i < point.size(); ++i) out << (i ? "," : "") << full_precision(point[i]);
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

OctaveResult read_outputs(const fs::path& path, size_t expected, const std::string& command) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("octave-cli wrote no " + path.string() + ": " + command);
  OctaveResult result;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("error: ", 0) == 0) {
      result.error = line.substr(7);
      result.outputs.clear();
      result.rows.clear();
      return result;
    }
    // strtod reads Octave's "NaN", "Inf" and "-Inf" as well as %.17g numbers.
    std::vector<double> row;
    const char* at = line.c_str();
    for (;;) {
      char* end = nullptr;
      const double value = std::strtod(at, &end);
      if (end == at) throw std::runtime_error("unreadable output '" + line + "' in " + path.string());
      row.push_back(value);
      if (*end != ',') break;
      at = end + 1;
    }
    result.outputs.push_back(row.front());
    result.rows.push_back(row);
  }
  if (result.outputs.size() != expected)
    throw std::runtime_error(path.string() + ": " + std::to_string(result.outputs.size()) + " outputs for " +
                             std::to_string(expected) + " points");
  return result;
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream folders(path);
  std::string folder;
  while (std::getline(folders, folder, ':'))
    if (!folder.empty() && ::access((fs::path(folder) / program).c_str(), X_OK) == 0) return true;
  return false;
}

}  // namespace

std::optional<std::string> octave_unavailable() {
  if (!on_path("octave-cli")) return "octave-cli is not on PATH (scripts/setup.sh installs octave)";
  std::error_code error;
  for (const fs::path& root : {fs::path("/usr/share/octave/packages"), fs::path("/usr/local/share/octave/packages")})
    for (const auto& entry : fs::directory_iterator(root, error))
      if (entry.path().filename().string().rfind("fuzzy-logic-toolkit", 0) == 0) return std::nullopt;
  return "Octave's fuzzy-logic-toolkit is not installed (scripts/setup.sh installs octave-fuzzy-logic-toolkit)";
}

OctaveRun run_octave_evalfis(const std::vector<OctaveJob>& jobs, int num_points, std::chrono::seconds timeout) {
  const TempFolder folder("octave");
  std::vector<std::string> argv = {"octave-cli", "--norc", "--no-gui", "--quiet", driver_path(),
                                   "--num-points", std::to_string(num_points)};
  for (size_t j = 0; j < jobs.size(); ++j) {
    const fs::path points = fs::path(folder.path()) / ("points" + std::to_string(j) + ".csv");
    write_points(points, jobs[j].points);
    argv.push_back(fs::absolute(jobs[j].fis_path).string());
    argv.push_back(points.string());
    argv.push_back((fs::path(folder.path()) / ("out" + std::to_string(j) + ".csv")).string());
  }
  const auto start = std::chrono::steady_clock::now();
  const verify::CommandResult command = verify::run_command(argv, {}, timeout);
  OctaveRun run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.command = command.command;
  if (command.exit_status != 0)
    throw std::runtime_error("octave-cli failed (exit " + std::to_string(command.exit_status) + "): " +
                             command.command + "\n" + command.output);
  const size_t marker = command.output.find("probor_on_path=");
  if (marker == std::string::npos)
    throw std::runtime_error("octave-cli did not run the driver: " + command.command + "\n" + command.output);
  run.probor_on_path = command.output.compare(marker + 15, 1, "0") != 0;
  for (size_t j = 0; j < jobs.size(); ++j)
    run.results.push_back(read_outputs(fs::path(folder.path()) / ("out" + std::to_string(j) + ".csv"),
                                       jobs[j].points.size(), command.command));
  return run;
}

}  // namespace flcgen::oracle
