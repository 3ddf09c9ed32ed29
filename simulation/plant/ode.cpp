#include "plant/ode.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace flcgen::sim {
namespace {

std::vector<std::string> slot_names(const OdeModel& m) {
  std::vector<std::string> names = m.states;
  names.insert(names.end(), m.inputs.begin(), m.inputs.end());
  for (const Parameter& p : m.parameters) names.push_back(p.name);
  for (const NamedExpression& d : m.definitions) names.push_back(d.name);
  names.push_back("t");
  return names;
}

std::vector<std::string> slot_kinds(const OdeModel& m) {
  std::vector<std::string> kinds(m.states.size(), "state");
  kinds.insert(kinds.end(), m.inputs.size(), "input");
  kinds.insert(kinds.end(), m.parameters.size(), "parameter");
  kinds.insert(kinds.end(), m.definitions.size(), "definition");
  kinds.push_back("time");
  return kinds;
}

void check_names(const OdeModel& m) {
  std::set<std::string> seen;
  for (const std::string& name : slot_names(m)) {
    if (const std::string why = check_variable_name(name); !why.empty())
      throw std::invalid_argument("'" + name + "' cannot name a variable: " + why);
    if (!seen.insert(name).second)
      throw std::invalid_argument("the name '" + name + "' is used twice (states, inputs, parameters, definitions and t share one namespace)");
  }
  if (m.states.empty()) throw std::invalid_argument("the model has no state");
  if (m.derivatives.size() != m.states.size())
    throw std::invalid_argument("expected one derivative per state: " + std::to_string(m.states.size()) +
                                " states, " + std::to_string(m.derivatives.size()) + " derivatives");
  if (m.substeps < 1) throw std::invalid_argument("substeps must be >= 1");
}

}  // namespace

PlantSignature ode_signature(const OdeModel& m) {
  PlantSignature s;
  s.states = m.states;
  s.inputs = m.inputs;
  if (m.outputs.empty()) s.outputs = m.states;
  for (const NamedExpression& o : m.outputs) s.outputs.push_back(o.name);
  return s;
}

OdeFunctions::OdeFunctions(const OdeModel& m)
    : states_(static_cast<int>(m.states.size())),
      inputs_(static_cast<int>(m.inputs.size())),
      parameters_(static_cast<int>(m.parameters.size())),
      definitions_(static_cast<int>(m.definitions.size())),
      outputs_(static_cast<int>(m.outputs.size())),
      time_slot_(states_ + inputs_ + parameters_ + definitions_),
      set_((check_names(m), slot_names(m)), slot_kinds(m)) {
  const auto compile = [&](const std::string& text, ExpressionSite site) {
    try {
      set_.add(text);
    } catch (const ExpressionError& e) {
      throw ModelExpressionError(e, site);
    }
  };
  std::string definitions;
  for (int i = 0; i < definitions_; ++i) {
    const NamedExpression& d = m.definitions[static_cast<size_t>(i)];
    compile(d.expression, {ExpressionSite::Part::kDefinition, i});
    definitions += d.name + " = (" + d.expression + "), ";
  }
  std::string derivatives = definitions, outputs = definitions;
  for (int i = 0; i < states_; ++i) {
    compile(m.derivatives[static_cast<size_t>(i)], {ExpressionSite::Part::kDerivative, i});
    derivatives += (i ? ", (" : "(") + m.derivatives[static_cast<size_t>(i)] + ")";
  }
  for (int i = 0; i < outputs_; ++i) {
    compile(m.outputs[static_cast<size_t>(i)].expression, {ExpressionSite::Part::kOutput, i});
    outputs += (i ? ", (" : "(") + m.outputs[static_cast<size_t>(i)].expression + ")";
  }
  derivative_list_ = set_.add_list(derivatives, definitions_ + states_);
  if (outputs_ > 0) output_list_ = set_.add_list(outputs, definitions_ + outputs_);
  std::vector<double> nominal;
  for (const Parameter& p : m.parameters) nominal.push_back(p.value);
  set_parameters(nominal);
}

void OdeFunctions::set_parameters(const std::vector<double>& values) {
  for (int i = 0; i < parameters_; ++i) set_.slot(states_ + inputs_ + i) = values[static_cast<size_t>(i)];
}

void OdeFunctions::load(const double* x, const double* u, double t) {
  double* slots = set_.slots();
  std::copy(x, x + states_, slots);
  std::copy(u, u + inputs_, slots + states_);
  slots[time_slot_] = t;
}

void OdeFunctions::derivatives(const double* x, const double* u, double t, double* dx) {
  load(x, u, t);
  const double* results = set_.evaluate_list(derivative_list_);
  std::copy(results + definitions_, results + definitions_ + states_, dx);
}

void OdeFunctions::outputs(const double* x, const double* u, double t, double* y) {
  if (outputs_ == 0) {
    std::copy(x, x + states_, y);
    return;
  }
  load(x, u, t);
  const double* results = set_.evaluate_list(output_list_);
  std::copy(results + definitions_, results + definitions_ + outputs_, y);
}

OdePlant::OdePlant(const OdeModel& model, const PlantOptions& options, double period_s, const Variant& variant)
    : Plant(ode_signature(model), options, period_s, variant),
      functions_(model),
      clamps_(model.clamps),
      substeps_(model.substeps) {
  for (const StateClamp& c : clamps_)
    if (c.state < 0 || c.state >= state_count()) throw std::invalid_argument("a clamp names a state the model lacks");
  functions_.set_parameters(parameter_values(model.parameters, variant));
  do_reset(applied_inputs());
}

void OdePlant::compute_outputs(const InputVector& u) { functions_.outputs(state_.data(), u.data(), time_s(), y_.data()); }

void OdePlant::do_reset(const InputVector& u) { compute_outputs(u); }

void OdePlant::do_step(const InputVector& u) {
  const int n = state_count();
  const double h = period_s() / substeps_;
  double t = time_s();
  StateVector k1(n), k2(n), k3(n), k4(n), stage(n);
  for (int s = 0; s < substeps_; ++s) {
    functions_.derivatives(state_.data(), u.data(), t, k1.data());
    stage = state_ + (0.5 * h) * k1;
    functions_.derivatives(stage.data(), u.data(), t + 0.5 * h, k2.data());
    stage = state_ + (0.5 * h) * k2;
    functions_.derivatives(stage.data(), u.data(), t + 0.5 * h, k3.data());
    stage = state_ + h * k3;
    functions_.derivatives(stage.data(), u.data(), t + h, k4.data());
    state_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    for (const StateClamp& c : clamps_) state_[c.state] = std::clamp(state_[c.state], c.min, c.max);
    t = time_s() + static_cast<double>(s + 1) * h;
  }
  // time_s() still reads t_k here: the base advances its clock after do_step.
  functions_.outputs(state_.data(), u.data(), time_s() + period_s(), y_.data());
}

}  // namespace flcgen::sim
