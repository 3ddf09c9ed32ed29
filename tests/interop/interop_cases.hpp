// The controllers the interop tests carry through .fis, .fll and .fcl: the paper's spec, the
// examples, and specs built here that cover every shape, OR rules, linear and Mamdani outputs.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzzy/membership.hpp"
#include "interop/interop.hpp"
#include "spec/spec_loader.hpp"

namespace flcgen::interop_test {

inline std::string source_path(const std::string& relative) { return std::string(FLCGEN_SOURCE_DIR) + "/" + relative; }

// The paper's spec and every spec in specs/examples/, relative to the source tree.
inline const std::vector<std::string>& yaml_specs() {
  static const std::vector<std::string> specs = [] {
    std::vector<std::string> examples;
    for (const auto& entry : std::filesystem::directory_iterator(source_path("specs/examples")))
      if (entry.path().extension() == ".yaml") examples.push_back("specs/examples/" + entry.path().filename().string());
    std::sort(examples.begin(), examples.end());
    examples.insert(examples.begin(), "specs/nguyen_vu_2021.yaml");
    return examples;
  }();
  return specs;
}

inline bool is_mamdani(const Spec& spec) { return spec.outputs[0].kind == OutputKind::kMamdani; }

// A Mamdani spec whose sampling the format cannot say (docs/interop.md) is not exported to it.
inline bool format_can_sample(const Spec& spec, interop::Format format) {
  if (!is_mamdani(spec)) return true;
  const OutputVariable& output = spec.outputs[0];
  switch (format) {
    case interop::Format::kFis: return output.resolution == 101 && output.sampling == Sampling::kEndpoints;
    case interop::Format::kFll: return output.sampling == Sampling::kMidpoint;
    case interop::Format::kFcl: return output.resolution == 100 && output.sampling == Sampling::kMidpoint;
  }
  return false;
}

inline Term make_term(const std::string& name, Shape shape, std::array<double, 4> points) {
  Term term;
  term.name = name;
  term.shape = shape;
  term.points = points;
  return term;
}

inline Rule make_rule(const std::vector<int>& antecedent, int consequent,
                      FlatAntecedent::Connective connective = FlatAntecedent::Connective::kAnd) {
  Rule rule;
  rule.antecedent = make_flat_antecedent(antecedent, connective);
  Conclusion c;
  c.term = consequent;
  rule.conclusions = {c};
  return rule;
}

// The kinds the interop tests build: a constant or linear Sugeno output, or a Mamdani one.
enum class TestOutput { kConstant, kLinear, kMamdani };

// Two inputs holding all thirteen shapes (vertical edges included), OR and single-test rules.
inline Spec every_shape_spec(TestOutput kind) {
  Spec spec;
  spec.name = "every_shape";
  spec.prefix = "es";
  spec.description = "Every membership shape, built in tests/interop";
  InputVariable a;
  a.name = "a";
  a.min = -1.0;
  a.max = 1.0;
  a.terms = {make_term("tri", Shape::kTriangle, {-1.0, -0.6, -0.2, 0}),
             make_term("tri_edge", Shape::kTriangle, {-0.5, -0.5, 0.1, 0}),
             make_term("trap", Shape::kTrapezoid, {-0.3, -0.1, 0.2, 0.45}),
             make_term("trap_edges", Shape::kTrapezoid, {0.1, 0.1, 0.3, 0.3}),
             make_term("left", Shape::kLeftShoulder, {-0.8, -0.35, 0, 0}),
             make_term("left_edge", Shape::kLeftShoulder, {-0.7, -0.7, 0, 0}),
             make_term("right", Shape::kRightShoulder, {0.35, 0.9, 0, 0}),
             make_term("right_edge", Shape::kRightShoulder, {0.75, 0.75, 0, 0}),
             make_term("gauss", Shape::kGaussian, {0.1, 0.25, 0, 0}),
             make_term("gauss2", Shape::kGaussian2, {-0.2, 0.1, 0.3, 0.2})};
  InputVariable b;
  b.name = "b";
  b.min = 0.0;
  b.max = 10.0;
  b.terms = {make_term("bell", Shape::kBell, {2.0, 1.5, 2.5, 0}),
             make_term("sig", Shape::kSigmoid, {6.0, 1.7, 0, 0}),
             make_term("dsig", Shape::kSigmoidDifference, {3.0, 2.0, 2.0, 7.0}),
             make_term("psig", Shape::kSigmoidProduct, {4.0, 3.0, -3.0, 8.5}),
             make_term("zs", Shape::kZShape, {1.0, 4.0, 0, 0}),
             make_term("ss", Shape::kSShape, {5.5, 9.0, 0, 0}),
             make_term("pi", Shape::kPiShape, {2.0, 4.0, 5.0, 8.0})};
  spec.inputs = {a, b};
  spec.outputs.resize(1);
  OutputVariable& out = spec.outputs[0];
  out.name = "y";
  out.min = -2.0;
  out.max = 2.0;
  out.default_value = 0.0;
  out.kind = kind == TestOutput::kMamdani ? OutputKind::kMamdani : OutputKind::kSugeno;
  const char* names[] = {"NB", "NS", "ZE", "PS", "PB"};
  const double values[] = {-2.0, -0.75, 0.0, 0.5, 1.9};
  for (int t = 0; t < 5; ++t) {
    OutputTerm term;
    term.name = names[t];
    term.value = values[t];
    if (kind == TestOutput::kLinear) {
      term.form = OutputTerm::Form::kLinear;
      term.coefficients = {0.25 * t - 0.5, 0.01 * t};
      term.value = values[t] / 2;
    }
    if (kind == TestOutput::kMamdani) {
      term.form = OutputTerm::Form::kSet;
      const double c = values[t];
      const Shape shapes[] = {Shape::kLeftShoulder, Shape::kTriangle, Shape::kGaussian, Shape::kTrapezoid,
                              Shape::kRightShoulder};
      term.set = make_term(names[t], shapes[t], {c, c + 0.5, c + 0.9, c + 1.0});
      if (t == 0) term.set.points = {-2.0, -1.2, 0, 0};
      if (t == 1) term.set.points = {-1.5, -0.75, 0.0, 0};
      if (t == 2) term.set.points = {0.0, 0.35, 0, 0};
      if (t == 3) term.set.points = {0.0, 0.4, 0.7, 1.2};
      if (t == 4) term.set.points = {0.9, 1.9, 0, 0};
    }
    out.terms.push_back(term);
  }
  RuleBlock block;
  if (kind == TestOutput::kMamdani) {
    out.defuzzifier = Defuzzifier::kCentroid;
    block.implication = TNorm::kProduct;
    out.aggregation = SNorm::kUnboundedSum;
  }
  block.conjunction = TNorm::kMinimum;
  block.disjunction = SNorm::kProbabilisticSum;
  spec.blocks = {block};
  const int any = Rule::kAnyTerm;
  int consequent = 0;
  for (int t = 0; t < static_cast<int>(a.terms.size()); ++t)
    spec.rules.push_back(make_rule({t, t % 7}, consequent++ % 5,
                                   t % 2 ? FlatAntecedent::Connective::kOr : FlatAntecedent::Connective::kAnd));
  spec.rules.push_back(make_rule({any, 3}, 2));
  spec.rules.push_back(make_rule({2, any}, 4));
  return spec;
}

// A Mamdani spec with the sampling each format fixes (FIS: 101 points with both ends).
inline Spec mamdani_spec(Defuzzifier defuzzifier, SNorm aggregation, bool endpoints) {
  Spec spec = every_shape_spec(TestOutput::kMamdani);
  spec.name = "mamdani";
  OutputVariable& out = spec.outputs[0];
  out.defuzzifier = defuzzifier;
  out.aggregation = aggregation;
  spec.blocks[0].implication = aggregation == SNorm::kMaximum ? TNorm::kMinimum : TNorm::kProduct;
  out.resolution = endpoints ? 101 : 100;
  out.sampling = endpoints ? Sampling::kEndpoints : Sampling::kMidpoint;
  // A Mamdani spec read back from .fis has MATLAB's semantics; from .fll and .fcl fuzzylite's.
  if (endpoints) spec.semantics = Semantics::kMatlab;
  return spec;
}

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

#define EXPECT_SAME_NUMBER(a, b, what) \
  EXPECT_TRUE(same_bits((a), (b))) << (what) << ": " << (a) << " vs " << (b)

inline void expect_same_term(const Term& a, const Term& b, const std::string& what) {
  EXPECT_EQ(a.name, b.name) << what;
  EXPECT_EQ(a.label, b.label) << what;
  EXPECT_EQ(a.shape, b.shape) << what << " " << a.name;
  for (int k = 0; k < a.point_count(); ++k) {
    EXPECT_SAME_NUMBER(a.points[k], b.points[k], what + " " + a.name);
  }
  EXPECT_EQ(a.xy, b.xy) << what << " " << a.name;
  EXPECT_EQ(a.function.text, b.function.text) << what << " " << a.name;
  EXPECT_SAME_NUMBER(a.height, b.height, what + " " + a.name + " height");
}

// Every field the formats carry, compared bit for bit.
inline void expect_same_spec(const Spec& a, const Spec& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.semantics, b.semantics);
  EXPECT_SAME_NUMBER(a.tolerance, b.tolerance, "tolerance");
  ASSERT_EQ(a.inputs.size(), b.inputs.size());
  for (size_t i = 0; i < a.inputs.size(); ++i) {
    const InputVariable &x = a.inputs[i], &y = b.inputs[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.label, y.label);
    EXPECT_EQ(x.role, y.role);
    EXPECT_EQ(x.enabled, y.enabled) << x.name;
    EXPECT_EQ(x.lock_range, y.lock_range) << x.name;
    EXPECT_SAME_NUMBER(x.min, y.min, x.name);
    EXPECT_SAME_NUMBER(x.max, y.max, x.name);
    ASSERT_EQ(x.terms.size(), y.terms.size()) << x.name;
    for (size_t t = 0; t < x.terms.size(); ++t) expect_same_term(x.terms[t], y.terms[t], "input " + x.name);
  }
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (size_t o = 0; o < a.outputs.size(); ++o) {
    const OutputVariable &p = a.outputs[o], &q = b.outputs[o];
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.label, q.label);
    EXPECT_EQ(p.kind, q.kind) << p.name;
    EXPECT_EQ(p.defuzzifier, q.defuzzifier) << p.name;
    EXPECT_EQ(p.aggregation, q.aggregation) << p.name;
    EXPECT_EQ(p.enabled, q.enabled) << p.name;
    EXPECT_EQ(p.lock_range, q.lock_range) << p.name;
    EXPECT_EQ(p.lock_previous, q.lock_previous) << p.name;
    if (p.kind == OutputKind::kMamdani) {
      EXPECT_EQ(p.resolution, q.resolution) << p.name;
      EXPECT_EQ(p.sampling, q.sampling) << p.name;
    }
    EXPECT_SAME_NUMBER(p.min, q.min, "output min");
    EXPECT_SAME_NUMBER(p.max, q.max, "output max");
    EXPECT_SAME_NUMBER(p.default_value, q.default_value, "output default");
    ASSERT_EQ(p.terms.size(), q.terms.size());
    for (size_t t = 0; t < p.terms.size(); ++t) {
      EXPECT_EQ(p.terms[t].name, q.terms[t].name);
      EXPECT_EQ(p.terms[t].label, q.terms[t].label);
      EXPECT_EQ(p.terms[t].form, q.terms[t].form) << p.terms[t].name;
      if (p.terms[t].form != OutputTerm::Form::kSet) {
        EXPECT_SAME_NUMBER(p.terms[t].value, q.terms[t].value, p.terms[t].name);
        EXPECT_EQ(p.terms[t].function.text, q.terms[t].function.text) << p.terms[t].name;
      }
      ASSERT_EQ(p.terms[t].coefficients.size(), q.terms[t].coefficients.size());
      for (size_t c = 0; c < p.terms[t].coefficients.size(); ++c)
        EXPECT_SAME_NUMBER(p.terms[t].coefficients[c], q.terms[t].coefficients[c], p.terms[t].name);
      if (p.terms[t].form == OutputTerm::Form::kSet) expect_same_term(p.terms[t].set, q.terms[t].set, "output set");
    }
  }
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (size_t k = 0; k < a.blocks.size(); ++k) {
    const RuleBlock &m = a.blocks[k], &n = b.blocks[k];
    EXPECT_EQ(m.enabled, n.enabled);
    EXPECT_EQ(m.conjunction, n.conjunction);
    EXPECT_EQ(m.disjunction, n.disjunction);
    if (std::any_of(a.outputs.begin(), a.outputs.end(), [](const OutputVariable& o) { return o.kind == OutputKind::kMamdani; })) {
      EXPECT_EQ(m.implication, n.implication);
    }
    EXPECT_EQ(m.activation, n.activation);
  }
  ASSERT_EQ(a.rules.size(), b.rules.size());
  for (size_t r = 0; r < a.rules.size(); ++r) {
    EXPECT_TRUE(a.rules[r].antecedent == b.rules[r].antecedent) << "rule " << r;
    EXPECT_TRUE(a.rules[r].conclusions == b.rules[r].conclusions) << "rule " << r;
    EXPECT_SAME_NUMBER(a.rules[r].weight, b.rules[r].weight, "rule weight");
    EXPECT_EQ(a.rules[r].enabled, b.rules[r].enabled) << "rule " << r;
    EXPECT_EQ(a.rules[r].block, b.rules[r].block) << "rule " << r;
  }
}

