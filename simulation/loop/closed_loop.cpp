#include "loop/closed_loop.hpp"

#include "common/number_format.hpp"

namespace flcgen::sim {

void Trace::start(int outputs, int inputs, long rows) {
  outputs_ = outputs;
  inputs_ = inputs;
  width_ = 2 + 2L * outputs + 2L * inputs;
  rows_ = 0;
  data_.clear();
  data_.reserve(static_cast<size_t>(rows * width_));
}

void Trace::add(double t, double reference, const OutputVector& true_outputs, const OutputVector& measured,
                const InputVector& command, const InputVector& applied) {
  data_.push_back(t);
  data_.push_back(reference);
  for (int i = 0; i < outputs_; ++i) data_.push_back(true_outputs[i]);
  for (int i = 0; i < outputs_; ++i) data_.push_back(measured[i]);
  for (int i = 0; i < inputs_; ++i) data_.push_back(command[i]);
  for (int i = 0; i < inputs_; ++i) data_.push_back(applied[i]);
  ++rows_;
}

std::vector<std::string> Trace::column_names(const PlantSignature& signature) const {
  std::vector<std::string> names = {"t_s", "reference"};
  for (const std::string& o : signature.outputs) names.push_back(o);
  for (const std::string& o : signature.outputs) names.push_back(o + "_measured");
  for (const std::string& i : signature.inputs) names.push_back(i);
  for (const std::string& i : signature.inputs) names.push_back(i + "_applied");
  return names;
}

namespace detail {

void check_loop(const Plant& plant, const std::vector<Disturbance>& disturbances, const LoopOptions& options) {
  if (options.tracked_output < 0 || options.tracked_output >= plant.output_count())
    throw std::invalid_argument("the tracked output " + std::to_string(options.tracked_output) +
                                " is not an output of the plant");
  for (const Disturbance& d : disturbances) {
    const int channels = d.target == Disturbance::Target::kInput ? plant.input_count() : plant.output_count();
    if (d.channel < 0 || d.channel >= channels)
      throw std::invalid_argument("a disturbance acts on channel " + std::to_string(d.channel) +
                                  ", which the plant does not have");
  }
  for (const OutputLimit& l : options.output_limits)
    if (l.output < 0 || l.output >= plant.output_count())
      throw std::invalid_argument("an output limit names output " + std::to_string(l.output) +
                                  ", which the plant does not have");
  if (!(options.duration_s >= 0.0)) throw std::invalid_argument("the duration must be >= 0");
}

bool outputs_violate(const OutputVector& y, const std::vector<OutputLimit>& limits) {
  for (const OutputLimit& l : limits)
    if (y[l.output] < l.min || y[l.output] > l.max) return true;
  return false;
}

bool commands_violate(const InputVector& u, const std::vector<ActuatorLimits>& actuators) {
  for (int i = 0; i < u.size(); ++i) {
    const ActuatorLimits& a = actuators[static_cast<size_t>(i)];
    if (u[i] < a.min || u[i] > a.max) return true;
  }
  return false;
}

std::string describe_command(const InputVector& u, const PlantSignature& signature) {
  for (int i = 0; i < u.size(); ++i)
    if (!std::isfinite(u[i]))
      return "the controller's command for input '" + signature.inputs[static_cast<size_t>(i)] + "' is " +
             format_number(u[i]);
  return "the controller's command is not finite";
}

}  // namespace detail
}  // namespace flcgen::sim
