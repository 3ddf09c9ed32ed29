// The resolved controller model: what a spec file means once it is parsed and checked.
// Every default is filled in and every shorthand (a `partition`, a rule matrix) is expanded, so
// the engine, the simulator and the code generator read one plain structure.
//
// A controller has N inputs and M outputs. Rules sit in rule blocks (each with its own operators,
// as in fuzzylite; a MATLAB .fis or a plain YAML spec has one); a rule's antecedent is an
// expression over propositions "variable is [hedges] term", and its consequent concludes on one or
// more outputs. Each output has its own kind (Sugeno, Mamdani or Tsukamoto), defuzzifier,
// aggregation, default and range. `Semantics` says whose reading of the constructs applies where
// MATLAB and fuzzylite differ (docs/spec.md#semantics).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spec/source_location.hpp"
#include "spec/fixed_point_section.hpp"
#include "spec/tuning_section.hpp"

namespace flcgen {

// A membership-function shape (see docs/spec.md and fuzzy/membership.hpp for the formulas).
// The breakpoint shapes are piecewise linear over their points (non-decreasing); the others take
// named parameters, stored in Term::points in the order given here, which is fuzzylite's
// constructor order (and the order of an .fll file).
enum class Shape {
  kTriangle,       // points a <= b <= c: 0 outside [a, c], 1 at b, linear in between
  kTrapezoid,      // points a <= b <= c <= d: 1 on [b, c], linear ramps on [a, b] and [c, d]
  kLeftShoulder,   // points a <= b: 1 for x <= a, falls linearly to 0 at b, 0 beyond (MATLAB linzmf, a falling fuzzylite Ramp)
  kRightShoulder,  // points a <= b: 0 for x <= a, rises linearly to 1 at b, 1 beyond (MATLAB linsmf, a rising fuzzylite Ramp)
  kDiscrete,       // Term::xy: (x, y) pairs with increasing x, linear in between, flat outside
  kGaussian,           // mean, sigma
  kGaussian2,          // left_mean, left_sigma, right_mean, right_sigma (MATLAB gauss2mf, fuzzylite GaussianProduct)
  kBell,               // center, width, slope (MATLAB gbellmf)
  kSigmoid,            // inflection, slope
  kSigmoidDifference,  // left, rising, falling, right (MATLAB dsigmf)
  kSigmoidProduct,     // left, rising, falling, right (MATLAB psigmf)
  kZShape,             // start, end
  kSShape,             // start, end
  kPiShape,            // bottom_left, top_left, top_right, bottom_right
  kConcave,            // inflection, end (fuzzylite Concave)
  kCosine,             // center, width (fuzzylite Cosine)
  kSpike,              // center, width (fuzzylite Spike)
  kBinary,             // start, direction (fuzzylite Binary: 1 on the side of start that direction points to)
  kConstant,           // value: the same degree everywhere (fuzzylite Constant as a fuzzy set)
  kFunction,           // Term::function: a formula of x and the controller's variables
};

const char* shape_name(Shape shape);
// The number of entries of Term::points the shape uses (0 for kDiscrete and kFunction).
int shape_point_count(Shape shape);
// True for the shapes whose membership is linear between the points of Term::breakpoints().
bool shape_is_piecewise_linear(Shape shape);
// The spec keys of a parametric shape's parameters, in storage order (empty for breakpoint
// shapes, kDiscrete and kFunction).
std::vector<const char*> shape_parameter_names(Shape shape);

class Formula;  // fuzzy/formula.hpp: a parsed expression (muparser)

// A formula as written, with the compiled form the engine evaluates. Copies share the compiled
// form, which is immutable and safe to evaluate from several threads.
struct FormulaText {
  std::string text;
  std::shared_ptr<const Formula> compiled;
  SourceLocation where;
  bool operator==(const FormulaText& other) const { return text == other.text; }
};

struct Term {
  std::string name;
  std::string label;  // the name in the source file when it was not a valid identifier, else empty
  Shape shape = Shape::kTriangle;
  std::array<double, 4> points{};  // the first shape_point_count(shape) are used
  std::vector<std::pair<double, double>> xy;  // kDiscrete
  FormulaText function;                        // kFunction
  double height = 1.0;  // fuzzylite's height: the membership is scaled by it
  SourceLocation where;

