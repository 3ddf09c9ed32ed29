// The resolved controller model: what a spec file means once it is parsed and checked.
// Every default is filled in and every shorthand (a `partition`, a rule matrix) is expanded, so
// the engine, the simulator and the code generator read one plain structure.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "spec/source_location.hpp"
#include "spec/fixed_point_section.hpp"
#include "spec/tuning_section.hpp"

namespace flcgen {

// A membership-function shape (see docs/spec.md and fuzzy/membership.hpp for the formulas).
// The first four are piecewise linear over breakpoints ("points", non-decreasing); the others are
// smooth and take named parameters, stored in Term::points in the order given here, which is
// fuzzylite's constructor order (and the order of an .fll file).
enum class Shape {
  kTriangle,       // points a <= b <= c: 0 outside [a, c], 1 at b, linear in between
  kTrapezoid,      // points a <= b <= c <= d: 1 on [b, c], linear ramps on [a, b] and [c, d]
  kLeftShoulder,   // points a <= b: 1 for x <= a, falls linearly to 0 at b, 0 beyond
  kRightShoulder,  // points a <= b: 0 for x <= a, rises linearly to 1 at b, 1 beyond
  kGaussian,           // mean, sigma
  kGaussian2,          // left_mean, left_sigma, right_mean, right_sigma (MATLAB gauss2mf)
  kBell,               // center, width, slope (MATLAB gbellmf)
  kSigmoid,            // inflection, slope
  kSigmoidDifference,  // left, rising, falling, right (MATLAB dsigmf)
  kSigmoidProduct,     // left, rising, falling, right (MATLAB psigmf)
  kZShape,             // start, end
  kSShape,             // start, end
  kPiShape,            // bottom_left, top_left, top_right, bottom_right
};

const char* shape_name(Shape shape);
int shape_point_count(Shape shape);
// True for the four breakpoint shapes, whose membership is linear between its points.
bool shape_is_piecewise_linear(Shape shape);
// The spec keys of a smooth shape's parameters, in storage order (empty for breakpoint shapes).
std::vector<const char*> shape_parameter_names(Shape shape);

struct Term {
  std::string name;
  Shape shape = Shape::kTriangle;
  std::array<double, 4> points{};  // the first shape_point_count(shape) are used
  SourceLocation where;

  int point_count() const { return shape_point_count(shape); }
  bool piecewise_linear() const { return shape_is_piecewise_linear(shape); }
};

// Which physical signal of the simulator an input stands for.
enum class InputRole { kNone, kHeadingError, kVelocity };

struct InputVariable {
  std::string name;
  std::string unit;
  double min = 0.0;
  double max = 0.0;
  InputRole role = InputRole::kNone;
  std::vector<Term> terms;
  SourceLocation where;

  int term_index(const std::string& term_name) const;  // -1 when unknown
};

// What an output term is: a Sugeno constant, a Sugeno linear function of the inputs, or a Mamdani
// fuzzy set over the output's range.
enum class OutputKind { kConstant, kLinear, kMamdani };
const char* output_kind_name(OutputKind kind);

struct OutputTerm {
  std::string name;
  double value = 0.0;  // constant: the value; linear: the intercept
  std::vector<double> coefficients;  // linear: y = sum_i coefficients[i] * x_i + value, in input order
  Term set;  // mamdani: the fuzzy set (set.name == name)
  SourceLocation where;
};

struct OutputVariable {
  std::string name;
  std::string unit;
  double min = 0.0;  // declared range: the fixed-point format and the saturation use it
  double max = 0.0;
  double default_value = 0.0;  // the output when no rule fires
  OutputKind kind = OutputKind::kConstant;  // every term is of this kind
  std::vector<OutputTerm> terms;
  SourceLocation where;

  int term_index(const std::string& term_name) const;
};

enum class AndOperator { kMin, kProduct };
const char* and_operator_name(AndOperator op);
enum class OrOperator { kMax, kProbabilistic };  // probabilistic: a + b - ab
const char* or_operator_name(OrOperator op);
// Mamdani: how a rule's strength cuts its consequent set, and how the cut sets combine.
enum class Implication { kMin, kProduct };
const char* implication_name(Implication op);
enum class Aggregation { kMax, kSum };  // sum: unbounded, as MATLAB's and fuzzylite's UnboundedSum
const char* aggregation_name(Aggregation op);
enum class Defuzzifier {
  kWeightedAverage,   // Sugeno: sum w z / sum w
  kWeightedSum,       // Sugeno: sum w z
  kCentroid,          // Mamdani, sampled at `resolution` points
  kBisector,
  kMeanOfMaximum,
  kSmallestOfMaximum,
  kLargestOfMaximum,
};
const char* defuzzifier_name(Defuzzifier d);
bool defuzzifier_is_sugeno(Defuzzifier d);

// How rules are evaluated and combined (the spec's `inference:` section).
struct Inference {
  AndOperator and_operator = AndOperator::kProduct;
  OrOperator or_operator = OrOperator::kMax;
  Implication implication = Implication::kMin;  // Mamdani only
  Aggregation aggregation = Aggregation::kMax;  // Mamdani only
  Defuzzifier defuzzifier = Defuzzifier::kWeightedAverage;
  int resolution = 100;  // Mamdani: samples of the output range
  // Where the `resolution` samples sit on [min, max]: at the midpoints of equal cells
  // (fuzzylite: min + (i + 0.5) dx, dx = (max - min) / resolution) or on a grid that includes both
  // ends (MATLAB and Octave: linspace(min, max, resolution)).
  enum class Sampling { kMidpoint, kEndpoints } sampling = Sampling::kMidpoint;
};

enum class Connective { kAnd, kOr };

// One rule: for each input a term index, or kAnyTerm when the rule does not test that input.
// Its antecedents are joined by one connective (and / or); its weight is always 1.
struct Rule {
  static constexpr int kAnyTerm = -1;
  std::vector<int> antecedent;
  Connective connective = Connective::kAnd;
  int consequent = 0;  // index into OutputVariable::terms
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
  std::string prefix;  // C identifier prefix for generated code
  std::string description;
  std::vector<InputVariable> inputs;
  OutputVariable output;
  Inference inference;
  std::vector<Rule> rules;
  HeadingErrorSign heading_error_sign = HeadingErrorSign::kRobotMinusTarget;
  OmegaSign omega_sign = OmegaSign::kCounterclockwisePositive;
  Robot robot;
  double control_period_s = 0.01;
  Guidance guidance;
  std::optional<TuningSection> tuning;  // what `flcgen tune` may move
  std::optional<FixedPointSection> fixed_point;  // formats and grid for `flcgen generate`

  // Index of the input with the given role, or -1.
  int input_with_role(InputRole role) const;
  int input_with_name(const std::string& name) const;
  bool is_mamdani() const { return output.kind == OutputKind::kMamdani; }
};

}  // namespace flcgen
