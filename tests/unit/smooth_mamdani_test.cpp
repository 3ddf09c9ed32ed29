// The smooth membership shapes against hand-computed values, and the engine's OR rules, linear
// consequents, weighted sum and Mamdani inference on cases small enough to check by hand.
//
// The Mamdani cases sample the output range [0, 1] at 4 midpoints (0.125, 0.375, 0.625, 0.875) or
// 5 endpoints (0, 0.25, ..., 1), so every aggregate and most results are exact in binary.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "fuzzy/engine.hpp"
#include "fuzzy/membership.hpp"
#include "spec/spec_loader.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

using test_support::TempDir;

Term make_term(Shape shape, std::array<double, 4> points) {
  Term term;
  term.name = "T";
  term.shape = shape;
  term.points = points;
  return term;
}

struct SmoothRow {
  const char* what;
  Shape shape;
  std::array<double, 4> points;
  double x;
  double expected;
};

using S = Shape;
constexpr double kExpMinusHalf = 0.6065306597126334;  // exp(-1/2)
constexpr double kExpMinusTwo = 0.1353352832366127;   // exp(-2)
constexpr double kLogistic2 = 0.8807970779778823;     // 1 / (1 + exp(-2))
constexpr double kTanh1 = 0.7615941559557649;         // 1/(1+e^-2) - 1/(1+e^2) = tanh(1)

const SmoothRow kSmoothRows[] = {
    {"gaussian at its mean", S::kGaussian, {0, 1, 0, 0}, 0.0, 1.0},
    {"gaussian one sigma out", S::kGaussian, {0, 1, 0, 0}, 1.0, kExpMinusHalf},
    {"gaussian two sigma out", S::kGaussian, {0, 1, 0, 0}, -2.0, kExpMinusTwo},
    {"gaussian sigma 0.5, one sigma out", S::kGaussian, {3, 0.5, 0, 0}, 3.5, kExpMinusHalf},
    {"gaussian2 left flank", S::kGaussian2, {0, 1, 2, 0.5}, -1.0, kExpMinusHalf},
    {"gaussian2 flat top", S::kGaussian2, {0, 1, 2, 0.5}, 1.0, 1.0},
    {"gaussian2 right flank", S::kGaussian2, {0, 1, 2, 0.5}, 2.5, kExpMinusHalf},
    {"gaussian2 crossed means: both flanks", S::kGaussian2, {2, 1, 0, 1}, 1.0, kExpMinusHalf * kExpMinusHalf},
    {"bell at its center", S::kBell, {0, 2, 1, 0}, 0.0, 1.0},
    {"bell at one width", S::kBell, {0, 2, 1, 0}, 2.0, 0.5},
    {"bell at two widths, slope 1", S::kBell, {0, 2, 1, 0}, 4.0, 0.2},
    {"bell at two widths, slope 2", S::kBell, {0, 2, 2, 0}, -4.0, 1.0 / 17.0},
    {"sigmoid at its inflection", S::kSigmoid, {1, 2, 0, 0}, 1.0, 0.5},
    {"sigmoid one unit past", S::kSigmoid, {1, 2, 0, 0}, 2.0, kLogistic2},
    {"falling sigmoid one unit before", S::kSigmoid, {1, -2, 0, 0}, 0.0, kLogistic2},
    {"sigmoid_difference in the middle", S::kSigmoidDifference, {-1, 2, 2, 1}, 0.0, kTanh1},
    {"sigmoid_difference, crossed: |.|", S::kSigmoidDifference, {1, 2, 2, -1}, 0.0, kTanh1},
    {"sigmoid_product in the middle", S::kSigmoidProduct, {-1, 2, -2, 1}, 0.0, kLogistic2 * kLogistic2},
    {"z_shape before start", S::kZShape, {0, 4, 0, 0}, -1.0, 1.0},
    {"z_shape first quarter", S::kZShape, {0, 4, 0, 0}, 1.0, 0.875},
    {"z_shape middle", S::kZShape, {0, 4, 0, 0}, 2.0, 0.5},
    {"z_shape third quarter", S::kZShape, {0, 4, 0, 0}, 3.0, 0.125},
    {"z_shape at end", S::kZShape, {0, 4, 0, 0}, 4.0, 0.0},
    {"s_shape at start", S::kSShape, {0, 4, 0, 0}, 0.0, 0.0},
    {"s_shape first quarter", S::kSShape, {0, 4, 0, 0}, 1.0, 0.125},
    {"s_shape third quarter", S::kSShape, {0, 4, 0, 0}, 3.0, 0.875},
    {"s_shape past end", S::kSShape, {0, 4, 0, 0}, 9.0, 1.0},
    {"pi_shape rising", S::kPiShape, {0, 4, 6, 10}, 1.0, 0.125},
    {"pi_shape top", S::kPiShape, {0, 4, 6, 10}, 5.0, 1.0},
    {"pi_shape falling", S::kPiShape, {0, 4, 6, 10}, 9.0, 0.125},
    {"pi_shape outside", S::kPiShape, {0, 4, 6, 10}, 11.0, 0.0},
};