  int point_count() const { return shape_point_count(shape); }
  bool piecewise_linear() const { return shape_is_piecewise_linear(shape); }
  // Where the membership is linear in between: the points of a piecewise-linear shape, the x of
  // a discrete one.
  std::vector<double> breakpoints() const;
  bool operator==(const Term& other) const;
};

// Which physical signal of the robot simulator an input stands for.
enum class InputRole { kNone, kHeadingError, kVelocity };

struct InputVariable {
  std::string name;
  std::string label;  // see Term::label
  std::string unit;
  std::string description;
  double min = 0.0;
  double max = 0.0;
  bool enabled = true;     // a disabled input makes every proposition on it 0 (fuzzylite)
  bool lock_range = true;  // clamp the value to [min, max] before fuzzifying
  InputRole role = InputRole::kNone;
  std::vector<Term> terms;
  SourceLocation where;

  int term_index(const std::string& term_name) const;  // -1 when unknown
};

// An output term. Sugeno outputs have constant, linear or formula terms; Mamdani and Tsukamoto
// outputs have fuzzy sets (Tsukamoto's must be monotonic: each rule's strength maps back to the
// point where the set reaches it).
struct OutputTerm {
  enum class Form { kConstant, kLinear, kFunction, kSet };
  std::string name;
  std::string label;  // see Term::label
  Form form = Form::kConstant;
  double value = 0.0;  // kConstant: the value; kLinear: the intercept
  std::vector<double> coefficients;  // kLinear: y = sum_i coefficients[i] * x_i + value, in input order
  FormulaText function;              // kFunction: a formula of the controller's variables
  Term set;  // kSet: the fuzzy set (set.name == name)
  SourceLocation where;
};

enum class OutputKind { kSugeno, kMamdani, kTsukamoto };
const char* output_kind_name(OutputKind kind);

// T-norms (AND, implication) and S-norms (OR, aggregation): fuzzylite 6's families, which include
// MATLAB's min, prod, max, probor and sum (fuzzy/norms.hpp has the formulas).
enum class TNorm {
  kMinimum,
  kProduct,  // algebraic product
  kBoundedDifference,
  kDrasticProduct,
  kEinsteinProduct,
  kHamacherProduct,
  kNilpotentMinimum,
};
enum class SNorm {
  kMaximum,
  kProbabilisticSum,  // algebraic sum a + b - ab (MATLAB probor)
  kBoundedSum,
  kDrasticSum,
  kEinsteinSum,
  kHamacherSum,
  kNilpotentMaximum,
  kNormalizedSum,
  kUnboundedSum,  // a + b (MATLAB's `sum` aggregation)
};
const char* tnorm_name(TNorm op);
const char* snorm_name(SNorm op);

enum class Defuzzifier {
  kWeightedAverage,   // Sugeno and Tsukamoto: sum w z / sum w
  kWeightedSum,       // Sugeno and Tsukamoto: sum w z
  kCentroid,          // Mamdani, on `resolution` samples of the output range
  kBisector,
  kMeanOfMaximum,
  kSmallestOfMaximum,
  kLargestOfMaximum,
};
const char* defuzzifier_name(Defuzzifier d);
bool defuzzifier_is_weighted(Defuzzifier d);  // weighted average or sum (Sugeno, Tsukamoto)

// Where the `resolution` samples of a Mamdani output sit on [min, max]: at the midpoints of equal
// cells (fuzzylite: min + (i + 0.5) dx, dx = (max - min) / resolution) or on a grid with both ends
// (MATLAB: linspace(min, max, resolution)).
enum class Sampling { kMidpoint, kEndpoints };

// Whose meaning a controller keeps where MATLAB and fuzzylite differ (docs/spec.md#semantics):
//   fuzzylite: bisector walks in from both ends, mean of maximum is the middle of the first
//              plateau, smallest/largest of maximum by position; no rule fired gives the output's
//              default (NaN allowed) or its previous value (lock_previous); comparisons within
//              `tolerance` (fuzzylite's macheps; 0 for exact).
//   matlab:    bisector is the first sample where the running area reaches half the total, mean
//              of maximum averages every maximal sample, smallest/largest of maximum by
//              magnitude; no rule fired gives the output's default, which a .fis import sets to
//              the middle of the range (MATLAB's answer); exact comparisons.
enum class Semantics { kFuzzylite, kMatlab };
const char* semantics_name(Semantics s);

struct OutputVariable {
  std::string name;
  std::string label;  // see Term::label
  std::string unit;
  std::string description;
  double min = 0.0;  // declared range: the fixed-point format and the saturation use it
  double max = 0.0;
  OutputKind kind = OutputKind::kSugeno;
  Defuzzifier defuzzifier = Defuzzifier::kWeightedAverage;
  // How the rules' contributions to this output combine (Mamdani: the cut sets; every kind: a
  // rule that tests this output's degree of a term, fuzzylite's chained rules). Absent: none,
  // which sums them (fuzzylite's `aggregation: none`).
  std::optional<SNorm> aggregation;
  int resolution = 100;  // Mamdani: samples of the output range
  Sampling sampling = Sampling::kMidpoint;
  // The output when no rule fires: a number, or NaN. A .fis import (MATLAB's semantics) sets it
  // to the middle of the range, which is what MATLAB answers.
  double default_value = 0.0;
  bool lock_previous = false;  // no rule fired: keep the previous value (when there was one)
  bool lock_range = false;     // clamp the result to [min, max]
  bool enabled = true;
  std::vector<OutputTerm> terms;
  SourceLocation where;

