// Verify step 2 and the cost figures: the emitted C cross-compiled for the Cortex-M4 and run
// under qemu against the host model, its size, stack and instruction counts, and the same
// figures for a direct float evaluation of the spec.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "fixed_point/resolved_model.hpp"

namespace flcgen {

struct TargetCheckResult {
  std::string machine;
  std::uint64_t vectors = 0, mismatches = 0;
  std::string first_mismatch;
  bool netduinoplus2_linked = false;
  size_t netduinoplus2_vectors = 0;
  std::uint64_t netduinoplus2_mismatches = 0;
  double seconds = 0;
  std::string command;
};

TargetCheckResult run_target_check(const ResolvedModel& model, const std::string& sources_dir, long vector_count);
nlohmann::ordered_json target_check_json(const TargetCheckResult& result);
std::string target_check_summary(const TargetCheckResult& result);

struct CodeCost {
  long text_bytes = 0, rodata_bytes = 0, data_bytes = 0, bss_bytes = 0, stack_bytes = 0;
  long instructions_min = 0, instructions_median = 0, instructions_max = 0;
  long cycles_min = 0, cycles_median = 0, cycles_max = 0;
  long calls = 0;
};

struct TargetCost {
  CodeCost lookup_table, float_baseline;
  long table_bytes = 0;  // every const table of the LUT controller
  // Why the float baseline was not measured (float_baseline_unsupported), or "" when it was.
  std::string float_baseline_skipped;
};

TargetCost measure_target_cost(const ResolvedModel& model, const Spec& spec, const std::string& sources_dir);
nlohmann::ordered_json target_cost_json(const TargetCost& cost);
std::string target_cost_summary(const TargetCost& cost);

}  // namespace flcgen
