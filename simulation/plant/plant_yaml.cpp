#include "plant/plant_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "common/number_format.hpp"
#include "common/yaml_expression.hpp"
#include "plant/state_space.hpp"
#include "plant/transfer_function.hpp"

namespace flcgen::sim {
namespace {

using Kind = PlantDescription::Kind;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

int index_of(const std::vector<std::string>& names, const YamlValue& key, const char* what) {
  const std::string name = key.as_string();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) key.fail("unknown " + std::string(what) + " '" + name + "'; expected one of " + joined(names));
  return static_cast<int>(it - names.begin());
}

std::string variable_name(const YamlValue& v) {
  const std::string name = v.as_identifier();
  if (const std::string why = check_variable_name(name); !why.empty()) v.fail("'" + name + "' cannot be used: " + why);
  return name;
}

std::vector<std::string> name_list(const YamlValue& v, bool variables) {
  std::vector<std::string> names;
  std::map<std::string, int> seen;
  for (const YamlValue& item : v.items()) {
    const std::string name = variables ? variable_name(item) : item.as_identifier();
    if (!seen.emplace(name, item.where().line).second) item.fail("the name '" + name + "' is listed twice");
    names.push_back(name);
  }
  if (names.empty()) v.fail("expected at least one name");
  return names;
}

// The parameters' slots, for checking expressions as they are read.
class ExpressionChecker {
 public:
  explicit ExpressionChecker(const std::vector<Parameter>& parameters) {
    std::vector<std::string> names;
    for (const Parameter& p : parameters) names.push_back(p.name);
    set_ = std::make_unique<ExpressionSet>(names, std::vector<std::string>(names.size(), "parameter"));
    for (size_t i = 0; i < parameters.size(); ++i) set_->slot(static_cast<int>(i)) = parameters[i].value;
  }

  ParametricValue value(const YamlValue& v) {
    ParametricValue out;
    out.where = v.where();
    if (!v.is_scalar()) v.fail("expected a number or an expression of the parameters");
    const bool plain = v.node().Tag() != "!";
    if (plain) {
      try {
        out.number = v.node().as<double>();
        if (!std::isfinite(out.number)) v.fail("expected a finite number, got '" + v.node().Scalar() + "'");
        return out;
      } catch (const YAML::Exception&) {
        // not a number: an expression
      }
    }
    out.expression = v.node().Scalar();
    out.expression_column = expression_start_column(v);
    try {
      out.number = set_->evaluate(set_->add(out.expression));
    } catch (const ExpressionError& e) {
      fail_expression(v, e);
    }
    if (!std::isfinite(out.number))
      v.fail("'" + out.expression + "' is " + format_number(out.number) +
             " for the parameters' values; expected a finite number");
    return out;
  }

 private:
  std::unique_ptr<ExpressionSet> set_;
};

std::vector<Parameter> parse_parameters(const YamlValue& v) {
  std::vector<Parameter> out;
  for (const auto& [key, item] : named_entries(v)) {
    Parameter p;
    p.name = variable_name(key);
    if (item.is_map()) {
      const MapReader r(item, {"value", "relative_sigma"});
      p.value = r.required("value").as_number();
      if (auto s = r.optional("relative_sigma")) {
        p.relative_sigma = s->as_number();
        if (!(p.relative_sigma >= 0.0 && p.relative_sigma < kMaxRelativeSigma))
          s->fail("expected a relative sigma from 0 to below 1/3 (a perturbation of up to 3 sigma keeps the sign), got " +
                  format_number(p.relative_sigma));
      }
    } else {
      p.value = item.as_number();
    }
    out.push_back(p);
  }
  return out;
}

ParametricMatrix parse_matrix(const YamlValue& v, ExpressionChecker& check, const char* name) {
  ParametricMatrix m;
  const std::vector<YamlValue> rows = v.items();
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::vector<YamlValue> entries = rows[r].items();
    if (r > 0 && entries.size() != m.front().size())
      rows[r].fail(std::string(name) + " row " + std::to_string(r) + " has " + std::to_string(entries.size()) +
                   " entries, row 0 has " + std::to_string(m.front().size()) + "; expected a rectangular matrix");
    std::vector<ParametricValue> row;
    for (const YamlValue& e : entries) row.push_back(check.value(e));
    m.push_back(std::move(row));
  }
  return m;
}

