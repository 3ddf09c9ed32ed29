#include "common/expression.hpp"

#include <algorithm>
#include <cctype>

#include <muParser.h>

namespace flcgen::sim {
namespace {

const std::vector<std::string>& reserved_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    const mu::Parser parser;
    for (const auto& [name, callback] : parser.GetFunDef()) out.push_back(name);
    for (const auto& [name, value] : parser.GetConst()) out.push_back(name);
    return out;
  }();
  return names;
}

// muparser lets '=' assign to a variable; a model's expressions only read them.
int assignment_position(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=') continue;
    const char before = i > 0 ? text[i - 1] : ' ', after = i + 1 < text.size() ? text[i + 1] : ' ';
    if (before == '<' || before == '>' || before == '!' || before == '=' || after == '=') continue;
    return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

std::string check_variable_name(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_'))
    return "a name starts with a letter or '_'";
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return "a name has only letters, digits and '_'";
  const std::vector<std::string>& reserved = reserved_names();
  if (std::find(reserved.begin(), reserved.end(), name) != reserved.end())
    return "'" + name + "' is a function or constant of the expression language";
  return "";
}

ExpressionSet::ExpressionSet(std::vector<std::string> names, std::vector<std::string> kinds)
    : names_(std::move(names)), kinds_(std::move(kinds)), slots_(names_.size(), 0.0) {
  kinds_.resize(names_.size(), "variable");
}

ExpressionSet::~ExpressionSet() = default;

int ExpressionSet::slot_of(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

int ExpressionSet::add(const std::string& text) {
  if (const int at = assignment_position(text); at >= 0)
    throw ExpressionError(at, "'=' assigns; an expression may only compare (==, <=, >=, !=)");
  auto parser = std::make_unique<mu::Parser>();
  try {
    for (size_t i = 0; i < names_.size(); ++i) parser->DefineVar(names_[i], &slots_[i]);
    parser->SetExpr(text);
    parser->Eval();  // compiles to bytecode; later calls only evaluate
    if (parser->GetNumResults() != 1) throw ExpressionError(0, "expected one expression, got a comma-separated list");
  } catch (const mu::Parser::exception_type& e) {
    // muparser may place an error at the end past the last character; the end is where it is.
    const int position = std::clamp(e.GetPos(), 0, static_cast<int>(text.size()));
    if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN || e.GetCode() == mu::ecUNEXPECTED_VAR) {
      std::string known;
      for (size_t i = 0; i < names_.size(); ++i) known += (known.empty() ? "" : ", ") + kinds_[i] + " " + names_[i];
      throw ExpressionError(position, "unknown name '" + e.GetToken() + "'; expected a function, a number or one of: " +
                                          (known.empty() ? std::string("(no names are defined here)") : known));
    }
    std::string message = e.GetMsg();
    // muparser ends its messages with " at position N." (0-based); the caller reports a column.
    if (const size_t at = message.find(" at position"); at != std::string::npos) message.erase(at);
    if (const size_t at = message.find(" at expression position"); at != std::string::npos) message.erase(at);
    if (!message.empty() && message.back() == '.') message.pop_back();
    throw ExpressionError(position, message);
  }
  parsers_.push_back(std::move(parser));
  return static_cast<int>(parsers_.size()) - 1;
}

int ExpressionSet::add_list(const std::string& text, int results) {
  auto parser = std::make_unique<mu::Parser>();
  try {
    for (size_t i = 0; i < names_.size(); ++i) parser->DefineVar(names_[i], &slots_[i]);
    parser->SetExpr(text);
    int count = 0;
    parser->Eval(count);
    if (count != results) throw std::logic_error("expected " + std::to_string(results) + " results");
  } catch (const mu::Parser::exception_type& e) {
    throw std::logic_error("a combined expression list failed to compile: " + e.GetMsg());
  }
  parsers_.push_back(std::move(parser));
  return static_cast<int>(parsers_.size()) - 1;
}

const double* ExpressionSet::evaluate_list(int list) const {
  int count = 0;
  return parsers_[static_cast<size_t>(list)]->Eval(count);
}

double ExpressionSet::evaluate(int expression) const { return parsers_[static_cast<size_t>(expression)]->Eval(); }

}  // namespace flcgen::sim
