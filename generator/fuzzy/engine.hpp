// The float reference engine: every output of a controller in one pass, inputs[] -> outputs[].
//
// One pass, as fuzzylite 6's Engine::process does it:
//   1. Each input is clamped to its range when it locks its range; a NaN input makes every output
//      NaN.
//   2. Rule blocks in order; in each, every rule's activation degree is its weight times its
//      antecedent (propositions through their hedges, combined by the block's conjunction and
//      disjunction). The block's activation method picks the rules that fire (General: every rule
//      whose degree exceeds 0), and each fired rule adds its conclusions to their outputs, its
//      degree passed through each conclusion's hedges in turn.
//   3. Outputs in order: Sugeno  y = sum w z / sum w (weighted average) or sum w z (weighted sum),
//      z the term's constant, its linear function of the (clamped) inputs or its formula at w;
//      Tsukamoto the same with z where the term's monotonic set reaches w; Mamdani: each fired
//      rule's degree cuts its set by the block's implication, the cut sets are aggregated by the
//      output's S-norm at `resolution` samples, and the aggregate is defuzzified by the method the
//      spec's semantics gives (fuzzylite's or MATLAB's).
//   4. An output no rule fired for takes its previous value when it locks it and has one, else its
//      default (which may be NaN); an output that locks its range is clamped to it. A Mamdani
//      output whose rules fired but whose aggregate is 0 at every sample (a set between two
//      samples) is defuzzified as it is under fuzzylite's semantics (NaN for centroid and
//      bisector, as fuzzylite) and is the middle of its range under MATLAB's.
// A rule that tests an output (fuzzylite's chained rules) reads the degree that output's term has
// accumulated so far in this pass. A formula reads the inputs and the outputs' latest values.
// The dense form's weighted average of constants is clamped to the constants' hull, which it
// leaves only by the rounding of its sums (5 + 2 ulp at the paper's limit).
//
// docs/spec.md#semantics says where fuzzylite and MATLAB differ and which the spec keeps.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "fuzzy/norms.hpp"
#include "spec/spec.hpp"

namespace flcgen {

// What a controller remembers between evaluations: each output's latest value and its previous
// finite one (for lock_previous, and for formulas that read outputs). NaN before the first.
struct EngineState {
  std::vector<double> value, previous;
};

class Engine {
 public:
  explicit Engine(const Spec& spec);
  ~Engine();
  Engine(const Engine&);
  Engine& operator=(const Engine&) = delete;

  int input_count() const { return static_cast<int>(inputs_.size()); }
  int output_count() const { return static_cast<int>(outputs_.size()); }

  // Every output: inputs points at input_count() values in the spec's input order, outputs at
  // output_count(). Without a state the controller starts afresh (no previous values).
  void evaluate(const double* inputs, double* outputs, EngineState* state = nullptr) const;
  // The first output, stateless: the only output of a single-output controller.
  double evaluate(const double* inputs) const;
  double evaluate(double x0, double x1) const {
    const double in[2] = {x0, x1};
    return evaluate(in);
  }
  EngineState initial_state() const;
  // About how many memberships and rule tests one evaluation takes, for a caller that bounds its
  // work before it starts (check's coverage lint).
  double weight_cost() const;

  // Whether some rule concluding on `output` fires at a point (for the coverage lint).
  bool fires(const double* inputs, int output) const;

  // Mamdani: an output's samples and its aggregated set at them (empty for other kinds).
  const std::vector<double>& output_samples(int output = 0) const;
  std::vector<double> aggregate(const double* inputs, int output = 0) const;

 private:
  static constexpr int kMaxInputs = 8;
  static constexpr int kMaxTerms = 32;

  struct CompiledInput {
    double min, max;
    bool lock_range, enabled;
    std::vector<Term> terms;
  };
  struct Sums {
    double weighted = 0.0, weight = 0.0;
  };
  struct Compiled;  // the general form (engine.cpp)
  struct Pass;      // one evaluation's working memory (engine.cpp)

  Sums dense_sums(const double* inputs) const;
  void run(const double* inputs, double* outputs, EngineState* state, Pass& pass) const;
  double evaluate_general(const double* inputs) const;

  // The members of the dense weighted-average path first, as they were before the others.
  std::vector<CompiledInput> inputs_;
  bool and_is_product_ = true;
  double default_value_ = 0.0;
  // Dense form, when every combination of input terms has exactly one plain AND rule with a
  // constant consequent on the only output: the consequent of combination (t_0, ..., t_n) is
  // dense_table_[sum t_i * stride_i].
  bool dense_ = false;
  bool weighted_average_ = true;  // the dense form's defuzzifier
  std::vector<double> dense_table_;
  std::array<int, kMaxInputs> stride_{};
  double average_min_ = -HUGE_VAL, average_max_ = HUGE_VAL;  // the dense average's bounds: the constants' hull
  std::vector<OutputVariable> outputs_;
  std::unique_ptr<const Compiled> compiled_;
};

}  // namespace flcgen