TEST(SmoothShapes, MatchHandComputedValues) {
  for (const SmoothRow& row : kSmoothRows)
    EXPECT_NEAR(membership(make_term(row.shape, row.points), row.x), row.expected, 2e-16) << row.what;
}

TEST(SmoothShapes, NaNGivesNaN) {
  for (const SmoothRow& row : kSmoothRows) EXPECT_TRUE(std::isnan(membership(make_term(row.shape, row.points), std::nan("")))) << row.what;
}

// One input x on [0, 3] with ONE = right_shoulder(0, 1) and HALF = triangle(0.5, 1.5, 2.5): at
// x = 1 ONE fires with 1 and HALF with 0.5; at x = 0 neither fires. OUTPUT and INFERENCE are
// filled in.
constexpr const char* kMamdaniSpec = R"(flcgen: 1
name: small_mamdani
inputs:
  - name: x
    range: [0.0, 3.0]
    terms:
      - {name: ONE, shape: right_shoulder, points: [0.0, 1.0]}
      - {name: HALF, shape: triangle, points: [0.5, 1.5, 2.5]}
output:
  name: u
  type: mamdani
  range: [0.0, 1.0]
  default: 0.3
  terms:
    - {name: UP, shape: right_shoulder, points: [0.0, 1.0]}
    - {name: DOWN, shape: left_shoulder, points: [0.0, 1.0]}
    - {name: SLIVER, shape: triangle, points: [0.2, 0.22, 0.24]}
inference:
INFERENCE
rules:
  list:
RULES
robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30.0}
)";

Spec load_mamdani(const TempDir& dir, const std::string& inference, const std::string& rules) {
  using test_support::replace_once;
  static int count = 0;
  const std::string text = replace_once(replace_once(kMamdaniSpec, "INFERENCE", inference), "RULES", rules);
  return load_spec(dir.write("mamdani_" + std::to_string(count++) + ".yaml", text));
}

constexpr const char* kUpWhenOne = "    - {if: {x: ONE}, then: UP}";
constexpr const char* kUpAndDown = "    - {if: {x: ONE}, then: UP}\n    - {if: {x: HALF}, then: DOWN}";
constexpr const char* kHalfUp = "    - {if: {x: HALF}, then: UP}";

TEST(EngineMamdani, CentroidOfARampIsTwoThirdsLessTheSamplingTerm) {
  // mu(y) = y sampled at y_i = (i + 1/2)/N: sum y_i^2 / sum y_i = 2/3 - 1/(6 N^2), at any strength
  // with the product implication (it scales the set), at strength 1 with min.
  const TempDir dir;
  for (int n : {4, 10, 100, 1000}) {
    const double expected = 2.0 / 3.0 - 1.0 / (6.0 * n * n);
    const std::string res = "  resolution: " + std::to_string(n) + "\n";
    const Engine product(load_mamdani(dir, "  implication: product\n" + res, kHalfUp));
    EXPECT_NEAR(product.evaluate(std::array{1.0}.data()), expected, 1e-15) << n;
    const Engine cut(load_mamdani(dir, "  implication: min\n" + res, kUpWhenOne));
    EXPECT_NEAR(cut.evaluate(std::array{1.0}.data()), expected, 1e-15) << n;
  }
}

