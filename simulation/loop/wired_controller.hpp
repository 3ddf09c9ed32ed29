// A controller core (the fuzzy engine, or anything mapping inputs[] to outputs[]) between the
// pre- and post-stages a loop file describes (loop_file.hpp): scaling gains, the error's change
// and integral, clamps to the inputs' ranges, and direct or incremental (PI-type) outputs with
// anti-windup by clamping. It is the `controller` of run_loop.
//
// Per sample k, with e_k = r_k - y_k (y the tracked output as measured):
//   change_of_error   c_k = a c_k-1 + (1 - a)(e_k - e_k-1),  a = Tf / (Tf + T); c_0 = 0
//   integral_of_error i_k = i_k-1 + e_k T,                    i_-1 = 0
//   x = clamp(gain * source, input min, input max)
//   direct:      u_k = clamp(gain * v, min, max)
//   incremental: u_k = clamp(u_k-1 + gain * v, min, max),     u_-1 = initial
// A non-finite core output makes the command non-finite, which run_loop reports as divergence.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "loop/closed_loop.hpp"
#include "loop/loop_file.hpp"

namespace flcgen::sim {

template <class Core>
class WiredController {
 public:
  static constexpr int kMaxPorts = 8;

  // core(const double* inputs, double* outputs). `record`, when given, receives per sample the
  // controller's inputs then its outputs (reserve it for the run beforehand).
  WiredController(const LoopDescription& loop, int plant_inputs, double period_s, Core core,
                  std::vector<double>* record = nullptr)
      : loop_(&loop), period_s_(period_s), core_(std::move(core)), record_(record) {
    if (loop.inputs.size() > kMaxPorts || loop.outputs.size() > kMaxPorts)
      throw std::invalid_argument("a wired controller has at most 8 inputs and 8 outputs");
    command_ = InputVector::Zero(plant_inputs);
    for (int i = 0; i < plant_inputs && i < static_cast<int>(loop.plant.options.initial_input.size()); ++i)
      command_[i] = loop.plant.options.initial_input[static_cast<size_t>(i)];
    for (size_t j = 0; j < loop.outputs.size(); ++j) held_[j] = loop.outputs[j].initial;
    for (size_t i = 0; i < loop.inputs.size(); ++i) {
      const double tf = loop.inputs[i].filter_s;
      pole_[i] = tf / (tf + period_s);
    }
  }

  InputVector operator()(double reference, const OutputVector& measured, double /*t_s*/) {
    const double e = reference - measured[loop_->tracked_output];
    const double difference = first_ ? 0.0 : e - previous_error_;
    integral_ += e * period_s_;
    previous_error_ = e;
    double x[kMaxPorts] = {}, v[kMaxPorts] = {};
    const size_t n_in = loop_->inputs.size(), n_out = loop_->outputs.size();
    for (size_t i = 0; i < n_in; ++i) {
      const InputWiring& w = loop_->inputs[i];
      double s = 0.0;
      switch (w.source) {
        case InputWiring::Source::kError: s = e; break;
        case InputWiring::Source::kChangeOfError:
          change_[i] = first_ ? 0.0 : pole_[i] * change_[i] + (1.0 - pole_[i]) * difference;
          s = change_[i];
          break;
        case InputWiring::Source::kIntegralOfError: s = integral_; break;
        case InputWiring::Source::kReference: s = reference; break;
        case InputWiring::Source::kOutput: s = measured[w.plant_output]; break;
      }
      x[i] = std::clamp(w.gain * s, w.min, w.max);  // std::clamp keeps a NaN: the core sees it
    }
    first_ = false;
    core_(x, v);
    for (size_t j = 0; j < n_out; ++j) {
      const OutputWiring& w = loop_->outputs[j];
      const double target = w.mode == OutputWiring::Mode::kIncremental ? held_[j] + w.gain * v[j] : w.gain * v[j];
      const double u = std::clamp(target, w.min, w.max);  // a NaN stays: run_loop reports it
      held_[j] = u;
      command_[w.plant_input] = u;
    }
    if (record_) {
      record_->insert(record_->end(), x, x + n_in);
      record_->insert(record_->end(), v, v + n_out);
    }
    return command_;
  }

 private:
  const LoopDescription* loop_;
  double period_s_;
  Core core_;
  std::vector<double>* record_;
  InputVector command_;
  bool first_ = true;
  double previous_error_ = 0.0, integral_ = 0.0;
  double change_[kMaxPorts] = {}, pole_[kMaxPorts] = {}, held_[kMaxPorts] = {};
};

// One run of a loop with a controller core, on the nominal plant (a variant that is not perturbed:
// its seed is replaced by the loop's) or a perturbed variant.
template <class Core>
LoopResult run_wired_loop(const LoopDescription& loop, double period_s, Core core, bool record_trace,
                          std::vector<double>* record = nullptr, const Variant& variant = {}) {
  // The nominal plant's sensor noise follows the loop's seed too.
  const auto plant = instantiate(loop.plant, period_s, variant.perturbed ? variant : Variant::nominal(loop.seed, variant.index));
  LoopOptions options;
  options.duration_s = loop.duration_s;
  options.tracked_output = loop.tracked_output;
  options.metrics = loop.metrics;
  options.record_trace = record_trace;
  options.seed = loop.seed;
  options.variant = variant.index;
  if (record) record->reserve(static_cast<size_t>(sample_count(loop.duration_s, period_s)) *
                              (loop.inputs.size() + loop.outputs.size()));
  WiredController<Core> controller(loop, plant->input_count(), period_s, std::move(core), record);
  return run_loop(*plant, loop.reference, loop.disturbances, controller, options);
}

// The loop file's PID baseline on the same plant, reference, disturbances and period.
LoopResult run_pid_loop(const LoopDescription& loop, double period_s, bool record_trace, const Variant& variant = {});

}  // namespace flcgen::sim