size_t columns(const ParametricMatrix& m) { return m.empty() ? 0 : m.front().size(); }

std::string count(size_t n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); }

void parse_state_space(const MapReader& r, PlantDescription& d, ExpressionChecker& check) {
  const YamlValue a = r.required("A"), b = r.required("B"), c = r.required("C");
  d.A = parse_matrix(a, check, "A");
  d.B = parse_matrix(b, check, "B");
  d.C = parse_matrix(c, check, "C");
  d.where_a = a.where();
  d.where_b = b.where();
  d.where_c = c.where();
  const size_t n = d.A.size();
  if (columns(d.A) != n) a.fail("A must be square; it has " + count(n, "row") + " and " + count(columns(d.A), "column"));
  if (d.B.size() != n) b.fail("B has " + count(d.B.size(), "row") + "; A has " + count(n, "row"));
  if (columns(d.C) != n) c.fail("C has " + count(columns(d.C), "column") + "; A has " + count(n, "column"));
  if (columns(d.B) == 0) b.fail("B has no column: the plant needs at least one input");
  if (auto dv = r.optional("D")) {
    d.D = parse_matrix(*dv, check, "D");
    d.where_d = dv->where();
    if (d.D.size() != d.C.size()) dv->fail("D has " + count(d.D.size(), "row") + "; C has " + count(d.C.size(), "row"));
    if (columns(d.D) != columns(d.B))
      dv->fail("D has " + count(columns(d.D), "column") + "; B has " + count(columns(d.B), "column"));
  }
  if (n > static_cast<size_t>(kMaxStates) || columns(d.B) > static_cast<size_t>(kMaxInputs) ||
      d.C.size() > static_cast<size_t>(kMaxOutputs))
    a.fail("the model has " + count(n, "state") + ", " + count(columns(d.B), "input") + " and " +
           count(d.C.size(), "output") + "; at most " + std::to_string(kMaxStates) + ", " + std::to_string(kMaxInputs) +
           " and " + std::to_string(kMaxOutputs) + " are supported");
  const auto names = [&](const char* key, size_t expected, std::vector<std::string>& out) {
    if (auto v = r.optional(key)) {
      out = name_list(*v, false);
      if (out.size() != expected) v->fail("expected " + std::to_string(expected) + " names, got " + std::to_string(out.size()));
    }
  };
  names("states", n, d.names.states);
  names("inputs", columns(d.B), d.names.inputs);
  names("outputs", d.C.size(), d.names.outputs);
}

void parse_transfer_function(const MapReader& r, PlantDescription& d, ExpressionChecker& check) {
  const YamlValue num = r.required("numerator"), den = r.required("denominator");
  for (const YamlValue& v : num.items()) d.numerator.push_back(check.value(v));
  for (const YamlValue& v : den.items()) d.denominator.push_back(check.value(v));
  d.where_numerator = num.where();
  d.where_denominator = den.where();
  if (d.numerator.empty()) num.fail("expected at least one coefficient");
  if (d.denominator.empty()) den.fail("expected at least one coefficient");
  TransferFunction tf;
  for (const ParametricValue& v : d.numerator) tf.numerator.push_back(v.number);
  for (const ParametricValue& v : d.denominator) tf.denominator.push_back(v.number);
  try {
    const ContinuousStateSpace ss = to_state_space(tf);
    const auto one = [&](const char* key, std::vector<std::string>& out) {
      if (auto v = r.optional(key)) {
        out = name_list(*v, false);
        if (out.size() != 1) v->fail("a transfer function has one " + std::string(key).substr(0, std::string(key).size() - 1) + "; got " + std::to_string(out.size()) + " names");
      }
    };
    one("inputs", d.names.inputs);
    one("outputs", d.names.outputs);
    if (auto v = r.optional("states")) {
      d.names.states = name_list(*v, false);
      if (static_cast<int>(d.names.states.size()) != ss.states())
        v->fail("the transfer function has " + count(static_cast<size_t>(ss.states()), "state") + " (the denominator's degree); got " +
                std::to_string(d.names.states.size()) + " names");
    }
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    (message.find("improper") != std::string::npos || message.find("numerator") != std::string::npos ? num : den).fail(message);
  }
}