// The same membership function on the range, point by point (exactly), breakpoints included.
inline void expect_same_membership(const Term& a, const Term& b, double lo, double hi, const std::string& what) {
  std::vector<double> xs;
  for (int k = 0; k <= 2000; ++k) xs.push_back(lo + (hi - lo) * k / 2000.0);
  for (const Term* term : {&a, &b})
    for (double point : term->breakpoints())
      for (double x : {std::nextafter(point, -1e300), point, std::nextafter(point, 1e300)})
        if (x >= lo && x <= hi) xs.push_back(x);
  for (double x : xs)
    ASSERT_EQ(membership(a, x), membership(b, x)) << what << " term " << a.name << " (" << shape_name(a.shape) << " vs "
                                                  << shape_name(b.shape) << ") at x = " << x;
}

// `imported` means the same controller as `original`: terms as functions on the ranges, the rest
// as in expect_same_spec.
inline void expect_same_controller(const Spec& original, const Spec& imported) {
  ASSERT_EQ(original.inputs.size(), imported.inputs.size());
  for (size_t i = 0; i < original.inputs.size(); ++i) {
    const InputVariable& input = original.inputs[i];
    ASSERT_EQ(input.terms.size(), imported.inputs[i].terms.size());
    for (size_t t = 0; t < input.terms.size(); ++t)
      expect_same_membership(input.terms[t], imported.inputs[i].terms[t], input.min, input.max, input.name);
  }
  const OutputVariable& output = original.outputs[0];
  if (is_mamdani(original))
    for (size_t t = 0; t < output.terms.size(); ++t)
      expect_same_membership(output.terms[t].set, imported.outputs[0].terms[t].set, output.min, output.max, "output");
  // What the format decides rather than the file: its semantics, and whether inputs lock their range.
  Spec shapes_aside = imported;
  for (size_t i = 0; i < original.inputs.size(); ++i) {
    shapes_aside.inputs[i].terms = original.inputs[i].terms;
    shapes_aside.inputs[i].role = original.inputs[i].role;
    shapes_aside.inputs[i].lock_range = original.inputs[i].lock_range;
  }
  if (is_mamdani(original))
    for (size_t t = 0; t < output.terms.size(); ++t) shapes_aside.outputs[0].terms[t].set = output.terms[t].set;
  shapes_aside.name = original.name;
  shapes_aside.semantics = original.semantics;
  shapes_aside.tolerance = original.tolerance;
  expect_same_spec(original, shapes_aside);
}

}  // namespace flcgen::interop_test
