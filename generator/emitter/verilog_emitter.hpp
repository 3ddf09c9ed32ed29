// Renders the resolved fixed-point model as a pipelined Verilog-2005 module, <prefix>_flc.v, bit
// for bit the arithmetic of the C backend (docs/fpga.md). Every width, constant, ROM word and
// pipeline register is decided here; templates/flc.v.mustache only prints them.
#pragma once

#include <string>
#include <vector>

#include "emitter/c_emitter.hpp"
#include "fixed_point/resolved_model.hpp"

namespace flcgen {

struct VerilogOptions {
  int latency = 0;  // clocks from input to output; 0: the default for the controller's inputs
};

// The pipeline the generator chose, for messages, the banner and the test benches.
struct VerilogPipeline {
  int latency = 0;                   // registered stage boundaries = clocks from input to output
  int min_latency = 0, max_latency = 0;
  std::vector<std::string> stages;   // "locate", "fraction", "blend heading_error", ..., "kinematics"
  std::vector<bool> registered;      // per stage: its outputs go through a register
  size_t rom_depth = 0, rom_width = 0;  // the table ROM, words x bits
};

// Throws std::invalid_argument when options.latency is outside [min_latency, max_latency].
VerilogPipeline verilog_pipeline(const ResolvedModel& model, const VerilogOptions& options);

// <prefix>_flc.v and the host model <prefix>_flc_model.hpp it is checked against.
std::vector<GeneratedFile> emit_verilog_sources(const ResolvedModel& model, const Spec& spec, const VerilogOptions& options);

}  // namespace flcgen
