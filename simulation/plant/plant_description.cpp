#include "plant/plant_description.hpp"

#include <cmath>
#include <stdexcept>

#include "common/expression.hpp"
#include "common/number_format.hpp"
#include "plant/state_space.hpp"
#include "plant/transfer_function.hpp"

namespace flcgen::sim {
namespace {

// Evaluates the numbers and parameter expressions of a linear model for one variant.
class ParameterEvaluator {
 public:
  ParameterEvaluator(const std::vector<Parameter>& parameters, const std::vector<double>& values)
      : set_(names(parameters), std::vector<std::string>(parameters.size(), "parameter")) {
    for (size_t i = 0; i < values.size(); ++i) set_.slot(static_cast<int>(i)) = values[i];
  }

  double operator()(const ParametricValue& v) {
    if (v.expression.empty()) return v.number;
    double value = 0.0;
    try {
      value = set_.evaluate(set_.add(v.expression));
    } catch (const ExpressionError& e) {
      // parse_plant has compiled every expression already; this is a model built in code.
      throw SpecError(v.where, e.what());
    }
    if (!std::isfinite(value))
      throw SpecError(v.where, "'" + v.expression + "' is " + format_number(value) +
                                   " for these parameter values; expected a finite number");
    return value;
  }

  Eigen::MatrixXd matrix(const ParametricMatrix& m, Eigen::Index rows_if_empty, Eigen::Index cols_if_empty) {
    if (m.empty()) return Eigen::MatrixXd::Zero(rows_if_empty, cols_if_empty);
    Eigen::MatrixXd out(static_cast<Eigen::Index>(m.size()), static_cast<Eigen::Index>(m.front().size()));
    for (size_t r = 0; r < m.size(); ++r)
      for (size_t c = 0; c < m[r].size(); ++c) out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = (*this)(m[r][c]);
    return out;
  }

 private:
  static std::vector<std::string> names(const std::vector<Parameter>& parameters) {
    std::vector<std::string> out;
    for (const Parameter& p : parameters) out.push_back(p.name);
    return out;
  }
  ExpressionSet set_;
};

ContinuousStateSpace linear_model(const PlantDescription& d, const Variant& variant) {
  ParameterEvaluator evaluate(d.parameters, parameter_values(d.parameters, variant));
  if (d.kind == PlantDescription::Kind::kTransferFunction) {
    TransferFunction tf;
    for (const ParametricValue& v : d.numerator) tf.numerator.push_back(evaluate(v));
    for (const ParametricValue& v : d.denominator) tf.denominator.push_back(evaluate(v));
    try {
      return to_state_space(tf);
    } catch (const std::invalid_argument& e) {
      throw SpecError(std::string(e.what()).find("numerator") != std::string::npos ? d.where_numerator : d.where_denominator,
                      e.what());
    }
  }
  ContinuousStateSpace ss;
  ss.A = evaluate.matrix(d.A, 0, 0);
  ss.B = evaluate.matrix(d.B, ss.A.rows(), 0);
  ss.C = evaluate.matrix(d.C, 0, ss.A.rows());
  ss.D = evaluate.matrix(d.D, ss.C.rows(), ss.B.cols());
  return ss;
}

PlantSignature linear_signature(const PlantDescription& d, const ContinuousStateSpace& ss) {
  PlantSignature s = default_signature(ss.states(), ss.inputs(), ss.outputs());
  if (!d.names.states.empty()) s.states = d.names.states;
  if (!d.names.inputs.empty()) s.inputs = d.names.inputs;
  if (!d.names.outputs.empty()) s.outputs = d.names.outputs;
  return s;
}

}  // namespace

const char* plant_kind_name(PlantDescription::Kind kind) {
  switch (kind) {
    case PlantDescription::Kind::kStateSpace: return "state_space";
    case PlantDescription::Kind::kTransferFunction: return "transfer_function";
    case PlantDescription::Kind::kOde: return "ode";
    case PlantDescription::Kind::kDifferentialDrive: return "differential_drive";
  }
  return "unknown";
}

PlantSignature PlantDescription::signature() const {
  switch (kind) {
    case Kind::kOde: return ode_signature(ode);
    case Kind::kDifferentialDrive: return differential_drive_signature();
    case Kind::kStateSpace:
    case Kind::kTransferFunction: return linear_signature(*this, linear_model(*this, Variant::nominal()));
  }
  return {};
}

std::unique_ptr<Plant> instantiate(const PlantDescription& d, double period_s, const Variant& variant) {
  try {
    switch (d.kind) {
      case PlantDescription::Kind::kStateSpace:
      case PlantDescription::Kind::kTransferFunction: {
        const ContinuousStateSpace ss = linear_model(d, variant);
        try {
          check_state_space(ss);
        } catch (const std::invalid_argument& e) {
          throw SpecError(d.kind == PlantDescription::Kind::kTransferFunction ? d.where_denominator : d.where, e.what());
        }
        return std::make_unique<StateSpacePlant>(ss, linear_signature(d, ss), d.options, period_s, variant);
      }
      case PlantDescription::Kind::kOde: return std::make_unique<OdePlant>(d.ode, d.options, period_s, variant);
      case PlantDescription::Kind::kDifferentialDrive:
        return std::make_unique<DifferentialDrivePlant>(d.drive, d.options, period_s, variant);
    }
  } catch (const std::domain_error& e) {
    throw SpecError(d.where, std::string("plant: ") + e.what());
  } catch (const ModelExpressionError& e) {
    throw SpecError(d.where, std::string("plant: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw SpecError(d.where, std::string("plant: ") + e.what());
  }
  throw SpecError(d.where, "plant: unknown kind");
}

void check_plant(const PlantDescription& description, double period_s) { (void)instantiate(description, period_s); }

}  // namespace flcgen::sim
