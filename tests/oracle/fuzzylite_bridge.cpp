#include "oracle/fuzzylite_bridge.hpp"

#include <algorithm>
#include <stdexcept>

#include "spec/rule_text.hpp"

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

fl::TNorm* tnorm(TNorm op) {
  switch (op) {
    case TNorm::kMinimum: return new fl::Minimum;
    case TNorm::kProduct: return new fl::AlgebraicProduct;
    case TNorm::kBoundedDifference: return new fl::BoundedDifference;
    case TNorm::kDrasticProduct: return new fl::DrasticProduct;
    case TNorm::kEinsteinProduct: return new fl::EinsteinProduct;
    case TNorm::kHamacherProduct: return new fl::HamacherProduct;
    case TNorm::kNilpotentMinimum: return new fl::NilpotentMinimum;
  }
  return nullptr;
}

fl::SNorm* snorm(SNorm op) {
  switch (op) {
    case SNorm::kMaximum: return new fl::Maximum;
    case SNorm::kProbabilisticSum: return new fl::AlgebraicSum;
    case SNorm::kBoundedSum: return new fl::BoundedSum;
    case SNorm::kDrasticSum: return new fl::DrasticSum;
    case SNorm::kEinsteinSum: return new fl::EinsteinSum;
    case SNorm::kHamacherSum: return new fl::HamacherSum;
    case SNorm::kNilpotentMaximum: return new fl::NilpotentMaximum;
    case SNorm::kNormalizedSum: return new fl::NormalizedSum;
    case SNorm::kUnboundedSum: return new fl::UnboundedSum;
  }
  return nullptr;
}

fl::Activation* activation(const Activation& a) {
  switch (a.kind) {
    case Activation::Kind::kGeneral: return new fl::General;
    case Activation::Kind::kProportional: return new fl::Proportional;
    case Activation::Kind::kFirst: return new fl::First(a.count, a.threshold);
    case Activation::Kind::kLast: return new fl::Last(a.count, a.threshold);
    case Activation::Kind::kHighest: return new fl::Highest(a.count);
    case Activation::Kind::kLowest: return new fl::Lowest(a.count);
    case Activation::Kind::kThreshold: {
      static const fl::Threshold::Comparison comparisons[] = {
          fl::Threshold::LessThan, fl::Threshold::LessThanOrEqualTo, fl::Threshold::EqualTo,
          fl::Threshold::NotEqualTo, fl::Threshold::GreaterThanOrEqualTo, fl::Threshold::GreaterThan};
      return new fl::Threshold(comparisons[static_cast<int>(a.comparison)], a.threshold);
    }
  }
  return new fl::General;
}

}  // namespace