TEST(EngineMamdani, MinImplicationCutsTheSet) {
  // HALF fires UP with 0.5: the aggregate at the 4 midpoints is 0.125, 0.375, 0.5, 0.5.
  const TempDir dir;
  const double x[1] = {1.0};
  const auto with = [&](const std::string& defuzzifier) {
    return Engine(load_mamdani(dir, "  implication: min\n  resolution: 4\n  defuzzification: " + defuzzifier, kHalfUp))
        .evaluate(x);
  };
  EXPECT_DOUBLE_EQ(with("centroid"), 0.90625 / 1.5);  // 29/48
  EXPECT_EQ(with("smallest_of_maximum"), 0.625);
  EXPECT_EQ(with("largest_of_maximum"), 0.875);
  EXPECT_EQ(with("mean_of_maximum"), 0.75);
  // Bisector: left takes 0.125 (area 0.125), right takes 0.875's 0.5, then left 0.375 and 0.625:
  // areas 1.0 (left, last x 0.625) and 0.5 (right, last x 0.875): (1.0*0.875 + 0.5*0.625) / 1.5.
  EXPECT_DOUBLE_EQ(with("bisector"), (1.0 * 0.875 + 0.5 * 0.625) / 1.5);
  const Engine engine(load_mamdani(dir, "  implication: min\n  resolution: 4", kHalfUp));
  const std::vector<double> expected = {0.125, 0.375, 0.5, 0.5};
  EXPECT_EQ(engine.aggregate(x), expected);
  EXPECT_EQ(engine.output_samples(), (std::vector<double>{0.125, 0.375, 0.625, 0.875}));
}

TEST(EngineMamdani, BisectorOfAFullRamp) {
  // y at 0.125, 0.375, 0.625, 0.875: left 0.125, right 0.875, left 0.375, left 0.625: areas 1.125
  // and 0.875, (1.125 * 0.875 + 0.875 * 0.625) / 2 = 0.765625.
  const TempDir dir;
  const Engine engine(load_mamdani(dir, "  resolution: 4\n  defuzzification: bisector", kUpWhenOne));
  EXPECT_EQ(engine.evaluate(std::array{1.0}.data()), 0.765625);
}

TEST(EngineMamdani, MaxAndSumAggregation) {
  // UP with 1, DOWN with 0.5, product implication: max(y, (1-y)/2) or y + (1-y)/2.
  const TempDir dir;
  const double x[1] = {1.0};
  const Engine max(load_mamdani(dir, "  implication: product\n  aggregation: max\n  resolution: 4", kUpAndDown));
  EXPECT_EQ(max.aggregate(x), (std::vector<double>{0.4375, 0.375, 0.625, 0.875}));
  EXPECT_DOUBLE_EQ(max.evaluate(x), 1.3515625 / 2.3125);
  const Engine sum(load_mamdani(dir, "  implication: product\n  aggregation: sum\n  resolution: 4", kUpAndDown));
  EXPECT_EQ(sum.aggregate(x), (std::vector<double>{0.5625, 0.6875, 0.8125, 0.9375}));
  EXPECT_DOUBLE_EQ(sum.evaluate(x), 1.65625 / 3.0);  // 53/96
}

