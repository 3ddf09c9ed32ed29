#include "spec/spec.hpp"

#include <algorithm>

namespace flcgen {

const char* shape_name(Shape shape) {
  switch (shape) {
    case Shape::kTriangle: return "triangle";
    case Shape::kTrapezoid: return "trapezoid";
    case Shape::kLeftShoulder: return "left_shoulder";
    case Shape::kRightShoulder: return "right_shoulder";
    case Shape::kDiscrete: return "discrete";
    case Shape::kGaussian: return "gaussian";
    case Shape::kGaussian2: return "gaussian2";
    case Shape::kBell: return "bell";
    case Shape::kSigmoid: return "sigmoid";
    case Shape::kSigmoidDifference: return "sigmoid_difference";
    case Shape::kSigmoidProduct: return "sigmoid_product";
    case Shape::kZShape: return "z_shape";
    case Shape::kSShape: return "s_shape";
    case Shape::kPiShape: return "pi_shape";
    case Shape::kConcave: return "concave";
    case Shape::kCosine: return "cosine";
    case Shape::kSpike: return "spike";
    case Shape::kBinary: return "binary";
    case Shape::kConstant: return "constant";
    case Shape::kFunction: return "function";
  }
  return "?";
}

int shape_point_count(Shape shape) {
  switch (shape) {
    case Shape::kTriangle: return 3;
    case Shape::kTrapezoid: return 4;
    case Shape::kLeftShoulder:
    case Shape::kRightShoulder: return 2;
    case Shape::kDiscrete:
    case Shape::kFunction: return 0;
    default: return static_cast<int>(shape_parameter_names(shape).size());
  }
}

bool shape_is_piecewise_linear(Shape shape) {
  switch (shape) {
    case Shape::kTriangle:
    case Shape::kTrapezoid:
    case Shape::kLeftShoulder:
    case Shape::kRightShoulder:
    case Shape::kDiscrete: return true;
    default: return false;
  }
}

std::vector<const char*> shape_parameter_names(Shape shape) {
  switch (shape) {
    case Shape::kGaussian: return {"mean", "sigma"};
    case Shape::kGaussian2: return {"left_mean", "left_sigma", "right_mean", "right_sigma"};
    case Shape::kBell: return {"center", "width", "slope"};
    case Shape::kSigmoid: return {"inflection", "slope"};
    case Shape::kSigmoidDifference:
    case Shape::kSigmoidProduct: return {"left", "rising", "falling", "right"};
    case Shape::kZShape:
    case Shape::kSShape: return {"start", "end"};
    case Shape::kPiShape: return {"bottom_left", "top_left", "top_right", "bottom_right"};
    case Shape::kConcave: return {"inflection", "end"};
    case Shape::kCosine:
    case Shape::kSpike: return {"center", "width"};
    case Shape::kBinary: return {"start", "direction"};
    case Shape::kConstant: return {"value"};
    default: return {};
  }
}

std::vector<double> Term::breakpoints() const {
  if (shape == Shape::kDiscrete) {
    std::vector<double> xs;
    for (const auto& [x, y] : xy) xs.push_back(x);
    return xs;
  }
  if (!piecewise_linear()) return {};
  return std::vector<double>(points.begin(), points.begin() + point_count());
}

bool Term::operator==(const Term& other) const {
  return name == other.name && label == other.label && shape == other.shape && points == other.points &&
         xy == other.xy && function == other.function && height == other.height;
}

const char* output_kind_name(OutputKind kind) {
  switch (kind) {
    case OutputKind::kSugeno: return "sugeno";
    case OutputKind::kMamdani: return "mamdani";
    case OutputKind::kTsukamoto: return "tsukamoto";
  }
  return "?";
}

const char* tnorm_name(TNorm op) {
  switch (op) {
    case TNorm::kMinimum: return "min";
    case TNorm::kProduct: return "product";
    case TNorm::kBoundedDifference: return "bounded_difference";
    case TNorm::kDrasticProduct: return "drastic_product";
    case TNorm::kEinsteinProduct: return "einstein_product";
    case TNorm::kHamacherProduct: return "hamacher_product";
    case TNorm::kNilpotentMinimum: return "nilpotent_minimum";
  }
  return "?";
}

const char* snorm_name(SNorm op) {
  switch (op) {
    case SNorm::kMaximum: return "max";
    case SNorm::kProbabilisticSum: return "probabilistic";
    case SNorm::kBoundedSum: return "bounded_sum";
    case SNorm::kDrasticSum: return "drastic_sum";
    case SNorm::kEinsteinSum: return "einstein_sum";
    case SNorm::kHamacherSum: return "hamacher_sum";
    case SNorm::kNilpotentMaximum: return "nilpotent_maximum";
    case SNorm::kNormalizedSum: return "normalized_sum";
    case SNorm::kUnboundedSum: return "sum";
  }
  return "?";
}

const char* defuzzifier_name(Defuzzifier d) {
  switch (d) {
    case Defuzzifier::kWeightedAverage: return "weighted_average";
    case Defuzzifier::kWeightedSum: return "weighted_sum";
    case Defuzzifier::kCentroid: return "centroid";
    case Defuzzifier::kBisector: return "bisector";
    case Defuzzifier::kMeanOfMaximum: return "mean_of_maximum";
    case Defuzzifier::kSmallestOfMaximum: return "smallest_of_maximum";
    case Defuzzifier::kLargestOfMaximum: return "largest_of_maximum";
  }
  return "?";
}

bool defuzzifier_is_weighted(Defuzzifier d) {
  return d == Defuzzifier::kWeightedAverage || d == Defuzzifier::kWeightedSum;
}

const char* semantics_name(Semantics s) { return s == Semantics::kMatlab ? "matlab" : "fuzzylite"; }

const char* hedge_name(Hedge hedge) {
  switch (hedge) {
    case Hedge::kNot: return "not";
    case Hedge::kSeldom: return "seldom";
    case Hedge::kSomewhat: return "somewhat";
    case Hedge::kVery: return "very";
    case Hedge::kExtremely: return "extremely";
    case Hedge::kAny: return "any";
  }
  return "?";
}

const char* activation_name(Activation::Kind kind) {
  switch (kind) {
    case Activation::Kind::kGeneral: return "general";
    case Activation::Kind::kFirst: return "first";
    case Activation::Kind::kLast: return "last";
    case Activation::Kind::kHighest: return "highest";
    case Activation::Kind::kLowest: return "lowest";
    case Activation::Kind::kProportional: return "proportional";
    case Activation::Kind::kThreshold: return "threshold";
  }
  return "?";
}

int InputVariable::term_index(const std::string& term_name) const {
  for (size_t i = 0; i < terms.size(); ++i)
    if (terms[i].name == term_name) return static_cast<int>(i);
  return -1;
}

int OutputVariable::term_index(const std::string& term_name) const {
  for (size_t i = 0; i < terms.size(); ++i)
    if (terms[i].name == term_name) return static_cast<int>(i);
  return -1;
}

bool OutputVariable::all_terms(OutputTerm::Form form) const {
  return std::all_of(terms.begin(), terms.end(), [&](const OutputTerm& term) { return term.form == form; });
}

std::optional<FlatAntecedent> flat_antecedent(const Rule& rule, size_t input_count) {
  const Antecedent& a = rule.antecedent;
  FlatAntecedent flat;
  flat.terms.assign(input_count, Rule::kAnyTerm);
  flat.negated.assign(input_count, false);
  bool seen_and = false, seen_or = false;
  for (const Antecedent::Step& step : a.steps) {
    if (step.kind == Antecedent::Step::Kind::kAnd) seen_and = true;
    if (step.kind == Antecedent::Step::Kind::kOr) seen_or = true;
  }
  if (seen_and && seen_or) return std::nullopt;
  flat.connective = seen_or ? FlatAntecedent::Connective::kOr : FlatAntecedent::Connective::kAnd;
  for (const Proposition& p : a.propositions) {
    if (p.on_output || p.variable < 0 || static_cast<size_t>(p.variable) >= input_count) return std::nullopt;
    if (flat.terms[static_cast<size_t>(p.variable)] != Rule::kAnyTerm) return std::nullopt;
    if (!p.hedges.empty() && !(p.hedges.size() == 1 && p.hedges[0] == Hedge::kNot)) return std::nullopt;
    flat.terms[static_cast<size_t>(p.variable)] = p.term;
    flat.negated[static_cast<size_t>(p.variable)] = !p.hedges.empty();
  }
  return flat;
}

Antecedent make_flat_antecedent(const std::vector<int>& terms, FlatAntecedent::Connective connective,
                                const std::vector<bool>& negated) {
  Antecedent a;
  const auto joint =
      connective == FlatAntecedent::Connective::kAnd ? Antecedent::Step::Kind::kAnd : Antecedent::Step::Kind::kOr;
  for (size_t i = 0; i < terms.size(); ++i) {
    if (terms[i] == Rule::kAnyTerm) continue;
    Proposition p;
    p.variable = static_cast<int>(i);
    p.term = terms[i];
    if (i < negated.size() && negated[i]) p.hedges.push_back(Hedge::kNot);
    a.steps.push_back({Antecedent::Step::Kind::kProposition, static_cast<int>(a.propositions.size())});
    if (!a.propositions.empty()) a.steps.push_back({joint, 0});
    a.propositions.push_back(p);
  }
  return a;
}

int Spec::input_with_name(const std::string& input_name) const {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].name == input_name) return static_cast<int>(i);
  return -1;
}

int Spec::output_with_name(const std::string& output_name) const {
  for (size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i].name == output_name) return static_cast<int>(i);
  return -1;
}

int Spec::input_with_role(InputRole role) const {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].role == role) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> formula_variables(const Spec& spec) {
  std::vector<std::string> names = {"x"};
  for (const InputVariable& input : spec.inputs) names.push_back(input.name);
  for (const OutputVariable& output : spec.outputs) names.push_back(output.name);
  return names;
}

Spec single_output_spec(const Spec& spec, int output) {
  Spec one = spec;
  one.outputs = {spec.outputs[static_cast<size_t>(output)]};
  one.rules.clear();
  for (const Rule& rule : spec.rules) {
    Rule kept = rule;
    kept.conclusions.clear();
    for (Conclusion c : rule.conclusions)
      if (c.output == output) {
        c.output = 0;
        kept.conclusions.push_back(c);
      }
    if (!kept.conclusions.empty()) one.rules.push_back(kept);
  }
  return one;
}

}  // namespace flcgen
