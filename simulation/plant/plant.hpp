// The plant interface every simulated system implements, after FMI 2.0 co-simulation:
//
//   instantiate(description, period, variant)   parameters fixed, perturbed for a variant
//   reset(initial state)
//   repeat { observe(); <controller reads outputs()>; set_inputs(u); step(); }
//
// The base class owns what every plant has around its dynamics: the dead time, saturation and
// rate limit of each actuator, the noise and quantization of each sensor, and the check for a
// run that diverged. A derived plant implements only the dynamics, one virtual call per step
// (do_step), so a state-space model, an ODE, the robot or, later, an FMU all sit behind the same
// calls and the loop, the metrics and the tuner never know which one they drive.
//
// Timing: observe() samples the outputs at t_k; the inputs set after it are held over
// [t_k, t_k+1) (zero-order hold) and step() advances the plant to t_k+1. A plant with direct
// feedthrough (D != 0) therefore shows at t_k+1 the input held since t_k, as a sampled-data loop
// that samples just before it updates its output does. The period is fixed when the plant is
// instantiated, because an exact discretisation depends on it (FMI's
// canHandleVariableCommunicationStepSize = false).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "common/random.hpp"
#include "plant/dimensions.hpp"

namespace flcgen::sim {

// One plant input's actuator: the command is delayed, clamped to [min, max], then slewed at most
// rate_per_s * period per step. A load disturbance is added after all three.
struct ActuatorLimits {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  double rate_per_s = std::numeric_limits<double>::infinity();
};

// One plant output's sensor: measured = quantum * round((y + noise) / quantum), the noise
// N(0, noise_sigma^2) and white, the rounding to nearest with halves away from zero; quantum 0
// does not quantize.
struct SensorModel {
  double noise_sigma = 0.0;
  double quantum = 0.0;
};

// Leaving [min, max] in state `state` ends the run as diverged (a pendulum that fell over).
struct StateBound {
  int state = 0;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

// A dead time on every input, in whole control periods. Given in seconds it is rounded to the
// nearest period, halves up: periods = floor(seconds / period + 0.5), so the delay simulated
// differs from the one asked for by at most half a period.
struct DeadTime {
  int periods = 0;
  double seconds = 0.0;
  bool in_seconds = false;

  int resolve(double period_s) const;
};

struct PlantSignature {
  std::vector<std::string> inputs, outputs, states;
};

// What every plant kind has besides its dynamics. Empty vectors mean: unlimited actuators,
// perfect sensors, zero initial input and state, no bounds.
struct PlantOptions {
  std::vector<ActuatorLimits> actuators = {};  // one per input
  std::vector<SensorModel> sensors = {};       // one per output
  DeadTime dead_time = {};
  std::vector<double> initial_input = {};  // held before the first step and in the dead-time line
  std::vector<double> initial_state = {};
  std::vector<StateBound> divergence_bounds = {};
};

enum class DivergenceKind { kNone, kNonFiniteState, kNonFiniteOutput, kStateBound, kNonFiniteCommand };

struct Divergence {
  DivergenceKind kind = DivergenceKind::kNone;
  int index = -1;       // the state or output
  double value = 0.0;   // its value
  double bound_min = 0.0, bound_max = 0.0;  // the bound it left (kStateBound)
  explicit operator bool() const { return kind != DivergenceKind::kNone; }
};

// "state 'theta' = 1.62 left its bound [-1.5, 1.5]", for reports.
std::string describe(const Divergence& divergence, const PlantSignature& signature);

class Plant {
 public:
  virtual ~Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  const PlantSignature& signature() const { return signature_; }
  int input_count() const { return static_cast<int>(signature_.inputs.size()); }
  int output_count() const { return static_cast<int>(signature_.outputs.size()); }
  int state_count() const { return static_cast<int>(signature_.states.size()); }
  double period_s() const { return period_s_; }
  double time_s() const { return static_cast<double>(steps_) * period_s_; }
  int dead_time_periods() const { return dead_time_periods_; }
  const std::vector<ActuatorLimits>& actuators() const { return actuators_; }

