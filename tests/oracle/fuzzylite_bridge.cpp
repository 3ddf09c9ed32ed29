#include "oracle/fuzzylite_bridge.hpp"

#include <algorithm>
#include <stdexcept>

namespace flcgen::oracle {
namespace {

// Words fuzzylite's rule parser gives a meaning: the keywords and the hedges of HedgeFactory.
bool is_fuzzylite_keyword(const std::string& word) {
  static const char* const kKeywords[] = {"if",  "is",  "then",      "and",    "or",       "with",
                                          "not", "any", "extremely", "seldom", "somewhat", "very"};
  return std::any_of(std::begin(kKeywords), std::end(kKeywords), [&](const char* k) { return word == k; });
}

const std::string& checked_name(const std::string& name) {
  if (is_fuzzylite_keyword(name))
    throw std::invalid_argument("fuzzylite bridge: '" + name + "' is a keyword of fuzzylite's rule language");
  return name;
}

}  // namespace

std::unique_ptr<fl::Term> make_fuzzylite_term(const Term& term, double input_min, double input_max) {
  const auto& p = term.points;
  const std::string& name = checked_name(term.name);
  switch (term.shape) {
    case Shape::kTriangle: return std::make_unique<fl::Triangle>(name, p[0], p[1], p[2]);
    case Shape::kTrapezoid: return std::make_unique<fl::Trapezoid>(name, p[0], p[1], p[2], p[3]);
    case Shape::kLeftShoulder:
      // 1 on [min, a], 0 beyond: the trapezoid's flat top is closed at a, as flcgen's x <= a.
      if (p[0] == p[1]) return std::make_unique<fl::Trapezoid>(name, input_min, input_min, p[0], p[0]);
      return std::make_unique<fl::Ramp>(name, p[1], p[0]);
    case Shape::kRightShoulder:
      // 0 below a, 1 on [a, max]: the trapezoid's flat top is closed at a, as flcgen's x >= b.
      if (p[0] == p[1]) return std::make_unique<fl::Trapezoid>(name, p[0], p[0], input_max, input_max);
      return std::make_unique<fl::Ramp>(name, p[0], p[1]);
    case Shape::kGaussian: return std::make_unique<fl::Gaussian>(name, p[0], p[1]);
    case Shape::kGaussian2: return std::make_unique<fl::GaussianProduct>(name, p[0], p[1], p[2], p[3]);
    case Shape::kBell: return std::make_unique<fl::Bell>(name, p[0], p[1], p[2]);
    case Shape::kSigmoid: return std::make_unique<fl::Sigmoid>(name, p[0], p[1]);
    case Shape::kSigmoidDifference: return std::make_unique<fl::SigmoidDifference>(name, p[0], p[1], p[2], p[3]);
    case Shape::kSigmoidProduct: return std::make_unique<fl::SigmoidProduct>(name, p[0], p[1], p[2], p[3]);
    case Shape::kZShape: return std::make_unique<fl::ZShape>(name, p[0], p[1]);
    case Shape::kSShape: return std::make_unique<fl::SShape>(name, p[0], p[1]);
    case Shape::kPiShape: return std::make_unique<fl::PiShape>(name, p[0], p[1], p[2], p[3]);
  }
  throw std::invalid_argument("fuzzylite bridge: unknown shape of term '" + term.name + "'");
}

std::string fuzzylite_rule_text(const Spec& spec, const Rule& rule) {
  std::string antecedent;
  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    if (rule.antecedent[i] == Rule::kAnyTerm) continue;
    const InputVariable& input = spec.inputs[i];
    antecedent += (antecedent.empty() ? "" : rule.connective == Connective::kAnd ? " and " : " or ") +
                  checked_name(input.name) + " is " +
                  checked_name(input.terms[static_cast<size_t>(rule.antecedent[i])].name);
  }
  if (antecedent.empty()) throw std::invalid_argument("fuzzylite bridge: a rule must test at least one input");
  return "if " + antecedent + " then " + checked_name(spec.output.name) + " is " +
         checked_name(spec.output.terms[static_cast<size_t>(rule.consequent)].name);
}