  int term_index(const std::string& term_name) const;
  bool all_terms(OutputTerm::Form form) const;
  bool is_constant_sugeno() const { return kind == OutputKind::kSugeno && all_terms(OutputTerm::Form::kConstant); }
};

// fuzzylite's hedges, applied to a degree of membership (fuzzy/norms.hpp).
enum class Hedge { kNot, kSeldom, kSomewhat, kVery, kExtremely, kAny };
const char* hedge_name(Hedge hedge);

// "variable is [hedges] term": hedges are stored as written, the outermost first ("not very X":
// {kNot, kVery}), and apply from the last to the first. A proposition on an output variable
// (fuzzylite's chained rules) reads that output's accumulated degree of the term so far.
struct Proposition {
  bool on_output = false;
  int variable = 0;  // index into Spec::inputs, or Spec::outputs when on_output
  int term = 0;      // index into that variable's terms; ignored when the last hedge is `any`
  std::vector<Hedge> hedges;
  SourceLocation where;
  bool operator==(const Proposition& other) const {
    return on_output == other.on_output && variable == other.variable && term == other.term && hedges == other.hedges;
  }
};

// An antecedent in postfix order: each step pushes a proposition's degree or combines the two
// topmost degrees with the block's conjunction (AND) or disjunction (OR).
struct Antecedent {
  struct Step {
    enum class Kind { kProposition, kAnd, kOr } kind = Kind::kProposition;
    int proposition = 0;  // kProposition: index into propositions
    bool operator==(const Step& other) const = default;
  };
  std::vector<Proposition> propositions;
  std::vector<Step> steps;
  bool operator==(const Antecedent& other) const = default;
};

// "then output is [hedges] term": the hedges modify the rule's activation degree (fuzzylite);
// `complement` takes 1 - mu of a Mamdani set instead (MATLAB's negative consequent index).
struct Conclusion {
  int output = 0;
  int term = 0;
  std::vector<Hedge> hedges;
  bool complement = false;
  SourceLocation where;
  bool operator==(const Conclusion& other) const {
    return output == other.output && term == other.term && hedges == other.hedges && complement == other.complement;
  }
};

struct Rule {
  static constexpr int kAnyTerm = -1;
  Antecedent antecedent;
  std::vector<Conclusion> conclusions;
  double weight = 1.0;
  bool enabled = true;
  int block = 0;  // index into Spec::blocks
  SourceLocation where;
};

// The shape most rules have: one unhedged test per input at most, all joined by AND or all by
// OR. `terms[i]` is the input's term, or Rule::kAnyTerm when the rule does not test input i.
struct FlatAntecedent {
  enum class Connective { kAnd, kOr };
  std::vector<int> terms;
  Connective connective = Connective::kAnd;
  std::vector<bool> negated;  // per input: the test is `not term` (MATLAB's negative index)
};
// The flat form of a rule's antecedent, or nothing when it has output propositions, hedges other
// than a single `not`, mixed connectives or two tests of one input.
std::optional<FlatAntecedent> flat_antecedent(const Rule& rule, size_t input_count);
// A rule with the given flat antecedent (unhedged tests, no `not`).
Antecedent make_flat_antecedent(const std::vector<int>& terms, FlatAntecedent::Connective connective,
                                const std::vector<bool>& negated = {});

// fuzzylite's activation methods: which rules of a block fire (docs/spec.md#rule-blocks).
struct Activation {
  enum class Kind { kGeneral, kFirst, kLast, kHighest, kLowest, kProportional, kThreshold } kind = Kind::kGeneral;
  int count = 1;            // First, Last, Highest, Lowest: how many rules
  double threshold = 0.0;   // First, Last: the least activation; Threshold: the value compared with
  enum class Comparison { kLess, kLessOrEqual, kEqual, kNotEqual, kGreaterOrEqual, kGreater } comparison =
      Comparison::kGreaterOrEqual;  // Threshold
  bool operator==(const Activation& other) const = default;
};
const char* activation_name(Activation::Kind kind);

struct RuleBlock {
  std::string name;
  std::string description;
  bool enabled = true;
  TNorm conjunction = TNorm::kProduct;
  SNorm disjunction = SNorm::kMaximum;
  TNorm implication = TNorm::kMinimum;  // Mamdani outputs
  Activation activation;
  SourceLocation where;
};

// How the heading error and the output are signed relative to the robot's frame.
enum class HeadingErrorSign {
  kRobotMinusTarget,  // error = wrap(robot heading - bearing to the look-ahead point)
  kTargetMinusRobot,  // error = wrap(bearing to the look-ahead point - robot heading)
};
enum class OmegaSign { kCounterclockwisePositive, kClockwisePositive };

// Parameters of the `realistic` plant (the analogue of the paper's experiment column).
struct RealisticPlant {
  double motor_time_constant_s = 0.03;   // first-order lag from wheel set-point to wheel speed
  int encoder_counts_per_rev = 4096;     // velocity is measured from encoder count differences
  double heading_noise_rad = 0.005;      // white noise on the measured heading (IMU)
  double position_noise_m = 0.002;       // white noise on the measured position (laser scanner)
  double wheel_speed_noise_radps = 0.1;  // white disturbance on each wheel's speed, per period
  double wheel_radius_tolerance = 0.0005;  // per-trial relative error (1 sigma) of each real wheel radius
  int latency_periods = 1;               // periods between measurement and actuation
};

struct Robot {
  double wheel_radius_m = 0.0;
  double track_width_m = 0.0;  // b: distance between the wheels
  double wheel_speed_limit_radps = 0.0;
  RealisticPlant realistic;
};

// Where the heading error aims: a point on the reference, ahead of the reference's present
// position along the path by
//   distance_m + (time_s + time_slope_s_per_mps * v) * v,
// a look-ahead time that may grow with the speed v.
struct Guidance {
  double lookahead_distance_m = 0.0;
  double lookahead_time_s = 0.0;
  double lookahead_time_slope_s_per_mps = 0.0;