std::string expression_text(const YamlValue& v) {
  if (!v.is_scalar()) v.fail("expected an expression");
  return v.node().Scalar();
}

void parse_ode(const MapReader& r, PlantDescription& d, const YamlValue& section) {
  OdeModel& m = d.ode;
  m.states = name_list(r.required("states"), true);
  m.inputs = name_list(r.required("inputs"), true);
  m.parameters = d.parameters;
  if (m.states.size() > static_cast<size_t>(kMaxStates) || m.inputs.size() > static_cast<size_t>(kMaxInputs))
    section.fail("the model has " + count(m.states.size(), "state") + " and " + count(m.inputs.size(), "input") +
                 "; at most " + std::to_string(kMaxStates) + " and " + std::to_string(kMaxInputs) + " are supported");
  // YAML::Node assignment writes through to the document, so nodes are kept by construction only.
  std::vector<YamlValue> definition_nodes, output_nodes;
  std::vector<std::optional<YamlValue>> derivative_nodes(m.states.size());
  if (auto defs = r.optional("definitions")) {
    for (const auto& [key, item] : named_entries(*defs)) {
      m.definitions.push_back({variable_name(key), expression_text(item)});
      definition_nodes.push_back(item);
    }
  }
  const YamlValue derivatives = r.required("derivatives");
  m.derivatives.assign(m.states.size(), "");
  std::vector<bool> given(m.states.size(), false);
  for (const auto& [key, item] : named_entries(derivatives)) {
    const int i = index_of(m.states, key, "state");
    m.derivatives[static_cast<size_t>(i)] = expression_text(item);
    derivative_nodes[static_cast<size_t>(i)].emplace(item);
    given[static_cast<size_t>(i)] = true;
  }
  for (size_t i = 0; i < given.size(); ++i)
    if (!given[i]) derivatives.fail("missing the derivative of state '" + m.states[i] + "'");
  if (auto outs = r.optional("outputs")) {
    for (const auto& [key, item] : named_entries(*outs)) {
      m.outputs.push_back({key.as_identifier(), expression_text(item)});
      output_nodes.push_back(item);
    }
    if (m.outputs.empty()) outs->fail("expected at least one output");
    if (m.outputs.size() > static_cast<size_t>(kMaxOutputs))
      outs->fail("at most " + std::to_string(kMaxOutputs) + " outputs are supported");
  } else if (m.states.size() > static_cast<size_t>(kMaxOutputs)) {
    section.fail("the states are the outputs unless `outputs` says otherwise, and at most " +
                 std::to_string(kMaxOutputs) + " outputs are supported");
  }
  if (auto clamp = r.optional("clamp")) {
    for (const auto& [key, item] : named_entries(*clamp)) {
      StateClamp c;
      c.state = index_of(m.states, key, "state");
      const std::vector<YamlValue> ends = item.items(2);
      if (!ends[0].node().IsNull()) c.min = ends[0].as_number();
      if (!ends[1].node().IsNull()) c.max = ends[1].as_number();
      if (!(c.min <= c.max)) item.fail("expected [min, max] with min <= max (null for no bound)");
      m.clamps.push_back(c);
    }
  }
  if (auto s = r.optional("substeps")) {
    m.substeps = s->as_integer();
    if (m.substeps < 1 || m.substeps > 1000) s->fail("expected an integer from 1 to 1000, got " + std::to_string(m.substeps));
  }
  try {
    OdeFunctions check(m);
    // A first evaluation at the initial state catches a model that is not even finite there.
    (void)check;
  } catch (const ModelExpressionError& e) {
    const ExpressionSite site = e.site();
    const size_t i = static_cast<size_t>(site.index);
    const YamlValue& node = site.part == ExpressionSite::Part::kDefinition ? definition_nodes[i]
                            : site.part == ExpressionSite::Part::kDerivative ? *derivative_nodes[i]
                                                                             : output_nodes[i];
    fail_expression(node, e);
  } catch (const std::invalid_argument& e) {
    section.fail(e.what());
  }
}

