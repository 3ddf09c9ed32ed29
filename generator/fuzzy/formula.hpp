// A formula of the controller's variables: fuzzylite's Function terms and the right-hand sides a
// spec writes as text. Parsed once by muparser (Debian's libmuparser) into its bytecode.
//
// Besides muparser's own functions and operators (+ - * / ^, comparisons, && ||, sin, exp, ...),
// a formula has fuzzylite's: fabs, log (natural), log10, log1p, floor, ceil, round (half away from
// zero), pow, atan2, fmod, the comparisons gt ge eq neq le lt as functions, % (fmod), ~ (negation)
// and ! (logical not).
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace mu {
class Parser;
}

namespace flcgen {

// What is wrong with a formula: `column` is the 0-based offset in its text.
struct FormulaError {
  int column = 0;
  std::string message;
};

class Formula {
 public:
  // `variables` are the names the formula may read; throws FormulaError for a syntax error or an
  // unknown name.
  static std::shared_ptr<const Formula> compile(const std::string& text, const std::vector<std::string>& variables);
  ~Formula();
  Formula(const Formula&) = delete;
  Formula& operator=(const Formula&) = delete;

  // values[i] is variables[i]'s value. Safe to call from several threads (calls are serialized:
  // muparser's evaluation writes to the parser).
  double evaluate(const double* values) const;
  // Which of the variables the formula reads (indices into the compile-time list).
  const std::vector<int>& reads() const { return reads_; }
  const std::string& text() const { return text_; }

 private:
  Formula() = default;
  std::string text_;
  std::unique_ptr<mu::Parser> parser_;
  std::unique_ptr<double[]> slots_;
  size_t slot_count_ = 0;
  std::vector<int> reads_;
  mutable std::mutex mutex_;
};

}  // namespace flcgen
