// Arithmetic expressions over named variables, parsed and evaluated by muparser.
//
// An ExpressionSet owns the values of its variables (one slot each, in the order given) and the
// compiled expressions that read them: set the slots, then evaluate. Nothing is allocated after
// the expressions are added. Each plant instance has its own set, so instances on different
// threads share nothing.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mu {
class Parser;
}

namespace flcgen::sim {

// What is wrong with an expression, and where: `position` is the 0-based offset in its text.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(int position, const std::string& message) : std::runtime_error(message), position_(position) {}
  int position() const { return position_; }

 private:
  int position_;
};

class ExpressionSet {
 public:
  // `kinds` names, for messages, what the variables are ("state", "input", ...), one per name.
  ExpressionSet(std::vector<std::string> names, std::vector<std::string> kinds);
  ~ExpressionSet();
  ExpressionSet(const ExpressionSet&) = delete;
  ExpressionSet& operator=(const ExpressionSet&) = delete;

  // Compiles text; throws ExpressionError for a syntax error, an unknown name (the message lists
  // the names that exist) or an assignment. Returns the expression's index.
  int add(const std::string& text);

  // A comma-separated list, evaluated in one call, whose items may assign to variables
  // ("a = x * y, a + 1"): how a model computes its definitions and derivatives together. Only
  // for text built from expressions that add() has accepted; a failure here is a logic error.
  int add_list(const std::string& text, int results);
  // The list's results, in order; `results` of them.
  const double* evaluate_list(int list) const;

  double* slots() { return slots_.data(); }
  double& slot(int i) { return slots_[static_cast<size_t>(i)]; }
  int slot_of(const std::string& name) const;  // -1 when absent
  double evaluate(int expression) const;
  int size() const { return static_cast<int>(parsers_.size()); }

 private:
  std::vector<std::string> names_, kinds_;
  std::vector<double> slots_;  // never resized after construction: the parsers hold their addresses
  std::vector<std::unique_ptr<mu::Parser>> parsers_;
};

// A name a variable may have: an identifier that is not one of muparser's functions or constants.
// Returns an empty string when it may, else why not.
std::string check_variable_name(const std::string& name);

}  // namespace flcgen::sim