void parse_differential_drive(const MapReader& r, PlantDescription& d) {
  DifferentialDriveModel& m = d.drive;
  const auto positive = [&](const char* key, double& out) {
    const YamlValue v = r.required(key);
    out = v.as_number();
    if (!(out > 0.0)) v.fail("expected a number > 0, got " + format_number(out));
  };
  const auto non_negative = [&](const char* key, double& out) {
    if (auto v = r.optional(key)) {
      out = v->as_number();
      if (!(out >= 0.0)) v->fail("expected a number >= 0, got " + format_number(out));
    }
  };
  positive("wheel_radius_m", m.wheel_radius_m);
  positive("track_width_m", m.track_width_m);
  non_negative("motor_time_constant_s", m.motor_time_constant_s);
  non_negative("wheel_speed_noise_radps", m.wheel_speed_noise_radps);
  non_negative("wheel_radius_tolerance", m.wheel_radius_tolerance);
  if (auto v = r.optional("encoder_counts_per_rev")) {
    m.encoder_counts_per_rev = v->as_integer();
    if (m.encoder_counts_per_rev < 0) v->fail("expected an integer >= 0 (0: no encoder)");
  }
  if (auto v = r.optional("substeps")) {
    m.substeps = v->as_integer();
    if (m.substeps < 1 || m.substeps > 1000) v->fail("expected an integer from 1 to 1000");
  }
}

std::vector<double> values_by_name(const YamlValue& v, const std::vector<std::string>& names, const char* what) {
  std::vector<double> out(names.size(), 0.0);
  if (v.is_sequence()) return v.numbers(static_cast<int>(names.size()));
  for (const auto& [key, item] : named_entries(v)) out[static_cast<size_t>(index_of(names, key, what))] = item.as_number();
  return out;
}

void parse_options(const MapReader& r, PlantDescription& d, const PlantSignature& s) {
  PlantOptions& o = d.options;
  if (auto v = r.optional("actuators")) {
    o.actuators.assign(s.inputs.size(), ActuatorLimits{});
    for (const auto& [key, item] : named_entries(*v)) {
      ActuatorLimits& a = o.actuators[static_cast<size_t>(index_of(s.inputs, key, "input"))];
      const MapReader ar(item, {"min", "max", "rate_per_s"});
      if (auto x = ar.optional("min")) a.min = x->as_number();
      if (auto x = ar.optional("max")) a.max = x->as_number();
      if (!(a.min < a.max)) item.fail("expected min < max, got " + format_number(a.min) + " and " + format_number(a.max));
      if (auto x = ar.optional("rate_per_s")) {
        a.rate_per_s = x->as_number();
        if (!(a.rate_per_s > 0.0)) x->fail("expected a rate > 0, got " + format_number(a.rate_per_s));
      }
    }
  }
  if (auto v = r.optional("sensors")) {
    o.sensors.assign(s.outputs.size(), SensorModel{});
    for (const auto& [key, item] : named_entries(*v)) {
      SensorModel& m = o.sensors[static_cast<size_t>(index_of(s.outputs, key, "output"))];
      const MapReader sr(item, {"noise_sigma", "quantum"});
      if (auto x = sr.optional("noise_sigma")) {
        m.noise_sigma = x->as_number();
        if (!(m.noise_sigma >= 0.0)) x->fail("expected a sigma >= 0");
      }
      if (auto x = sr.optional("quantum")) {
        m.quantum = x->as_number();
        if (!(m.quantum >= 0.0)) x->fail("expected a quantum >= 0 (0: no quantization)");
      }
    }
  }
  const auto dead_s = r.optional("dead_time_s"), dead_periods = r.optional("dead_time_periods");
  if (dead_s && dead_periods) dead_periods->fail("give the dead time in seconds or in periods, not both");
  if (dead_s) {
    o.dead_time.in_seconds = true;
    o.dead_time.seconds = dead_s->as_number();
    if (!(o.dead_time.seconds >= 0.0)) dead_s->fail("expected a dead time >= 0");
  }
  if (dead_periods) {
    o.dead_time.periods = dead_periods->as_integer();
    if (o.dead_time.periods < 0 || o.dead_time.periods > 100000) dead_periods->fail("expected an integer from 0 to 100000");
  }
  if (auto v = r.optional("initial_state")) o.initial_state = values_by_name(*v, s.states, "state");
  if (auto v = r.optional("initial_input")) o.initial_input = values_by_name(*v, s.inputs, "input");
  if (auto v = r.optional("divergence_bounds")) {
    for (const auto& [key, item] : named_entries(*v)) {
      StateBound b;
      b.state = index_of(s.states, key, "state");
      const std::pair<double, double> range = item.range();
      b.min = range.first;
      b.max = range.second;
      o.divergence_bounds.push_back(b);
    }
  }
}