std::unique_ptr<fl::Term> make_fuzzylite_term(const Term& term, double input_min, double input_max,
                                              const fl::Engine* engine) {
  const auto& p = term.points;
  const std::string& name = checked_name(term.name);
  std::unique_ptr<fl::Term> made;
  switch (term.shape) {
    case Shape::kTriangle: made = std::make_unique<fl::Triangle>(name, p[0], p[1], p[2]); break;
    case Shape::kTrapezoid: made = std::make_unique<fl::Trapezoid>(name, p[0], p[1], p[2], p[3]); break;
    case Shape::kLeftShoulder:
      // 1 on [min, a], 0 beyond: the trapezoid's flat top is closed at a, as flcgen's x <= a.
      if (p[0] == p[1])
        made = std::make_unique<fl::Trapezoid>(name, std::min(input_min, p[0]), std::min(input_min, p[0]), p[0], p[0]);
      else
        made = std::make_unique<fl::Ramp>(name, p[1], p[0]);
      break;
    case Shape::kRightShoulder:
      // 0 below a, 1 on [a, max]: the trapezoid's flat top is closed at a, as flcgen's x >= b.
      if (p[0] == p[1])
        made = std::make_unique<fl::Trapezoid>(name, p[0], p[0], std::max(input_max, p[1]), std::max(input_max, p[1]));
      else
        made = std::make_unique<fl::Ramp>(name, p[0], p[1]);
      break;
    case Shape::kDiscrete: {
      std::vector<fl::Discrete::Pair> xy;
      for (const auto& [x, y] : term.xy) xy.emplace_back(x, y);
      made = std::make_unique<fl::Discrete>(name, xy);
      break;
    }
    case Shape::kGaussian: made = std::make_unique<fl::Gaussian>(name, p[0], p[1]); break;
    case Shape::kGaussian2: made = std::make_unique<fl::GaussianProduct>(name, p[0], p[1], p[2], p[3]); break;
    case Shape::kBell: made = std::make_unique<fl::Bell>(name, p[0], p[1], p[2]); break;
    case Shape::kSigmoid: made = std::make_unique<fl::Sigmoid>(name, p[0], p[1]); break;
    case Shape::kSigmoidDifference: made = std::make_unique<fl::SigmoidDifference>(name, p[0], p[1], p[2], p[3]); break;
    case Shape::kSigmoidProduct: made = std::make_unique<fl::SigmoidProduct>(name, p[0], p[1], p[2], p[3]); break;
    case Shape::kZShape: made = std::make_unique<fl::ZShape>(name, p[0], p[1]); break;
    case Shape::kSShape: made = std::make_unique<fl::SShape>(name, p[0], p[1]); break;
    case Shape::kPiShape: made = std::make_unique<fl::PiShape>(name, p[0], p[1], p[2], p[3]); break;
    case Shape::kConcave: made = std::make_unique<fl::Concave>(name, p[0], p[1]); break;
    case Shape::kCosine: made = std::make_unique<fl::Cosine>(name, p[0], p[1]); break;
    case Shape::kSpike: made = std::make_unique<fl::Spike>(name, p[0], p[1]); break;
    case Shape::kBinary: made = std::make_unique<fl::Binary>(name, p[0], p[1]); break;
    case Shape::kConstant: return std::make_unique<fl::Constant>(name, p[0]);
    case Shape::kFunction: {
      auto function = std::make_unique<fl::Function>(name, term.function.text, engine);
      function->load();
      return function;
    }
  }
  if (!made) throw std::invalid_argument("fuzzylite bridge: unknown shape of term '" + term.name + "'");
  made->setHeight(term.height);
  return made;
}

std::string fuzzylite_rule_text(const Spec& spec, const Rule& rule) {
  for (const InputVariable& input : spec.inputs) {
    checked_name(input.name);
    for (const Term& term : input.terms) checked_name(term.name);
  }
  for (const OutputVariable& output : spec.outputs) {
    checked_name(output.name);
    for (const OutputTerm& term : output.terms) checked_name(term.name);
  }
  return rule_text(rule, spec);
}

