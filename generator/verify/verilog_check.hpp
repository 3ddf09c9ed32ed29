// `flcgen verify --target verilog`: the emitted Verilog linted by Verilator (-Wall), simulated by
// Verilator against the host model on millions of vectors, and compiled and run on a few
// thousand by Icarus Verilog, a second simulator reading the same file.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "emitter/verilog_emitter.hpp"

namespace flcgen {

struct VerilogCheckResult {
  int latency = 0;
  bool lint_clean = false;
  std::string lint_output;
  std::uint64_t vectors = 0, mismatches = 0, latency_errors = 0, idle_clocks = 0;
  std::string first_mismatch;
  double build_seconds = 0, run_seconds = 0;
  std::uint64_t iverilog_vectors = 0, iverilog_mismatches = 0;
  std::string iverilog_output;  // the compiler's and the run's messages
  std::string verilator_command;
  bool passed() const {
    return lint_clean && mismatches == 0 && latency_errors == 0 && vectors > 0 && iverilog_vectors > 0 &&
           iverilog_mismatches == 0;
  }
};

// sources_dir holds what emit_verilog_sources wrote (the module and the host model header).
// iverilog_vectors: 0 skips Icarus Verilog.
VerilogCheckResult run_verilog_check(const ResolvedModel& model, const VerilogPipeline& pipeline,
                                     const std::string& sources_dir, std::uint64_t vectors, std::size_t iverilog_vectors);
nlohmann::ordered_json verilog_check_json(const VerilogCheckResult& result);
std::string verilog_check_summary(const VerilogCheckResult& result);

// The codes every input is tried at: knots and their neighbours, the hardware cell map's bin
// edges, both range limits and the codes around them, the ends of the code space.
std::vector<std::int16_t> verilog_special_codes(const FixedAxis& axis);

}  // namespace flcgen
