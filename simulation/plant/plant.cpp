#include "plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/number_format.hpp"

namespace flcgen::sim {

int DeadTime::resolve(double period_s) const {
  if (!in_seconds) return periods;
  return static_cast<int>(std::floor(seconds / period_s + 0.5));
}

std::string describe(const Divergence& divergence, const PlantSignature& signature) {
  const auto name = [](const std::vector<std::string>& names, int i) {
    return i >= 0 && i < static_cast<int>(names.size()) ? "'" + names[static_cast<size_t>(i)] + "'"
                                                         : std::to_string(i);
  };
  switch (divergence.kind) {
    case DivergenceKind::kNone: return "none";
    case DivergenceKind::kNonFiniteState:
      return "state " + name(signature.states, divergence.index) + " is " + format_number(divergence.value);
    case DivergenceKind::kNonFiniteOutput:
      return "output " + name(signature.outputs, divergence.index) + " is " + format_number(divergence.value);
    case DivergenceKind::kStateBound:
      return "state " + name(signature.states, divergence.index) + " = " + format_number(divergence.value) +
             " left its bound [" + format_number(divergence.bound_min) + ", " + format_number(divergence.bound_max) + "]";
    case DivergenceKind::kNonFiniteCommand: return "the controller's command is " + format_number(divergence.value);
  }
  return "unknown";
}

namespace {

template <class Vector>
Vector from_values(const std::vector<double>& values, int size, const char* what) {
  Vector v = Vector::Zero(size);
  if (values.empty()) return v;
  if (static_cast<int>(values.size()) != size)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(size) + " values, got " +
                                std::to_string(values.size()));
  for (int i = 0; i < size; ++i) v[i] = values[static_cast<size_t>(i)];
  return v;
}

}  // namespace

Plant::Plant(PlantSignature signature, const PlantOptions& options, double period_s, const Variant& variant)
    : signature_(std::move(signature)),
      period_s_(period_s),
      actuators_(options.actuators),
      sensors_(options.sensors),
      bounds_(options.divergence_bounds),
      sensor_noise_(stream_seed(variant.seed, variant.index, Stream::kSensorNoise)),
      noise_origin_(sensor_noise_) {
  const int inputs = input_count(), outputs = output_count(), states = state_count();
  if (!(period_s > 0.0) || !std::isfinite(period_s)) throw std::invalid_argument("the control period must be > 0");
  if (inputs > kMaxInputs || outputs > kMaxOutputs || states > kMaxStates)
    throw std::invalid_argument("a plant has at most " + std::to_string(kMaxInputs) + " inputs, " +
                                std::to_string(kMaxOutputs) + " outputs and " + std::to_string(kMaxStates) + " states");
  if (actuators_.empty()) actuators_.resize(static_cast<size_t>(inputs));
  if (sensors_.empty()) sensors_.resize(static_cast<size_t>(outputs));
  if (static_cast<int>(actuators_.size()) != inputs || static_cast<int>(sensors_.size()) != outputs)
    throw std::invalid_argument("one actuator per input and one sensor per output");
  for (const ActuatorLimits& a : actuators_) {
    has_limits_ = has_limits_ || std::isfinite(a.min) || std::isfinite(a.max);
    has_rate_limits_ = has_rate_limits_ || std::isfinite(a.rate_per_s);
  }
  for (const SensorModel& s : sensors_) has_sensor_model_ = has_sensor_model_ || s.noise_sigma != 0.0 || s.quantum != 0.0;
  for (const StateBound& b : bounds_)
    if (b.state < 0 || b.state >= states) throw std::invalid_argument("a divergence bound names a state the plant lacks");
  dead_time_periods_ = options.dead_time.resolve(period_s);
  if (dead_time_periods_ < 0) throw std::invalid_argument("the dead time must be >= 0");
  initial_input_ = from_values<InputVector>(options.initial_input, inputs, "initial input");
  initial_state_ = from_values<StateVector>(options.initial_state, states, "initial state");
  state_ = initial_state_;
  y_ = OutputVector::Zero(outputs);
  command_ = previous_actuated_ = actuated_ = initial_input_;
  load_ = InputVector::Zero(inputs);
  observed_values_ = measured_values_ = y_;
  plain_actuators_ = !has_limits_ && !has_rate_limits_ && dead_time_periods_ == 0;
  for (int i = 0; i < inputs; ++i) {
    const ActuatorLimits& a = actuators_[static_cast<size_t>(i)];
    input_min_[i] = a.min;
    input_max_[i] = a.max;
    max_change_[i] = a.rate_per_s * period_s;
  }
  delay_line_.assign(static_cast<size_t>(dead_time_periods_), initial_input_);
}