std::vector<const char*> keys_of(Kind kind) {
  std::vector<const char*> keys = {"type",          "parameters",    "actuators",         "sensors",
                                   "dead_time_s",   "dead_time_periods", "initial_state", "initial_input",
                                   "divergence_bounds"};
  const auto add = [&](std::initializer_list<const char*> more) { keys.insert(keys.end(), more); };
  switch (kind) {
    case Kind::kStateSpace: add({"A", "B", "C", "D", "states", "inputs", "outputs"}); break;
    case Kind::kTransferFunction: add({"numerator", "denominator", "states", "inputs", "outputs"}); break;
    case Kind::kOde: add({"states", "inputs", "definitions", "derivatives", "outputs", "clamp", "substeps"}); break;
    case Kind::kDifferentialDrive:
      add({"wheel_radius_m", "track_width_m", "motor_time_constant_s", "encoder_counts_per_rev",
           "wheel_speed_noise_radps", "wheel_radius_tolerance", "substeps"});
      break;
  }
  return keys;
}

}  // namespace

PlantDescription parse_plant(const YamlValue& value) {
  if (!value.is_map()) value.fail("expected a mapping with a `type`");
  // The type decides which keys the section may have, so it is read before the section is checked.
  const YAML::Node type_node = value.node()["type"];
  if (!type_node) value.fail("missing required field 'type'");
  const YamlValue type_value(type_node, value.file(), value.context().empty() ? "type" : value.context() + ".type");
  PlantDescription d;
  d.where = value.where();
  const std::string type = type_value.as_choice({"state_space", "transfer_function", "ode", "differential_drive"});
  d.kind = type == "state_space" ? Kind::kStateSpace
           : type == "transfer_function" ? Kind::kTransferFunction
           : type == "ode" ? Kind::kOde
                           : Kind::kDifferentialDrive;
  const MapReader r(value, keys_of(d.kind));  // the keys this type allows, with a hint for typos
  if (auto p = r.optional("parameters")) {
    if (d.kind == Kind::kDifferentialDrive) p->fail("the differential_drive plant has typed fields instead of parameters");
    d.parameters = parse_parameters(*p);
  }
  ExpressionChecker check(d.parameters);
  switch (d.kind) {
    case Kind::kStateSpace: parse_state_space(r, d, check); break;
    case Kind::kTransferFunction: parse_transfer_function(r, d, check); break;
    case Kind::kOde: parse_ode(r, d, value); break;
    case Kind::kDifferentialDrive: parse_differential_drive(r, d); break;
  }
  parse_options(r, d, d.signature());
  return d;
}

}  // namespace flcgen::sim