FuzzyliteController::FuzzyliteController(const Spec& spec) : engine_(std::make_unique<fl::Engine>(spec.name)) {
  for (const InputVariable& input : spec.inputs) {
    auto variable = std::make_unique<fl::InputVariable>(checked_name(input.name), input.min, input.max);
    for (const Term& term : input.terms) variable->addTerm(make_fuzzylite_term(term, input.min, input.max).release());
    inputs_.push_back(variable.get());
    ranges_.emplace_back(input.min, input.max);
    engine_->addInputVariable(variable.release());
  }

  auto output = std::make_unique<fl::OutputVariable>(checked_name(spec.output.name), spec.output.min, spec.output.max);
  const Inference& inference = spec.inference;
  for (const OutputTerm& term : spec.output.terms) {
    switch (spec.output.kind) {
      case OutputKind::kConstant: output->addTerm(new fl::Constant(checked_name(term.name), term.value)); break;
      case OutputKind::kLinear: {
        std::vector<fl::scalar> coefficients(term.coefficients.begin(), term.coefficients.end());
        coefficients.push_back(term.value);  // fuzzylite's c_1 ... c_n k
        output->addTerm(new fl::Linear(checked_name(term.name), coefficients, engine_.get()));
        break;
      }
      case OutputKind::kMamdani:
        output->addTerm(make_fuzzylite_term(term.set, spec.output.min, spec.output.max).release());
        break;
    }
  }
  const int resolution = inference.resolution;
  switch (inference.defuzzifier) {
    case Defuzzifier::kWeightedAverage:
      output->setDefuzzifier(new fl::WeightedAverage(fl::WeightedDefuzzifier::TakagiSugeno));
      break;
    case Defuzzifier::kWeightedSum: output->setDefuzzifier(new fl::WeightedSum(fl::WeightedDefuzzifier::TakagiSugeno)); break;
    case Defuzzifier::kCentroid: output->setDefuzzifier(new fl::Centroid(resolution)); break;
    case Defuzzifier::kBisector: output->setDefuzzifier(new fl::Bisector(resolution)); break;
    case Defuzzifier::kMeanOfMaximum: output->setDefuzzifier(new fl::MeanOfMaximum(resolution)); break;
    case Defuzzifier::kSmallestOfMaximum: output->setDefuzzifier(new fl::SmallestOfMaximum(resolution)); break;
    case Defuzzifier::kLargestOfMaximum: output->setDefuzzifier(new fl::LargestOfMaximum(resolution)); break;
  }
  if (spec.is_mamdani()) {
    if (inference.sampling != Inference::Sampling::kMidpoint)
      throw std::invalid_argument("fuzzylite bridge: fuzzylite samples at midpoints only");
    if (inference.aggregation == Aggregation::kMax)
      output->setAggregation(new fl::Maximum);
    else
      output->setAggregation(new fl::UnboundedSum);
  } else {
    output->setAggregation(fl::null);  // Takagi-Sugeno: the defuzzifier reads each fired term
  }
  output->setDefaultValue(spec.output.default_value);
  output->setLockPreviousValue(false);
  output->setLockValueInRange(false);  // flcgen does not clamp the output either
  output_ = output.get();
  engine_->addOutputVariable(output.release());

  auto rules = std::make_unique<fl::RuleBlock>("rules");
  if (inference.and_operator == AndOperator::kProduct)
    rules->setConjunction(new fl::AlgebraicProduct);
  else
    rules->setConjunction(new fl::Minimum);
  if (inference.or_operator == OrOperator::kMax)
    rules->setDisjunction(new fl::Maximum);
  else
    rules->setDisjunction(new fl::AlgebraicSum);
  if (spec.is_mamdani()) {
    if (inference.implication == Implication::kMin)
      rules->setImplication(new fl::Minimum);
    else
      rules->setImplication(new fl::AlgebraicProduct);
  }
  rules->setActivation(new fl::General);
  for (const Rule& rule : spec.rules) rules->addRule(fl::Rule::parse(fuzzylite_rule_text(spec, rule), engine_.get()));
  engine_->addRuleBlock(rules.release());

  std::string status;
  if (!engine_->isReady(&status)) throw std::runtime_error("fuzzylite bridge: engine not ready: " + status);
}

double FuzzyliteController::evaluate(const double* inputs) {
  for (size_t i = 0; i < inputs_.size(); ++i)
    inputs_[i]->setValue(std::clamp(inputs[i], ranges_[i].first, ranges_[i].second));
  engine_->process();
  return output_->getValue();
}

}  // namespace flcgen::oracle