void Plant::reset() { reset(initial_state_); }

void Plant::reset(const StateVector& initial_state) {
  if (initial_state.size() != state_count())
    throw std::invalid_argument("reset: expected " + std::to_string(state_count()) + " state values");
  state_ = initial_state;
  steps_ = 0;
  command_ = previous_actuated_ = actuated_ = initial_input_;
  applied_ = &actuated_;
  observed_ = &observed_values_;
  measured_ = &measured_values_;
  load_.setZero();
  has_load_ = false;
  std::fill(delay_line_.begin(), delay_line_.end(), initial_input_);
  delay_head_ = 0;
  sensor_noise_ = noise_origin_;
  do_reset(actuated_);
  observed_values_ = measured_values_ = y_;
}

void Plant::actuate() {
  const int n = input_count();
  InputVector& applied = actuated_;
  if (dead_time_periods_ > 0) {
    InputVector& oldest = delay_line_[static_cast<size_t>(delay_head_)];
    for (int i = 0; i < n; ++i) {
      applied[i] = oldest[i];
      oldest[i] = command_[i];
    }
    if (++delay_head_ == dead_time_periods_) delay_head_ = 0;
  } else {
    for (int i = 0; i < n; ++i) applied[i] = command_[i];
  }
  if (has_limits_) {
    // std::clamp keeps a NaN command NaN, so the run reports it as divergence.
    for (int i = 0; i < n; ++i) applied[i] = std::clamp(applied[i], input_min_[i], input_max_[i]);
  }
  if (has_rate_limits_) {
    for (int i = 0; i < n; ++i) {
      applied[i] = previous_actuated_[i] + std::clamp(applied[i] - previous_actuated_[i], -max_change_[i], max_change_[i]);
      previous_actuated_[i] = applied[i];
    }
  }
  if (has_load_)
    for (int i = 0; i < n; ++i) applied[i] += load_[i];
}

void Plant::sample(const OutputVector* output_disturbance) {
  const int n = output_count();
  for (int i = 0; i < n; ++i) observed_values_[i] = y_[i];
  if (output_disturbance)
    for (int i = 0; i < n; ++i) observed_values_[i] += (*output_disturbance)[i];
  for (int i = 0; i < n; ++i) measured_values_[i] = observed_values_[i];
  for (int i = 0; has_sensor_model_ && i < n; ++i) {
    const SensorModel& s = sensors_[static_cast<size_t>(i)];
    double value = measured_values_[i] + sensor_noise_(s.noise_sigma);
    if (s.quantum != 0.0) value = s.quantum * std::round(value / s.quantum);
    measured_values_[i] = value;
  }
  observed_ = &observed_values_;
  measured_ = &measured_values_;
}

Divergence Plant::check_divergence() const {
  // One sum first: any NaN or infinity makes it non-finite, so the common case is one test.
  double sum = 0.0;
  const double* x = state_.data();
  const double* y = y_.data();
  for (int i = 0, n = static_cast<int>(state_.size()); i < n; ++i) sum += x[i];
  for (int i = 0, n = static_cast<int>(y_.size()); i < n; ++i) sum += y[i];
  if (!std::isfinite(sum)) {
    for (int i = 0; i < state_.size(); ++i)
      if (!std::isfinite(state_[i])) return {DivergenceKind::kNonFiniteState, i, state_[i]};
    for (int i = 0; i < y_.size(); ++i)
      if (!std::isfinite(y_[i])) return {DivergenceKind::kNonFiniteOutput, i, y_[i]};
  }
  for (const StateBound& b : bounds_) {
    const double value = state_[b.state];
    if (value < b.min || value > b.max) return {DivergenceKind::kStateBound, b.state, value, b.min, b.max};
  }
  return {};
}

}  // namespace flcgen::sim