FuzzyliteController::FuzzyliteController(const Spec& spec) : engine_(std::make_unique<fl::Engine>(spec.name)) {
  for (const OutputVariable& output : spec.outputs) {
    if (output.kind != OutputKind::kMamdani) continue;
    if (output.sampling != Sampling::kMidpoint)
      throw std::invalid_argument("fuzzylite bridge: fuzzylite samples at midpoints only");
    if (spec.semantics == Semantics::kMatlab && output.defuzzifier != Defuzzifier::kCentroid)
      throw std::invalid_argument("fuzzylite bridge: MATLAB's defuzzifiers are not fuzzylite's");
  }
  for (const Rule& rule : spec.rules)
    for (const Conclusion& c : rule.conclusions)
      if (c.complement) throw std::invalid_argument("fuzzylite bridge: fuzzylite has no complemented conclusion");

  for (const InputVariable& input : spec.inputs) {
    auto variable = std::make_unique<fl::InputVariable>(checked_name(input.name), input.min, input.max);
    variable->setLockValueInRange(input.lock_range);
    variable->setEnabled(input.enabled);
    inputs_.push_back(variable.get());
    engine_->addInputVariable(variable.release());
  }
  // Outputs before the input terms: a Function term reads every variable of the engine.
  for (const OutputVariable& spec_output : spec.outputs) {
    auto output = std::make_unique<fl::OutputVariable>(checked_name(spec_output.name), spec_output.min, spec_output.max);
    outputs_.push_back(output.get());
    engine_->addOutputVariable(output.release());
  }
  for (size_t i = 0; i < spec.inputs.size(); ++i)
    for (const Term& term : spec.inputs[i].terms)
      inputs_[i]->addTerm(make_fuzzylite_term(term, spec.inputs[i].min, spec.inputs[i].max, engine_.get()).release());
  for (size_t o = 0; o < spec.outputs.size(); ++o) {
    const OutputVariable& spec_output = spec.outputs[o];
    fl::OutputVariable* output = outputs_[o];
    for (const OutputTerm& term : spec_output.terms) {
      switch (term.form) {
        case OutputTerm::Form::kConstant: output->addTerm(new fl::Constant(checked_name(term.name), term.value)); break;
        case OutputTerm::Form::kLinear: {
          std::vector<fl::scalar> coefficients(term.coefficients.begin(), term.coefficients.end());
          coefficients.push_back(term.value);  // fuzzylite's c_1 ... c_n k
          output->addTerm(new fl::Linear(checked_name(term.name), coefficients, engine_.get()));
          break;
        }
        case OutputTerm::Form::kFunction: {
          auto* function = new fl::Function(checked_name(term.name), term.function.text, engine_.get());
          function->load();
          output->addTerm(function);
          break;
        }
        case OutputTerm::Form::kSet:
          output->addTerm(make_fuzzylite_term(term.set, spec_output.min, spec_output.max, engine_.get()).release());
          break;
      }
    }
    const int resolution = spec_output.resolution;
    const auto weighted_type = spec_output.kind == OutputKind::kTsukamoto ? fl::WeightedDefuzzifier::Tsukamoto
                                                                           : fl::WeightedDefuzzifier::TakagiSugeno;
    switch (spec_output.defuzzifier) {
      case Defuzzifier::kWeightedAverage: output->setDefuzzifier(new fl::WeightedAverage(weighted_type)); break;
      case Defuzzifier::kWeightedSum: output->setDefuzzifier(new fl::WeightedSum(weighted_type)); break;
      case Defuzzifier::kCentroid: output->setDefuzzifier(new fl::Centroid(resolution)); break;
      case Defuzzifier::kBisector: output->setDefuzzifier(new fl::Bisector(resolution)); break;
      case Defuzzifier::kMeanOfMaximum: output->setDefuzzifier(new fl::MeanOfMaximum(resolution)); break;
      case Defuzzifier::kSmallestOfMaximum: output->setDefuzzifier(new fl::SmallestOfMaximum(resolution)); break;
      case Defuzzifier::kLargestOfMaximum: output->setDefuzzifier(new fl::LargestOfMaximum(resolution)); break;
    }
    output->setAggregation(spec_output.aggregation ? snorm(*spec_output.aggregation) : fl::null);
    output->setDefaultValue(spec_output.default_value);
    output->setLockPreviousValue(spec_output.lock_previous);
    output->setLockValueInRange(spec_output.lock_range);
    output->setEnabled(spec_output.enabled);
  }

  for (size_t b = 0; b < spec.blocks.size(); ++b) {
    const RuleBlock& block = spec.blocks[b];
    auto rules = std::make_unique<fl::RuleBlock>(block.name);
    rules->setEnabled(block.enabled);
    rules->setConjunction(tnorm(block.conjunction));
    rules->setDisjunction(snorm(block.disjunction));
    rules->setImplication(tnorm(block.implication));
    rules->setActivation(activation(block.activation));
    for (const Rule& rule : spec.rules) {
      if (rule.block != static_cast<int>(b)) continue;
      fl::Rule* made = fl::Rule::parse(fuzzylite_rule_text(spec, rule), engine_.get());
      made->setEnabled(rule.enabled);
      rules->addRule(made);
    }
    engine_->addRuleBlock(rules.release());
  }

  std::string status;
  if (!engine_->isReady(&status)) throw std::runtime_error("fuzzylite bridge: engine not ready: " + status);
}

void FuzzyliteController::evaluate(const double* inputs, double* outputs) {
  for (size_t i = 0; i < inputs_.size(); ++i) inputs_[i]->setValue(inputs[i]);
  engine_->process();
  for (size_t o = 0; o < outputs_.size(); ++o) outputs[o] = outputs_[o]->getValue();
}

double FuzzyliteController::evaluate(const double* inputs) {
  for (size_t i = 0; i < inputs_.size(); ++i) inputs_[i]->setValue(inputs[i]);
  engine_->process();
  return outputs_[0]->getValue();
}

}  // namespace flcgen::oracle
