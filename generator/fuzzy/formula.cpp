#include "fuzzy/formula.hpp"

#include <cmath>
#include <cctype>
#include <cstring>

#include <muParser.h>

namespace flcgen {
namespace {

double greater(double a, double b) { return a > b; }
double greater_equal(double a, double b) { return a >= b; }
double equal(double a, double b) { return a == b; }
double not_equal(double a, double b) { return a != b; }
double less_equal(double a, double b) { return a <= b; }
double less(double a, double b) { return a < b; }
double absolute(double a) { return std::fabs(a); }
double natural_log(double a) { return std::log(a); }
double log_one_plus(double a) { return std::log1p(a); }
double round_half_away(double a) { return std::round(a); }
double lower(double a) { return std::floor(a); }
double upper(double a) { return std::ceil(a); }
double power(double a, double b) { return std::pow(a, b); }
double arc_tangent2(double a, double b) { return std::atan2(a, b); }
double remainder_of(double a, double b) { return std::fmod(a, b); }
double negate(double a) { return -a; }
double logical_not(double a) { return a == 0.0 ? 1.0 : 0.0; }

}  // namespace

Formula::~Formula() = default;

namespace {

// muparser wants a function's '(' right after its name; fuzzylite writes "sin ( x )" too.
std::string without_space_before_parentheses(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == ' ' || text[i] == '\t') {
      size_t j = i;
      while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
      const bool after_name = !out.empty() && (std::isalnum(static_cast<unsigned char>(out.back())) || out.back() == '_');
      if (j < text.size() && text[j] == '(' && after_name) {
        i = j - 1;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

}  // namespace

std::shared_ptr<const Formula> Formula::compile(const std::string& text, const std::vector<std::string>& variables) {
  std::shared_ptr<Formula> formula(new Formula());
  formula->text_ = text;
  formula->parser_ = std::make_unique<mu::Parser>();
  formula->slot_count_ = variables.size();
  formula->slots_ = std::make_unique<double[]>(variables.size() + 1);
  mu::Parser& parser = *formula->parser_;
  try {
    parser.DefineFun("gt", greater);
    parser.DefineFun("ge", greater_equal);
    parser.DefineFun("eq", equal);
    parser.DefineFun("neq", not_equal);
    parser.DefineFun("le", less_equal);
    parser.DefineFun("lt", less);
    parser.DefineFun("fabs", absolute);
    parser.DefineFun("log", natural_log);
    parser.DefineFun("log1p", log_one_plus);
    parser.DefineFun("round", round_half_away);
    parser.DefineFun("floor", lower);
    parser.DefineFun("ceil", upper);
    parser.DefineFun("pow", power);
    parser.DefineFun("atan2", arc_tangent2);
    parser.DefineFun("fmod", remainder_of);
    parser.DefineOprt("%", remainder_of, mu::prMUL_DIV, mu::oaLEFT);
    parser.DefineInfixOprt("~", negate);
    parser.DefineInfixOprt("!", logical_not);
    for (size_t i = 0; i < variables.size(); ++i) parser.DefineVar(variables[i], &formula->slots_[i]);
    parser.SetExpr(without_space_before_parentheses(text));
    for (size_t i = 0; i < variables.size(); ++i) formula->slots_[i] = 1.0;
    parser.Eval();  // parses: syntax errors and unknown names surface here
    const mu::varmap_type used = parser.GetUsedVar();
    for (size_t i = 0; i < variables.size(); ++i)
      if (used.count(variables[i])) formula->reads_.push_back(static_cast<int>(i));
  } catch (const mu::Parser::exception_type& error) {
    const long long position = static_cast<long long>(error.GetPos());
    std::string message = error.GetMsg();
    // muparser ends its messages with " at position N." or "."; the caller gives the position.
    const size_t at = message.find(" at position");
    if (at != std::string::npos) message.erase(at);
    while (!message.empty() && message.back() == '.') message.pop_back();
    throw FormulaError{position < 0 || position > static_cast<long long>(text.size()) ? 0 : static_cast<int>(position),
                       message};
  }
  return formula;
}

double Formula::evaluate(const double* values) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::memcpy(slots_.get(), values, slot_count_ * sizeof(double));
  try {
    return parser_->Eval();
  } catch (const mu::Parser::exception_type&) {
    return std::nan("");  // only a runtime fault reaches here (the text parsed): no number
  }
}

}  // namespace flcgen
