// The same controller as a fuzzylite 6 engine: the independent oracle that flcgen::Engine is checked
// against (tests/oracle) and the baseline it is timed against (bench/).
//
// How a spec maps onto fuzzylite:
//   triangle (a, b, c)          -> fl::Triangle(a, b, c)
//   trapezoid (a, b, c, d)      -> fl::Trapezoid(a, b, c, d)
//   left_shoulder (a, b), a < b -> fl::Ramp(b, a)   (decreasing: 1 at and below a, 0 at and above b)
//   right_shoulder (a, b), a < b-> fl::Ramp(a, b)
//   smooth shapes               -> fl::Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference,
//                                  SigmoidProduct, ZShape, SShape, PiShape (same parameter order)
//   output constants            -> fl::Constant; fl::WeightedAverage or fl::WeightedSum
//                                  (TakagiSugeno), no aggregation
//   linear outputs              -> fl::Linear(c_1 ... c_n, c_0) on the engine's input variables
//   Mamdani outputs             -> each set as an input term; fl::Centroid, Bisector, MeanOfMaximum,
//                                  SmallestOfMaximum or LargestOfMaximum with the spec's resolution
//                                  (midpoint sampling only); implication fl::Minimum or
//                                  fl::AlgebraicProduct; aggregation fl::Maximum or fl::UnboundedSum
//   AND                         -> fl::AlgebraicProduct or fl::Minimum; activation fl::General
//   OR                          -> fl::Maximum or fl::AlgebraicSum
//   rules                       -> fl::Rule::parse("if x is A and y is B then z is C"), `or` for an
//                                  if_any rule; an input the rule does not test is left out
//   no rule fires               -> the output's default value
// A shoulder with a vertical edge (a == b) is a step, and fl::Ramp(a, a) is 0 everywhere, so those
// two become trapezoids instead (see make_fuzzylite_term).
//
// An input that locks its range (flcgen's default) locks it in fuzzylite too (lock-range); the
// rest of the model (hedges, weights, rule blocks, activation, several outputs, NaN defaults,
// lock-previous) maps one to one.
//
// Where the two differ by design: fuzzylite compares with a tolerance, fl::fuzzylite::macheps()
// (1e-6 by default; Op::isEq(a, b) is |a - b| < macheps). So within 1e-6 of a breakpoint it snaps
// x onto it (a triangle is 1 at b - 5e-7, and slightly negative just left of a), and a rule whose
// firing strength is below 1e-6 is not triggered at all (Rule::trigger tests Op::isGt(w, 0)).
// Exactly on a breakpoint, and everywhere with fl::fuzzylite::setMachEps(0), the two agree.
#pragma once

#include <fl/Headers.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "spec/spec.hpp"

namespace flcgen::oracle {

// The fuzzylite term with the same membership function as `term` on [input_min, input_max];
// `engine` is what a Function term reads its variables from.
std::unique_ptr<fl::Term> make_fuzzylite_term(const Term& term, double input_min, double input_max,
                                              const fl::Engine* engine = nullptr);

// "if heading_error is VBL and velocity is VS then omega is BR". Throws std::invalid_argument for
// a name fuzzylite reads as a keyword.
std::string fuzzylite_rule_text(const Spec& spec, const Rule& rule);

// A spec's controller as an fl::Engine built through fuzzylite's API (not through flcgen's
// writers), with flcgen::Engine's calling convention. Throws std::invalid_argument for what
// fuzzylite cannot mean (MATLAB's Mamdani defuzzifiers and sampling, complemented conclusions).
class FuzzyliteController {
 public:
  explicit FuzzyliteController(const Spec& spec);

  int input_count() const { return static_cast<int>(inputs_.size()); }
  // inputs points at input_count() values, in the spec's input order; returns the first output.
  // Not const: fl::Engine keeps the inputs, the fired terms and the outputs in its variables, and
  // the previous outputs for lock-previous.
  double evaluate(const double* inputs);
  // Every output, into outputs[0 .. outputs().size()).
  void evaluate(const double* inputs, double* outputs);

  fl::Engine& engine() { return *engine_; }

 private:
  std::unique_ptr<fl::Engine> engine_;
  std::vector<fl::InputVariable*> inputs_;  // owned by engine_
  std::vector<fl::OutputVariable*> outputs_;  // owned by engine_
};

// fuzzylite's comparison tolerance (fl::fuzzylite::macheps, 1e-6 by default) for one scope:
// with it, fuzzylite snaps x onto a breakpoint less than 1e-6 away and drops rules that fire
// below 1e-6, which every Gaussian-like term does somewhere.
class ScopedMachEps {
 public:
  explicit ScopedMachEps(double macheps) : saved_(fl::fuzzylite::macheps()) { fl::fuzzylite::setMachEps(macheps); }
  ~ScopedMachEps() { fl::fuzzylite::setMachEps(saved_); }
  ScopedMachEps(const ScopedMachEps&) = delete;
  ScopedMachEps& operator=(const ScopedMachEps&) = delete;

 private:
  double saved_;
};

}  // namespace flcgen::oracle