  // Back to t = 0 with the initial state of the description, or the one given; the actuators
  // hold the initial input, the dead-time line is full of it.
  void reset();
  void reset(const StateVector& initial_state);

  // The command for [t_k, t_k+1); a value per input.
  void set_inputs(const InputVector& command) { command_ = command; }
  void set_input(int index, double value) { command_[index] = value; }
  // Added to the actuator's output (a load), not subject to its limits; held until set again,
  // cleared by reset().
  void set_input_disturbance(const InputVector& load) {
    load_ = load;
    has_load_ = true;
  }

  // Advances one control period.
  void step() {
    if (plain_actuators_ && !has_load_) {
      applied_ = &command_;  // nothing between the command and the plant
    } else {
      actuate();
      applied_ = &actuated_;
    }
    do_step(*applied_);
    ++steps_;
  }

  // Samples the outputs at the present time: true_outputs() = y + output_disturbance, outputs() =
  // what the sensors report of it. Call once per period, before the controller reads them; both
  // are valid until the next step().
  void observe(const OutputVector* output_disturbance = nullptr) {
    if (!output_disturbance && !has_sensor_model_) {
      observed_ = measured_ = &y_;  // a perfect sensor: no copies on the loop's critical path
      return;
    }
    sample(output_disturbance);
  }

  const OutputVector& outputs() const { return *measured_; }
  const OutputVector& true_outputs() const { return *observed_; }
  // What the plant received over the last step: after dead time, limits and load.
  const InputVector& applied_inputs() const { return *applied_; }
  const StateVector& state() const { return state_; }

  // Non-finite state or output, or a state outside its bound.
  Divergence check_divergence() const;

 protected:
  Plant(PlantSignature signature, const PlantOptions& options, double period_s, const Variant& variant);

  // One period with `applied` held: state_ to t_k+1, y_ to the outputs there (with `applied`
  // still held, for direct feedthrough).
  virtual void do_step(const InputVector& applied) = 0;
  // state_ has just been set: compute y_ for it with `applied` held, and any hidden state.
  virtual void do_reset(const InputVector& applied) = 0;

  // The sensor stream; a plant may draw its own noise from it too (the robot does, so that its
  // trials match tuning/simulator's draw for draw).
  NormalNoise& sensor_noise() { return sensor_noise_; }
  void reseed_sensor_noise(std::uint64_t seed) { sensor_noise_ = noise_origin_ = NormalNoise(seed); }
  // reset() rewinds the stream to where it is now: draws made while instantiating (a variant's
  // wheel radii) are not repeated, and every run of the instance sees the same noise.
  void keep_noise_state_as_origin() { noise_origin_ = sensor_noise_; }

  StateVector state_;
  OutputVector y_;

 private:
  void actuate();  // command_ -> actuated_, in place: no temporaries in the step
  void sample(const OutputVector* output_disturbance);

  PlantSignature signature_;
  double period_s_;
  long steps_ = 0;
  std::vector<ActuatorLimits> actuators_;
  std::vector<SensorModel> sensors_;
  std::vector<StateBound> bounds_;
  bool has_limits_ = false, has_rate_limits_ = false, has_sensor_model_ = false, plain_actuators_ = true;
  double input_min_[kMaxInputs] = {}, input_max_[kMaxInputs] = {}, max_change_[kMaxInputs] = {};  // per step
  int dead_time_periods_ = 0;
  std::vector<InputVector> delay_line_;  // the last dead_time_periods commands, oldest at delay_head_
  int delay_head_ = 0;
  InputVector initial_input_, command_, previous_actuated_, actuated_, load_;
  const InputVector* applied_ = &actuated_;
  bool has_load_ = false;
  StateVector initial_state_;
  OutputVector observed_values_, measured_values_;
  const OutputVector* observed_ = &observed_values_;
  const OutputVector* measured_ = &measured_values_;
  NormalNoise sensor_noise_, noise_origin_;
};

}  // namespace flcgen::sim