TEST(EngineMamdani, EndpointSamplingIncludesBothEnds) {
  // y at 0, 0.25, 0.5, 0.75, 1: sum y^2 / sum y = 1.875 / 2.5 = 0.75 (midpoints at N = 5: 0.66).
  const TempDir dir;
  const Engine engine(load_mamdani(dir, "  resolution: 5\n  sampling: endpoints", kUpWhenOne));
  EXPECT_EQ(engine.output_samples(), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_DOUBLE_EQ(engine.evaluate(std::array{1.0}.data()), 0.75);
  EXPECT_EQ(Engine(load_mamdani(dir, "  resolution: 5\n  sampling: endpoints\n  defuzzification: largest_of_maximum",
                                kUpWhenOne))
                .evaluate(std::array{1.0}.data()),
            1.0);
}

TEST(EngineMamdani, DefaultWhenNoRuleFiresAndTheEmptyAggregateAsEachToolReadsIt) {
  const TempDir dir;
  const Engine engine(load_mamdani(dir, "  resolution: 4", kUpAndDown));
  EXPECT_EQ(engine.evaluate(std::array{0.0}.data()), 0.3);  // neither ONE nor HALF
  EXPECT_FALSE(engine.fires(std::array{0.0}.data(), 0));
  EXPECT_TRUE(std::isnan(engine.evaluate(std::array{std::nan("")}.data())));
  // SLIVER lies between two samples: the rule fires, the sampled set is 0 everywhere.
  const Engine sliver(load_mamdani(dir, "  resolution: 4", "    - {if: {x: ONE}, then: SLIVER}"));
  const std::vector<double> aggregate = sliver.aggregate(std::array{1.0}.data());
  EXPECT_TRUE(std::all_of(aggregate.begin(), aggregate.end(), [](double a) { return a == 0.0; }));
  EXPECT_FALSE(sliver.fires(std::array{1.0}.data(), 0));  // the coverage lint's gap
  // fuzzylite's centroid of an empty aggregate is 0/0; MATLAB answers the middle of the range.
  EXPECT_TRUE(std::isnan(sliver.evaluate(std::array{1.0}.data())));
  Spec matlab = load_mamdani(dir, "  resolution: 4", "    - {if: {x: ONE}, then: SLIVER}");
  matlab.semantics = Semantics::kMatlab;
  EXPECT_EQ(Engine(matlab).evaluate(std::array{1.0}.data()), 0.5 * (matlab.outputs[0].min + matlab.outputs[0].max));
}

TEST(EngineMamdani, DefaultsToCentroidAtAHundredMidpoints) {
  const TempDir dir;
  const Spec spec = load_mamdani(dir, "  and: min", kUpWhenOne);
  EXPECT_EQ(spec.outputs[0].defuzzifier, Defuzzifier::kCentroid);
  EXPECT_EQ(spec.outputs[0].resolution, 100);
  EXPECT_EQ(spec.outputs[0].sampling, Sampling::kMidpoint);
  EXPECT_EQ(spec.blocks[0].implication, TNorm::kMinimum);
  EXPECT_EQ(spec.outputs[0].aggregation, SNorm::kMaximum);
  EXPECT_NEAR(Engine(spec).evaluate(std::array{1.0}.data()), 2.0 / 3.0 - 1.0 / 60000.0, 1e-15);
}

// Two inputs on [0, 1] with LO = 1 - v, HI = v; OUTPUT and RULES filled in.
constexpr const char* kSugenoSpec = R"(flcgen: 1
name: small_sugeno
inputs:
  - name: a
    range: [0.0, 1.0]
    terms:
      partition: {names: [LO, HI], peaks: [0.0, 1.0]}
  - name: b
    range: [0.0, 1.0]
    terms:
      partition: {names: [LO, HI], peaks: [0.0, 1.0]}
OUTPUT
inference:
INFERENCE
rules:
  list:
RULES
robot: {wheel_radius_m: 0.075, track_width_m: 0.4, wheel_speed_limit_radps: 30.0}
)";

constexpr const char* kConstantOutput = R"(output:
  name: u
  range: [0.0, 4.0]
  terms: {P: 1.0, Q: 4.0})";

Spec load_sugeno(const TempDir& dir, const std::string& output, const std::string& inference, const std::string& rules) {
  using test_support::replace_once;
  static int count = 0;
  const std::string text =
      replace_once(replace_once(replace_once(kSugenoSpec, "OUTPUT", output), "INFERENCE", inference), "RULES", rules);
  return load_spec(dir.write("sugeno_" + std::to_string(count++) + ".yaml", text));
}

TEST(EngineSugeno, OrRulesUseTheOrOperator) {
  // At (a, b) = (0.25, 0.5): HI(a) = 0.25, HI(b) = 0.5; LO(a) = 0.75.
  const TempDir dir;
  const std::string rules = "    - {if_any: {a: HI, b: HI}, then: Q}\n    - {if: {a: LO}, then: P}";
  const Engine max(load_sugeno(dir, kConstantOutput, "  or: max", rules));
  EXPECT_DOUBLE_EQ(max.evaluate(0.25, 0.5), (0.5 * 4.0 + 0.75 * 1.0) / 1.25);
  const Engine prob(load_sugeno(dir, kConstantOutput, "  or: probabilistic", rules));
  const double w = 0.25 + 0.5 - 0.25 * 0.5;  // 0.625
  EXPECT_DOUBLE_EQ(prob.evaluate(0.25, 0.5), (w * 4.0 + 0.75 * 1.0) / (w + 0.75));
  const Engine sum(load_sugeno(dir, kConstantOutput, "  or: probabilistic\n  defuzzification: weighted_sum", rules));
  EXPECT_DOUBLE_EQ(sum.evaluate(0.25, 0.5), w * 4.0 + 0.75 * 1.0);
}

