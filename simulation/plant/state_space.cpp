#include "plant/state_space.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

namespace flcgen::sim {
namespace {

std::string rows_text(Eigen::Index n) { return std::to_string(n) + (n == 1 ? " row" : " rows"); }
std::string columns_text(Eigen::Index n) { return std::to_string(n) + (n == 1 ? " column" : " columns"); }

void require_finite(const Eigen::MatrixXd& m, const char* name) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      if (!std::isfinite(m(r, c)))
        throw std::invalid_argument(std::string(name) + "[" + std::to_string(r) + "][" + std::to_string(c) +
                                    "] is not a finite number");
}

}  // namespace

void check_state_space(const ContinuousStateSpace& m) {
  const Eigen::Index n = m.A.rows();
  if (m.A.cols() != n) throw std::invalid_argument("A must be square; it has " + rows_text(n) + " and " + columns_text(m.A.cols()));
  if (m.B.rows() != n) throw std::invalid_argument("B has " + rows_text(m.B.rows()) + "; A has " + rows_text(n));
  if (m.C.cols() != n) throw std::invalid_argument("C has " + columns_text(m.C.cols()) + "; A has " + columns_text(n));
  if (m.D.rows() != m.C.rows()) throw std::invalid_argument("D has " + rows_text(m.D.rows()) + "; C has " + rows_text(m.C.rows()));
  if (m.D.cols() != m.B.cols()) throw std::invalid_argument("D has " + columns_text(m.D.cols()) + "; B has " + columns_text(m.B.cols()));
  if (n > kMaxStates || m.B.cols() > kMaxInputs || m.C.rows() > kMaxOutputs)
    throw std::invalid_argument("the model has " + std::to_string(n) + " states, " + std::to_string(m.B.cols()) +
                                " inputs and " + std::to_string(m.C.rows()) + " outputs; at most " +
                                std::to_string(kMaxStates) + ", " + std::to_string(kMaxInputs) + " and " +
                                std::to_string(kMaxOutputs) + " are supported");
  if (m.B.cols() == 0) throw std::invalid_argument("the model has no input");
  if (m.C.rows() == 0) throw std::invalid_argument("the model has no output");
  require_finite(m.A, "A");
  require_finite(m.B, "B");
  require_finite(m.C, "C");
  require_finite(m.D, "D");
}

DiscreteStateSpace discretize_zoh(const ContinuousStateSpace& m, double period_s) {
  check_state_space(m);
  const Eigen::Index n = m.A.rows(), inputs = m.B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + inputs, n + inputs);
  augmented.topLeftCorner(n, n) = m.A * period_s;
  augmented.topRightCorner(n, inputs) = m.B * period_s;
  const Eigen::MatrixXd exponential = augmented.exp();
  if (!exponential.allFinite())
    throw std::domain_error("the zero-order-hold discretisation overflows: e^(A T) is not finite for T = " +
                            std::to_string(period_s) + " s (the model grows by more than 1e308 in one period)");
  DiscreteStateSpace d;
  d.Ad = exponential.topLeftCorner(n, n);
  d.Bd = exponential.topRightCorner(n, inputs);
  d.C = m.C;
  d.D = m.D;
  return d;
}

double spectral_abscissa(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return -std::numeric_limits<double>::infinity();
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, false);
  return solver.eigenvalues().real().maxCoeff();
}

PlantSignature default_signature(int states, int inputs, int outputs) {
  PlantSignature s;
  for (int i = 1; i <= states; ++i) s.states.push_back("x" + std::to_string(i));
  for (int i = 1; i <= inputs; ++i) s.inputs.push_back("u" + std::to_string(i));
  for (int i = 1; i <= outputs; ++i) s.outputs.push_back("y" + std::to_string(i));
  return s;
}

StateSpacePlant::StateSpacePlant(const ContinuousStateSpace& model, PlantSignature signature,
                                 const PlantOptions& options, double period_s, const Variant& variant)
    : Plant(std::move(signature), options, period_s, variant), discrete_(discretize_zoh(model, period_s)) {
  if (model.states() != state_count() || model.inputs() != input_count() || model.outputs() != output_count())
    throw std::invalid_argument("the signature's names do not match the model's sizes");
  has_feedthrough_ = !discrete_.D.isZero(0.0);
  const int n = state_count(), m = input_count(), p = output_count();
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) ad_[r][c] = discrete_.Ad(r, c);
    for (int c = 0; c < m; ++c) bd_[r][c] = discrete_.Bd(r, c);
  }
  for (int r = 0; r < p; ++r) {
    for (int c = 0; c < n; ++c) c_[r][c] = discrete_.C(r, c);
    for (int c = 0; c < m; ++c) d_[r][c] = discrete_.D(r, c);
  }
  do_reset(applied_inputs());
}

// Plain loops rather than Eigen products: for a handful of states Eigen's general
// matrix-vector kernel costs more to set up than the arithmetic, and with the state count a
// template argument the compiler unrolls them completely.
template <int kStates>
void StateSpacePlant::compute_outputs(const InputVector& u) {
  const int n = kStates > 0 ? kStates : state_count(), p = output_count(), m = input_count();
  const double* x = state_.data();
  const double* input = u.data();
  double* y = y_.data();
  for (int r = 0; r < p; ++r) {
    double sum = 0.0;
    for (int c = 0; c < n; ++c) sum += c_[r][c] * x[c];
    if (has_feedthrough_)
      for (int c = 0; c < m; ++c) sum += d_[r][c] * input[c];
    y[r] = sum;
  }
}

template <int kStates>
void StateSpacePlant::advance(const InputVector& u) {
  const int n = kStates > 0 ? kStates : state_count(), m = input_count();
  double* x = state_.data();
  const double* input = u.data();
  double next[kMaxStates];
  for (int r = 0; r < n; ++r) {
    double sum = 0.0;
    for (int c = 0; c < n; ++c) sum += ad_[r][c] * x[c];
    if (m == 1) {
      sum += bd_[r][0] * input[0];
    } else {
      for (int c = 0; c < m; ++c) sum += bd_[r][c] * input[c];
    }
    next[r] = sum;
  }
  for (int r = 0; r < n; ++r) x[r] = next[r];
  compute_outputs<kStates>(u);
}

void StateSpacePlant::do_step(const InputVector& u) {
  switch (state_count()) {
    case 1: advance<1>(u); break;
    case 2: advance<2>(u); break;
    case 3: advance<3>(u); break;
    case 4: advance<4>(u); break;
    default: advance<0>(u); break;
  }
}

void StateSpacePlant::do_reset(const InputVector& u) { compute_outputs<0>(u); }

}  // namespace flcgen::sim
