// Verify step 1: the emitted C, compiled for the host with the strictest flags, against the host
// model header on every pair of input codes.
#pragma once

#include <cstdint>
#include <string>

#include "emitter/c_emitter.hpp"

namespace flcgen {

struct HostCheckResult {
  std::uint64_t vectors = 0, mismatches = 0;
  std::string first_mismatch;  // "heading_error_q=..., velocity_q=..." or empty
  double seconds = 0;
  std::string compile_flags;
};

// sources_dir holds what emit_c_sources wrote. The sanitizer build (UBSan + ASan) is slower.
HostCheckResult run_host_exhaustive(const ResolvedModel& model, const std::string& sources_dir, int threads,
                                    bool sanitizers = false);

// A controller without the robot's kinematics (every output of the spec, generic templates):
// the emitted C against the host model on every output. random_vectors 0 checks every combination
// of input codes (1 or 2 inputs); otherwise every combination of knots and their neighbours, then
// that many pseudo-random vectors.
HostCheckResult run_host_check(const ResolvedModel& model, const std::string& sources_dir, int threads,
                               std::uint64_t random_vectors, bool sanitizers = false);

// The strict warning set generated C must pass (host and arm-none-eabi).
const std::vector<std::string>& strict_c_flags();

}  // namespace flcgen