TEST(EngineSugeno, LinearConsequentsUseTheClampedInputs) {
  const TempDir dir;
  const std::string output = R"(output:
  name: u
  type: linear
  range: [-10.0, 10.0]
  terms:
    - {name: F, coefficients: {a: 2.0, b: -1.0}, constant: 0.5}
    - {name: G, coefficients: {a: 0.0, b: 3.0}, constant: -1.0})";
  const Engine engine(load_sugeno(dir, output, "  and: product", "    - {if: {a: HI}, then: F}\n    - {if: {a: LO}, then: G}"));
  // a = 0.75: F fires with 0.75 (z = 1.5 - 0.5 + 0.5 = 1.5), G with 0.25 (z = 1.5 - 1 = 0.5).
  EXPECT_DOUBLE_EQ(engine.evaluate(0.75, 0.5), 0.75 * 1.5 + 0.25 * 0.5);
  // a = 5 acts as a = 1 everywhere, in the degrees and in F's 2 a: z = 2 - 0.5 + 0.5 = 2.
  EXPECT_DOUBLE_EQ(engine.evaluate(5.0, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(engine.evaluate(5.0, 0.5), engine.evaluate(1.0, 0.5));
}

// The loader puts a smooth term's named parameters into Term::points in shape_parameter_names'
// order, a linear term's coefficients in input order whatever the order in the file, and marks
// if_any rules as OR.
TEST(SpecLoader, ReadsSmoothParametersLinearTermsAndOrRules) {
  const Spec spec = load_spec(std::string(FLCGEN_SOURCE_DIR) + "/specs/examples/sigmoid_linear_or.yaml");
  const Term& pos = spec.inputs[0].terms[2];
  EXPECT_EQ(pos.shape, Shape::kSigmoidProduct);
  EXPECT_EQ(pos.points, (std::array<double, 4>{0.2, 8.0, -5.0, 1.4}));
  const Term& med = spec.inputs[1].terms[1];
  EXPECT_EQ(med.shape, Shape::kPiShape);
  EXPECT_EQ(med.points, (std::array<double, 4>{0.2, 0.6, 0.8, 1.3}));
  EXPECT_TRUE(spec.outputs[0].all_terms(OutputTerm::Form::kLinear));
  EXPECT_EQ(spec.outputs[0].terms[0].coefficients, (std::vector<double>{-1.5, 0.8}));
  EXPECT_EQ(spec.outputs[0].terms[0].value, 0.5);
  EXPECT_EQ(spec.blocks[0].disjunction, SNorm::kProbabilisticSum);
  EXPECT_EQ(spec.blocks[0].conjunction, TNorm::kMinimum);
  ASSERT_EQ(spec.rules.size(), 6u);
  EXPECT_EQ(flat_antecedent(spec.rules[1], spec.inputs.size())->connective, FlatAntecedent::Connective::kAnd);
  EXPECT_EQ(flat_antecedent(spec.rules[2], spec.inputs.size())->connective, FlatAntecedent::Connective::kOr);
  EXPECT_EQ(flat_antecedent(spec.rules[2], spec.inputs.size())->terms, (std::vector<int>{1, 1}));

  const TempDir dir;
  std::string text = test_support::read_text(std::string(FLCGEN_SOURCE_DIR) + "/specs/examples/sigmoid_linear_or.yaml");
  text = test_support::replace_once(text, "coefficients: {heading_error: -1.5, velocity: 0.8}",
                                    "coefficients: {velocity: 0.8, heading_error: -1.5}");
  EXPECT_EQ(load_spec(dir.write("swapped.yaml", text)).outputs[0].terms[0].coefficients, (std::vector<double>{-1.5, 0.8}));

  const Spec mamdani = load_spec(std::string(FLCGEN_SOURCE_DIR) + "/specs/examples/mamdani_smooth.yaml");
  EXPECT_EQ(mamdani.outputs[0].kind, OutputKind::kMamdani);
  EXPECT_EQ(mamdani.outputs[0].terms[0].set.shape, Shape::kGaussian2);
  EXPECT_EQ(mamdani.outputs[0].terms[0].set.name, "HARD_L");
  EXPECT_EQ(mamdani.outputs[0].defuzzifier, Defuzzifier::kBisector);
  EXPECT_EQ(mamdani.outputs[0].resolution, 200);
  EXPECT_EQ(mamdani.blocks[0].implication, TNorm::kProduct);
  EXPECT_EQ(mamdani.outputs[0].aggregation, SNorm::kUnboundedSum);
}

}  // namespace
}  // namespace flcgen