  double lookahead_m(double speed_mps) const {
    return lookahead_distance_m + (lookahead_time_s + lookahead_time_slope_s_per_mps * speed_mps) * speed_mps;
  }
};

// The guidance fields by their spec key, for the loader, the tuner and the tuned-spec writer.
struct GuidanceField {
  const char* key;
  double Guidance::*member;
};
inline constexpr GuidanceField kGuidanceFields[] = {
    {"lookahead_distance_m", &Guidance::lookahead_distance_m},
    {"lookahead_time_s", &Guidance::lookahead_time_s},
    {"lookahead_time_slope_s_per_mps", &Guidance::lookahead_time_slope_s_per_mps},
};

struct Spec {
  std::string source_path;  // as given on the command line
  std::string name;
  std::string label;  // see Term::label
  std::string prefix;  // C identifier prefix for generated code
  std::string description;
  Semantics semantics = Semantics::kFuzzylite;
  // fuzzylite semantics: two numbers closer than this compare equal in the membership functions,
  // the rule-firing test and the defuzzifiers (fuzzylite's macheps, 1e-6; 0 compares exactly).
  double tolerance = 0.0;
  std::vector<InputVariable> inputs;
  std::vector<OutputVariable> outputs;
  std::vector<RuleBlock> blocks;
  std::vector<Rule> rules;  // in evaluation order: block by block, each block's rules in order
  HeadingErrorSign heading_error_sign = HeadingErrorSign::kRobotMinusTarget;
  OmegaSign omega_sign = OmegaSign::kCounterclockwisePositive;
  std::optional<Robot> robot;  // the differential-drive robot the paper's loop drives
  double control_period_s = 0.01;
  Guidance guidance;
  std::optional<TuningSection> tuning;  // what `flcgen tune` may move
  std::optional<FixedPointSection> fixed_point;  // formats and grid for `flcgen generate`
  // What an import from another format read differently from the file's text, for `flcgen
  // import` to report (a rule fuzzylite would not load, a range inferred from the terms, ...).
  std::vector<std::pair<SourceLocation, std::string>> import_notes;

  // Index of the input with the given role, or -1.
  int input_with_role(InputRole role) const;
  int input_with_name(const std::string& name) const;
  int output_with_name(const std::string& name) const;
  // The output the robot loop steers with (the angular velocity): the only output, else -1.
  int steering_output() const { return outputs.size() == 1 ? 0 : -1; }
};

// The names a formula (a `function` term or output) may read, in the order of the values the
// engine hands it: x (the term's argument), then every input, then every output.
std::vector<std::string> formula_variables(const Spec& spec);

// The spec of one output alone: its rules (each keeping only its conclusions on that output) and
// the variables they read. Several tools (the lookup-table generator, the tuner) work on one
// output at a time.
Spec single_output_spec(const Spec& spec, int output);

}  // namespace flcgen
