// Linear time-invariant plants: x' = A x + B u, y = C x + D u, simulated exactly.
//
// The continuous model is discretised once for the control period T with a zero-order hold on
// the input, through the exponential of the augmented matrix
//
//   exp([[A, B], [0, 0]] T) = [[Ad, Bd], [0, I]],   Ad = e^{A T},  Bd = int_0^T e^{A s} ds B,
//
// so a step of the simulation is the exact solution of the ODE for an input held over the
// period, whatever the period and however stiff A is: no integration error to tune away.
#pragma once

#include <Eigen/Core>

#include "plant/plant.hpp"

namespace flcgen::sim {

struct ContinuousStateSpace {
  Eigen::MatrixXd A, B, C, D;

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
};

struct DiscreteStateSpace {
  StateMatrix Ad;
  InputMatrix Bd;
  OutputMatrix C;
  FeedthroughMatrix D;
};

// Throws std::invalid_argument naming the first mismatch ("B has 1 row; A has 2"), a size beyond
// the library's maximum, or a non-finite entry.
void check_state_space(const ContinuousStateSpace& model);

// Throws std::domain_error when the exponential overflows (e.g. a very unstable A with a long
// period), so the caller can say so instead of simulating infinities.
DiscreteStateSpace discretize_zoh(const ContinuousStateSpace& model, double period_s);

// The largest real part of A's eigenvalues; >= 0 means not asymptotically stable. Not an error
// in itself: an inverted pendulum is a plant worth controlling.
double spectral_abscissa(const Eigen::MatrixXd& A);

class StateSpacePlant final : public Plant {
 public:
  StateSpacePlant(const ContinuousStateSpace& model, PlantSignature signature, const PlantOptions& options,
                  double period_s, const Variant& variant = {});

  const DiscreteStateSpace& discrete() const { return discrete_; }

 private:
  void do_step(const InputVector& applied) override;
  void do_reset(const InputVector& applied) override;
  // kStates > 0: the loops have a compile-time length and unroll; 0: the runtime size.
  template <int kStates>
  void advance(const InputVector& applied);
  template <int kStates>
  void compute_outputs(const InputVector& applied);

  DiscreteStateSpace discrete_;
  // The same matrices row-major with a fixed stride, so an entry's address is a constant offset
  // from its row's: what the unrolled kernels index.
  double ad_[kMaxStates][kMaxStates] = {}, bd_[kMaxStates][kMaxInputs] = {};
  double c_[kMaxOutputs][kMaxStates] = {}, d_[kMaxOutputs][kMaxInputs] = {};
  bool has_feedthrough_ = false;
};

// Names x1.. xn, u1.. um, y1.. yp for a model given without names.
PlantSignature default_signature(int states, int inputs, int outputs);

}  // namespace flcgen::sim
