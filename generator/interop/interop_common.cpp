#include <algorithm>
#include <cmath>

#include "common/number_format.hpp"
#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {

std::string number_text(double value) { return format_number(value); }

bool is_identifier(const std::string& text) {
  if (text.empty() || (text[0] >= '0' && text[0] <= '9')) return false;
  return std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string checked_name(const TokenCursor& cursor, const Token& token, const std::string& what) {
  if (!is_identifier(token.text))
    cursor.fail(token, what + " '" + token.text +
                           "' is not a flcgen name; expected letters, digits and '_', not starting with a digit");
  return token.text;
}

std::string sanitized_name(const std::string& text) {
  std::string name;
  for (char c : text) name += is_identifier(std::string(1, c)) || (c >= '0' && c <= '9') ? c : '_';
  if (name.empty()) return "unnamed";
  if (name[0] >= '0' && name[0] <= '9') name = "_" + name;
  return name;
}

std::string file_stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

bool consequents_unique(const Spec& spec) {
  for (size_t r = 0; r < spec.rules.size(); ++r)
    for (size_t s = 0; s < r; ++s)
      if (spec.rules[r].consequent == spec.rules[s].consequent) return false;
  return true;
}

void export_error(const SourceLocation& where, const std::string& message) { throw SpecError(where, message); }

namespace {

struct FuzzyliteClass {
  const char* name;
  Shape shape;
  int count;
};
constexpr FuzzyliteClass kClasses[] = {
    {"Triangle", Shape::kTriangle, 3},          {"Trapezoid", Shape::kTrapezoid, 4},
    {"Ramp", Shape::kRightShoulder, 2},         {"Rectangle", Shape::kTrapezoid, 2},
    {"Gaussian", Shape::kGaussian, 2},          {"GaussianProduct", Shape::kGaussian2, 4},
    {"Bell", Shape::kBell, 3},                  {"Sigmoid", Shape::kSigmoid, 2},
    {"SigmoidDifference", Shape::kSigmoidDifference, 4}, {"SigmoidProduct", Shape::kSigmoidProduct, 4},
    {"ZShape", Shape::kZShape, 2},              {"SShape", Shape::kSShape, 2},
    {"PiShape", Shape::kPiShape, 4},
};
constexpr const char* kSupported =
    "Triangle, Trapezoid, Ramp, Rectangle, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference, "
    "SigmoidProduct, ZShape, SShape, PiShape, Constant, Linear";

// fuzzylite lets every term take a last, optional height; flcgen's terms all have height 1.
void check_height(const TokenCursor& cursor, const Token& class_token, const std::string& name,
                  const std::vector<double>& parameters, const std::vector<Token>& tokens, int count) {
  const size_t n = static_cast<size_t>(count);
  if (parameters.size() == n) return;
  if (parameters.size() == n + 1) {
    if (parameters[n] == 1.0) return;
    cursor.fail(tokens[n], "term '" + name + "': height " + tokens[n].text + " is not supported; expected 1 (or none)");
  }
  cursor.fail(class_token, "term '" + name + "': " + class_token.text + " takes " + std::to_string(count) +
                               " parameters, got " + std::to_string(parameters.size()));
}

}  // namespace

FuzzyliteTerm fuzzylite_term(const TokenCursor& cursor, const Token& class_token, const std::string& name,
                             const std::vector<double>& parameters, const std::vector<Token>& parameter_tokens) {
  FuzzyliteTerm result;
  const std::string& cls = class_token.text;
  if (cls == "Constant") {
    check_height(cursor, class_token, name, parameters, parameter_tokens, 1);
    result.kind = FuzzyliteTerm::Kind::kConstant;
    result.values = {parameters[0]};
    return result;
  }
  if (cls == "Linear") {
    result.kind = FuzzyliteTerm::Kind::kLinear;
    result.values = parameters;
    return result;
  }
  for (const FuzzyliteClass& c : kClasses) {
    if (cls != c.name) continue;
    check_height(cursor, class_token, name, parameters, parameter_tokens, c.count);
    Term& term = result.term;
    term.name = name;
    term.shape = c.shape;
    const auto& p = parameters;
    if (cls == "Ramp") {
      if (p[0] == p[1])
        cursor.fail(class_token, "term '" + name + "': a Ramp with equal start and end (" + number_text(p[0]) +
                                     ") is 0 everywhere in fuzzylite; flcgen has no such term");
      if (p[0] < p[1]) {
        term.points = {p[0], p[1], 0, 0};
      } else {
        term.shape = Shape::kLeftShoulder;
        term.points = {p[1], p[0], 0, 0};
      }
    } else if (cls == "Rectangle") {
      term.points = {p[0], p[0], p[1], p[1]};
    } else {
      for (int k = 0; k < c.count; ++k) term.points[static_cast<size_t>(k)] = p[static_cast<size_t>(k)];
    }
    return result;
  }
  for (const char* known : {"Discrete", "Concave", "Cosine", "Spike", "Binary", "Function", "Activated", "Aggregated"})
    if (cls == known)
      cursor.fail(class_token, "term '" + name + "': fuzzylite's " + cls + " term is not supported; expected one of " +
                                   kSupported);
  cursor.fail(class_token, "term '" + name + "': unknown term class '" + cls + "'; expected one of " + kSupported);
}

std::string fuzzylite_term_text(const Term& term, double range_min, double range_max) {
  const auto& p = term.points;
  const auto join = [](const char* cls, std::initializer_list<double> values) {
    std::string out = cls;
    for (double v : values) out += " " + number_text(v);
    return out;
  };
  switch (term.shape) {
    case Shape::kTriangle: return join("Triangle", {p[0], p[1], p[2]});
    case Shape::kTrapezoid: return join("Trapezoid", {p[0], p[1], p[2], p[3]});
    case Shape::kLeftShoulder:
      // fl::Ramp(a, a) is 0 everywhere: a vertical edge is a trapezoid from the range start.
      if (p[0] == p[1]) {
        const double start = std::min(range_min, p[0]);
        return join("Trapezoid", {start, start, p[0], p[0]});
      }
      return join("Ramp", {p[1], p[0]});
    case Shape::kRightShoulder:
      if (p[0] == p[1]) {
        const double end = std::max(range_max, p[1]);
        return join("Trapezoid", {p[1], p[1], end, end});
      }
      return join("Ramp", {p[0], p[1]});
    case Shape::kGaussian: return join("Gaussian", {p[0], p[1]});
    case Shape::kGaussian2: return join("GaussianProduct", {p[0], p[1], p[2], p[3]});
    case Shape::kBell: return join("Bell", {p[0], p[1], p[2]});
    case Shape::kSigmoid: return join("Sigmoid", {p[0], p[1]});
    case Shape::kSigmoidDifference: return join("SigmoidDifference", {p[0], p[1], p[2], p[3]});
    case Shape::kSigmoidProduct: return join("SigmoidProduct", {p[0], p[1], p[2], p[3]});
    case Shape::kZShape: return join("ZShape", {p[0], p[1]});
    case Shape::kSShape: return join("SShape", {p[0], p[1]});
    case Shape::kPiShape: return join("PiShape", {p[0], p[1], p[2], p[3]});
  }
  return "";
}

int rule_input(const TokenCursor& cursor, const Spec& spec, const Token& variable) {
  const int input = spec.input_with_name(variable.text);
  if (input < 0) {
    std::string names;
    for (const InputVariable& in : spec.inputs) names += (names.empty() ? "" : ", ") + in.name;
    cursor.fail(variable, "unknown input variable '" + variable.text + "'; expected one of " + names);
  }
  return input;
}

void add_antecedent(const TokenCursor& cursor, const Spec& spec, Rule& rule, int input, const Token& variable,
                    const Token& term) {
  const InputVariable& in = spec.inputs[static_cast<size_t>(input)];
  const int index = in.term_index(term.text);
  if (index < 0) {
    std::string names;
    for (const Term& t : in.terms) names += (names.empty() ? "" : ", ") + t.name;
    cursor.fail(term, "unknown term '" + term.text + "' of input '" + variable.text + "'; expected one of " + names);
  }
  if (rule.antecedent[static_cast<size_t>(input)] != Rule::kAnyTerm)
    cursor.fail(variable, "rule tests input '" + variable.text + "' twice; expected each input once");
  rule.antecedent[static_cast<size_t>(input)] = index;
}

}  // namespace flcgen::interop::detail
