#include "spec/spec.hpp"

namespace flcgen {

const char* shape_name(Shape shape) {
  switch (shape) {
    case Shape::kTriangle: return "triangle";
    case Shape::kTrapezoid: return "trapezoid";
    case Shape::kLeftShoulder: return "left_shoulder";
    case Shape::kRightShoulder: return "right_shoulder";
    case Shape::kGaussian: return "gaussian";
    case Shape::kGaussian2: return "gaussian2";
    case Shape::kBell: return "bell";
    case Shape::kSigmoid: return "sigmoid";
    case Shape::kSigmoidDifference: return "sigmoid_difference";
    case Shape::kSigmoidProduct: return "sigmoid_product";
    case Shape::kZShape: return "z_shape";
    case Shape::kSShape: return "s_shape";
    case Shape::kPiShape: return "pi_shape";
  }
  return "?";
}

int shape_point_count(Shape shape) {
  switch (shape) {
    case Shape::kTriangle: return 3;
    case Shape::kTrapezoid: return 4;
    case Shape::kLeftShoulder:
    case Shape::kRightShoulder: return 2;
    default: return static_cast<int>(shape_parameter_names(shape).size());
  }
}

bool shape_is_piecewise_linear(Shape shape) {
  switch (shape) {
    case Shape::kTriangle:
    case Shape::kTrapezoid:
    case Shape::kLeftShoulder:
    case Shape::kRightShoulder: return true;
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
    default: return {};
  }
}

const char* and_operator_name(AndOperator op) { return op == AndOperator::kMin ? "min" : "product"; }
const char* or_operator_name(OrOperator op) { return op == OrOperator::kMax ? "max" : "probabilistic"; }
const char* implication_name(Implication op) { return op == Implication::kMin ? "min" : "product"; }
const char* aggregation_name(Aggregation op) { return op == Aggregation::kMax ? "max" : "sum"; }

const char* output_kind_name(OutputKind kind) {
  switch (kind) {
    case OutputKind::kConstant: return "constant";
    case OutputKind::kLinear: return "linear";
    case OutputKind::kMamdani: return "mamdani";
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

bool defuzzifier_is_sugeno(Defuzzifier d) { return d == Defuzzifier::kWeightedAverage || d == Defuzzifier::kWeightedSum; }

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

int Spec::input_with_name(const std::string& input_name) const {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].name == input_name) return static_cast<int>(i);
  return -1;
}

int Spec::input_with_role(InputRole role) const {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].role == role) return static_cast<int>(i);
  return -1;
}

}  // namespace flcgen
