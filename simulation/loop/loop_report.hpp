// A fuzzy controller (a spec, through the float engine) simulated in a loop file's closed loop,
// beside the loop's PID baseline when it has one: the figures `flcgen simulate SPEC --loop LOOP`
// prints (text or JSON) and the trace it writes (CSV).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/parallel.hpp"
#include "loop/loop_file.hpp"
#include "loop/wired_controller.hpp"
#include "spec/spec.hpp"

namespace flcgen::sim {

// The spec's input and output names and ranges, the names a loop file wires.
ControllerSignature controller_signature(const Spec& spec);

struct LoopRun {
  LoopResult result;
  std::vector<double> record;  // per sample: the controller's inputs, then its outputs (with a trace)
};

struct LoopReport {
  std::string spec_name;
  std::string controller = "flc";  // "flc_fixed": the firmware's arithmetic (its host model)
  std::vector<std::string> controller_inputs, controller_outputs;
  double period_s = 0.0;
  LoopRun flc;
  std::optional<LoopRun> pid;
  // The loop's `variants` robustness trials, perturbed plants 1..N (metrics only).
  std::vector<RunMetrics> flc_variants, pid_variants;
};

// The spec's float engine in the loop (with its state between periods, for lock_previous), and
// the PID baseline when the loop file asks for it, on the nominal plant and then on the loop's
// variants (on up to `threads` threads, each variant in its own slot). Same arguments, same
// report, byte for byte, whatever the thread count.
LoopReport simulate_loop(const Spec& spec, const LoopDescription& loop, bool record_trace, int threads = 1);
// The same with another core in the FLC's place: make_core() returns a fresh
// core(const double* inputs, double* outputs) for each run, e.g. the fixed-point host model;
// `controller` names it in the report.
template <class MakeCore>
LoopReport simulate_loop_with(const Spec& spec, const LoopDescription& loop, bool record_trace, int threads,
                              const MakeCore& make_core, const std::string& controller);

// The run's metrics and the loop's objective, snake_case (NaN as null).
nlohmann::json metrics_json(const RunMetrics& metrics, const LoopObjective& objective);
// {"spec", "loop", "plant", "control_period_s", "duration_s", "objective": {metric: weight},
//  "runs": [{"name", "controller": "flc", <metrics>, "objective", "pid": {<metrics>, ...}}]}
nlohmann::json loop_report_json(const LoopDescription& loop, const LoopReport& report);
// A table of the FLC's figures beside the PID's.
std::string format_loop_report(const LoopDescription& loop, const LoopReport& report);
// t_s, reference, the plant's outputs (true and measured), commands and applied inputs, then the
// controller's inputs and outputs (FLC only); %.9g.
std::string loop_trace_csv(const LoopDescription& loop, const LoopReport& report, bool pid);

namespace detail {
LoopReport report_header(const Spec& spec);
void add_pid(LoopReport& report, const LoopDescription& loop, bool record_trace, int threads);
}  // namespace detail

template <class MakeCore>
LoopReport simulate_loop_with(const Spec& spec, const LoopDescription& loop, bool record_trace, int threads,
                              const MakeCore& make_core, const std::string& controller) {
  LoopReport report = detail::report_header(spec);
  report.controller = controller;
  report.flc.result = run_wired_loop(loop, spec.control_period_s, make_core(), record_trace,
                                     record_trace ? &report.flc.record : nullptr);
  report.flc_variants.resize(static_cast<size_t>(loop.variants));
  parallel_for(report.flc_variants.size(), threads, [&](size_t i) {
    report.flc_variants[i] = run_wired_loop(loop, spec.control_period_s, make_core(), false, nullptr,
                                            Variant::trial(loop.seed, static_cast<int>(i) + 1))
                                 .metrics;
  });
  detail::add_pid(report, loop, record_trace, threads);
  return report;
}

}  // namespace flcgen::sim
