// IEC 61131-7 FCL (Fuzzy Control Language) with fuzzylite's extensions, read into flcgen's model
// with fuzzylite's semantics (fuzzylite is the tool that runs FCL here): a term may be a point
// list, a singleton or a fuzzylite class ("TERM z := Gaussian 0 0.3;"); RANGE, LOCK, ENABLED and
// DEFAULT := value | NC as fuzzylite reads them; ACCU in DEFUZZIFY or (IEC) in RULEBLOCK.
// Keywords are case-insensitive (IEC 61131-3), names case-sensitive; comments are (* *), /* */,
// // and #. docs/interop.md has the mapping.
#include <algorithm>
#include <cmath>
#include <cctype>
#include <map>
#include <optional>
#include <sstream>

#include "interop/interop_detail.hpp"
#include "spec/rule_text.hpp"

namespace flcgen::interop::detail {
namespace {

std::string upper(const std::string& text) {
  std::string out = text;
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

bool is_keyword(const Token& token, const char* keyword) {
  return token.kind == Token::Kind::kWord && upper(token.text) == keyword;
}

struct Choice {
  Token token;
  std::string text;  // upper case
};

// A term as written.
struct TermDraft {
  Token name_token, value_token;
  std::string name, label;
  FuzzyliteTerm term;  // kSet from points or a class, kConstant from a singleton, ...
};

struct BlockDraft {
  Token header;
  bool seen = false;
  std::vector<TermDraft> terms;
  NameScope term_names;
  std::optional<std::pair<double, double>> range;
  std::optional<Choice> method, accu;
  std::optional<double> default_value;
  bool no_change = false, lock_range = false, enabled = true;
};

// jFuzzyLogic's lower-case shape names, read as the fuzzylite classes they are.
const std::map<std::string, std::string> kShapeAliases = {
    {"trian", "Triangle"}, {"trape", "Trapezoid"}, {"gauss", "Gaussian"}, {"gbell", "Bell"}, {"sigm", "Sigmoid"}};

class FclReader {
 public:
  FclReader(const std::string& text, const std::string& path)
      : text_lines_(split_lines(text)), cursor_(tokenize(text, path, {"#", true, true, false, false}), path) {}

  Spec read() {
    spec_.source_path = cursor_.path();
    spec_.semantics = Semantics::kFuzzylite;
    spec_.tolerance = 1e-6;  // fuzzylite's macheps
    const Token start = cursor_.peek();
    if (!is_keyword(start, "FUNCTION_BLOCK")) cursor_.expected(start, "FUNCTION_BLOCK");
    cursor_.next();
    std::string name = file_stem(cursor_.path());
    if (cursor_.peek().kind == Token::Kind::kWord && !is_block_keyword(cursor_.peek())) name = cursor_.next().text;
    NameScope engine;
    engine.take(name, spec_.name, spec_.label);
    for (;;) {
      const Token token = cursor_.peek();
      if (is_keyword(token, "END_FUNCTION_BLOCK")) break;
      cursor_.next();
      if (is_keyword(token, "VAR_INPUT")) variables(true);
      else if (is_keyword(token, "VAR_OUTPUT")) variables(false);
      else if (is_keyword(token, "FUZZIFY")) fuzzify();
      else if (is_keyword(token, "DEFUZZIFY")) defuzzify();
      else if (is_keyword(token, "RULEBLOCK")) rule_block(token);
      else if (token.kind == Token::Kind::kEnd) cursor_.expected(token, "END_FUNCTION_BLOCK");
      else cursor_.expected(token, "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK");
    }
    cursor_.next();
    if (!cursor_.at_end()) cursor_.expected(cursor_.peek(), "the end of the file after END_FUNCTION_BLOCK");
    if (!variables_built_) build_variables(start);
    if (spec_.blocks.empty()) cursor_.fail(start, "expected a RULEBLOCK with the rules");
    if (spec_.rules.empty()) cursor_.fail(start, "the rule blocks hold no rules; expected at least one");
    return spec_;
  }

 private:
  static std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }

  static bool is_block_keyword(const Token& token) {
    for (const char* k : {"VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK", "END_FUNCTION_BLOCK"})
      if (is_keyword(token, k)) return true;
    return false;
  }

  Choice choice_value() {
    const Token& token = cursor_.peek();
    if (token.kind != Token::Kind::kWord) cursor_.expected(token, "a name");
    cursor_.next();
    return {token, upper(token.text)};
  }

  void end_statement() {
    if (cursor_.peek().is_symbol(";")) cursor_.next();
  }

  // VAR_INPUT  name : REAL; ...  END_VAR
  void variables(bool input) {
    while (!is_keyword(cursor_.peek(), "END_VAR")) {
      const Token name = cursor_.expect_word("a variable name or END_VAR");
      cursor_.expect_symbol(":");
      const Token type = cursor_.expect_word("a type (REAL)");
      if (upper(type.text) != "REAL" && upper(type.text) != "LREAL")
        cursor_.fail(type, "variable '" + name.text + "': type " + type.text + " is not supported; expected REAL");
      end_statement();
      if (std::find(declared_.begin(), declared_.end(), name.text) != declared_.end())
        cursor_.fail(name, "variable '" + name.text + "' is declared twice");
      declared_.push_back(name.text);
      (input ? input_names_ : output_names_).push_back(name);
    }
    cursor_.next();
  }

  double signed_number(const std::string& what) {
    const Token& token = cursor_.peek();
    if (token.kind == Token::Kind::kWord) {
      double value = 0;
      if (parse_fuzzylite_number(token.text, &value)) {
        cursor_.next();
        return value;
      }
    }
    return cursor_.expect_number(what);
  }

  // RANGE := ( lo .. hi );
  std::pair<double, double> range_value(const Token& key) {
    cursor_.expect_symbol(":=");
    cursor_.expect_symbol("(");
    const double lo = cursor_.expect_number("RANGE");
    cursor_.expect_symbol("..");
    const double hi = cursor_.expect_number("RANGE");
    cursor_.expect_symbol(")");
    end_statement();
    if (!(lo < hi))
      cursor_.fail(key, "RANGE: expected (min .. max) with min < max, got (" + number_text(lo) + " .. " +
                            number_text(hi) + ")");
    return {lo, hi};
  }

  TermDraft term(BlockDraft& block, bool output) {
    TermDraft draft;
    draft.name_token = cursor_.expect_word("a term name");
    block.term_names.take(draft.name_token.text, draft.name, draft.label);
    cursor_.expect_symbol(":=");
    draft.value_token = cursor_.peek();
    const SourceLocation at = cursor_.where(draft.value_token);
    if (draft.value_token.kind == Token::Kind::kNumber) {
      if (!output)
        cursor_.fail(draft.value_token, "term '" + draft.name_token.text +
                                            "': a singleton belongs to a DEFUZZIFY block; expected a point list such "
                                            "as (0, 0) (1, 1)");
      draft.term.kind = FuzzyliteTerm::Kind::kConstant;
      draft.term.constant = cursor_.next().number;
      draft.term.set.shape = Shape::kConstant;
      draft.term.set.points = {draft.term.constant, 0, 0, 0};
    } else if (draft.value_token.is_symbol("(")) {
      // IEC points: a piecewise-linear membership, flat beyond the first and last point.
      draft.term.set.shape = Shape::kDiscrete;
      while (cursor_.peek().is_symbol("(")) {
        cursor_.next();
        const Token x_token = cursor_.peek();
        if (x_token.kind == Token::Kind::kWord)
          cursor_.fail(x_token, "term '" + draft.name_token.text + "': a point given by a variable ('" + x_token.text +
                                    "') is not supported; expected a number");
        const double x = cursor_.expect_number("term '" + draft.name_token.text + "'");
        cursor_.expect_symbol(",");
        const Token m_token = cursor_.peek();
        const double m = cursor_.expect_number("term '" + draft.name_token.text + "'");
        if (m < 0.0 || m > 1.0)
          cursor_.fail(m_token, "term '" + draft.name_token.text + "': membership degree " + m_token.text +
                                    " is outside [0, 1]");
        cursor_.expect_symbol(")");
        auto& xy = draft.term.set.xy;
        if (!xy.empty() && !(x > xy.back().first))
          cursor_.fail(x_token, "term '" + draft.name_token.text + "': point x = " + x_token.text + " comes after x = " +
                                    number_text(xy.back().first) + "; expected increasing x");
        xy.push_back({x, m});
      }
      if (draft.term.set.xy.size() < 2)
        cursor_.fail(draft.value_token, "term '" + draft.name_token.text + "': expected at least 2 points");
    } else if (draft.value_token.kind == Token::Kind::kWord) {
      // A class and its parameters up to ';' (a Function's formula is the raw text up to it).
      const Token class_token = cursor_.next();
      std::vector<Word> words;
      std::string cls = class_token.text;
      if (const auto alias = kShapeAliases.find(cls); alias != kShapeAliases.end()) cls = alias->second;
      words.push_back({cls, cursor_.where(class_token)});
      const Token after = cursor_.peek();
      while (!cursor_.peek().is_symbol(";") && !cursor_.at_end() &&
             !(cursor_.peek().kind == Token::Kind::kWord && is_statement_keyword(cursor_.peek()) && cls != "Function")) {
        const Token t = cursor_.next();
        if (cls == "Function") continue;
        if (t.is_symbol("-") && cursor_.peek().kind == Token::Kind::kWord) {  // -inf
          const Token w = cursor_.next();
          words.push_back({"-" + w.text, cursor_.where(t)});
          continue;
        }
        words.push_back({t.text, cursor_.where(t)});
      }
      std::string rest;
      SourceLocation rest_at = cursor_.where(after);
      if (cls == "Function") rest = source_between(after, cursor_.peek());
      draft.term = fuzzylite_term(draft.name, words, rest, rest_at);
      if (!output && draft.term.kind == FuzzyliteTerm::Kind::kLinear)
        cursor_.fail(class_token, "term '" + draft.name_token.text + "': a Linear term has no degree of membership; "
                                                                     "expected a membership function");
    } else {
      cursor_.expected(draft.value_token, "a point list, a number or a term class after ':='");
    }
    draft.term.set.name = draft.name;
    draft.term.set.label = draft.label;
    draft.term.set.where = at;
    end_statement();
    return draft;
  }

  static bool is_statement_keyword(const Token& token) {
    for (const char* k : {"TERM", "RANGE", "METHOD", "ACCU", "DEFAULT", "LOCK", "ENABLED", "END_FUZZIFY", "END_DEFUZZIFY"})
      if (is_keyword(token, k)) return true;
    return false;
  }

  // The source text from token `from` up to (not including) token `to`, on from's line.
  std::string source_between(const Token& from, const Token& to) const {
    const std::string& line = text_lines_[static_cast<size_t>(from.line - 1)];
    const size_t start = static_cast<size_t>(from.column - 1);
    const size_t end = to.line == from.line ? static_cast<size_t>(to.column - 1) : line.size();
    std::string text = line.substr(start, end > start ? end - start : 0);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.pop_back();
    return text;
  }

  BlockDraft& block_for(const Token& name, bool input) {
    const std::vector<Token>& declared = input ? input_names_ : output_names_;
    const bool found = std::any_of(declared.begin(), declared.end(), [&](const Token& t) { return t.text == name.text; });
    if (!found)
      cursor_.fail(name, std::string(input ? "FUZZIFY" : "DEFUZZIFY") + " '" + name.text + "': no such " +
                             (input ? "VAR_INPUT" : "VAR_OUTPUT") + " variable");
    BlockDraft& block = (input ? fuzzify_ : defuzzify_)[name.text];
    if (block.seen) cursor_.fail(name, std::string("a second ") + (input ? "FUZZIFY" : "DEFUZZIFY") + " block for '" + name.text + "'");
    block.seen = true;
    block.header = name;
    if (variables_built_) cursor_.fail(name, "a variable block after a RULEBLOCK; expected the variables first");
    return block;
  }

  bool boolean_value() {
    const Choice value = choice_value();
    if (value.text != "TRUE" && value.text != "FALSE") cursor_.expected(value.token, "TRUE or FALSE");
    end_statement();
    return value.text == "TRUE";
  }

  // LOCK : PREVIOUS | RANGE | PREVIOUS, RANGE (fuzzylite's FCL)
  void lock_value(BlockDraft& block) {
    cursor_.expect_symbol(":");
    for (;;) {
      const Choice flag = choice_value();
      if (flag.text == "PREVIOUS") block.no_change = true;
      else if (flag.text == "RANGE") block.lock_range = true;
      else cursor_.expected(flag.token, "PREVIOUS or RANGE");
      if (!cursor_.peek().is_symbol(",")) break;
      cursor_.next();
    }
    end_statement();
  }

  void fuzzify() {
    const Token name = cursor_.expect_word("an input variable name");
    BlockDraft& block = block_for(name, true);
    for (;;) {
      const Token token = cursor_.next();
      if (is_keyword(token, "END_FUZZIFY")) break;
      if (is_keyword(token, "TERM")) {
        block.terms.push_back(term(block, false));
      } else if (is_keyword(token, "RANGE")) {
        block.range = range_value(token);
      } else if (is_keyword(token, "ENABLED")) {
        cursor_.expect_symbol(":");
        block.enabled = boolean_value();
      } else if (is_keyword(token, "LOCK")) {
        lock_value(block);
      } else {
        cursor_.expected(token, "TERM, RANGE, LOCK, ENABLED or END_FUZZIFY");
      }
    }
  }

  void defuzzify() {
    const Token name = cursor_.expect_word("an output variable name");
    BlockDraft& block = block_for(name, false);
    for (;;) {
      const Token token = cursor_.next();
      if (is_keyword(token, "END_DEFUZZIFY")) break;
      if (is_keyword(token, "TERM")) {
        block.terms.push_back(term(block, true));
      } else if (is_keyword(token, "RANGE")) {
        block.range = range_value(token);
      } else if (is_keyword(token, "METHOD")) {
        cursor_.expect_symbol(":");
        block.method = choice_value();
        end_statement();
      } else if (is_keyword(token, "ACCU")) {
        cursor_.expect_symbol(":");
        block.accu = choice_value();
        end_statement();
      } else if (is_keyword(token, "DEFAULT")) {
        cursor_.expect_symbol(":=");
        if (!is_keyword(cursor_.peek(), "NC")) block.default_value = signed_number("DEFAULT");
        if (cursor_.peek().is_symbol("|")) cursor_.next();
        if (is_keyword(cursor_.peek(), "NC")) {  // no change: keep the previous value
          cursor_.next();
          block.no_change = true;
        }
        end_statement();
      } else if (is_keyword(token, "LOCK")) {
        lock_value(block);
      } else if (is_keyword(token, "ENABLED")) {
        cursor_.expect_symbol(":");
        block.enabled = boolean_value();
      } else {
        cursor_.expected(token, "TERM, RANGE, METHOD, DEFAULT, ACCU, LOCK, ENABLED or END_DEFUZZIFY");
      }
    }
  }

  std::optional<TNorm> tnorm_of(const Choice& choice) {
    static const std::pair<const char*, TNorm> kNames[] = {
        {"MIN", TNorm::kMinimum},          {"PROD", TNorm::kProduct},          {"BDIF", TNorm::kBoundedDifference},
        {"DPROD", TNorm::kDrasticProduct}, {"EPROD", TNorm::kEinsteinProduct}, {"HPROD", TNorm::kHamacherProduct},
        {"NMIN", TNorm::kNilpotentMinimum}};
    if (choice.text == "NONE") return std::nullopt;
    for (const auto& [name, op] : kNames)
      if (choice.text == name) return op;
    // fuzzylite's FclImporter takes a class name for a name FCL lacks.
    for (const auto& [name, op] : kNames)
      if (choice.text == upper(fuzzylite_tnorm(op))) return op;
    cursor_.expected(choice.token, "NONE, MIN, PROD, BDIF, DPROD, EPROD, HPROD or NMIN (or a fuzzylite T-norm class)");
  }

  std::optional<SNorm> snorm_of(const Choice& choice) {
    static const std::pair<const char*, SNorm> kNames[] = {
        {"MAX", SNorm::kMaximum},       {"ASUM", SNorm::kProbabilisticSum}, {"BSUM", SNorm::kBoundedSum},
        {"NSUM", SNorm::kNormalizedSum}, {"DSUM", SNorm::kDrasticSum},     {"ESUM", SNorm::kEinsteinSum},
        {"HSUM", SNorm::kHamacherSum},   {"NMAX", SNorm::kNilpotentMaximum}, {"SUM", SNorm::kUnboundedSum},
        {"USUM", SNorm::kUnboundedSum}};
    if (choice.text == "NONE") return std::nullopt;
    for (const auto& [name, op] : kNames)
      if (choice.text == name) return op;
    for (const auto& [name, op] : kNames)
      if (choice.text == upper(fuzzylite_snorm(op))) return op;
    cursor_.expected(choice.token, "NONE, MAX, ASUM, BSUM, NSUM, DSUM, ESUM, HSUM, NMAX, SUM or UnboundedSum (or a "
                                   "fuzzylite S-norm class)");
  }

  // Inputs and outputs from the blocks read so far; rules need them, so the first RULEBLOCK
  // builds them.
  void build_variables(const Token& at) {
    variables_built_ = true;
    NameScope names;
    for (const Token& name : input_names_) {
      const auto found = fuzzify_.find(name.text);
      if (found == fuzzify_.end()) cursor_.fail(name, "input '" + name.text + "' has no FUZZIFY block");
      BlockDraft& block = found->second;
      InputVariable input;
      names.take(name.text, input.name, input.label);
      input.where = cursor_.where(name);
      input.enabled = block.enabled;
      input.lock_range = block.lock_range;
      for (const TermDraft& t : block.terms) {
        if (t.term.kind == FuzzyliteTerm::Kind::kLinear)
          cursor_.fail(t.name_token, "term '" + t.name_token.text + "': a Linear term in a FUZZIFY block");
        input.terms.push_back(t.term.set);
      }
      if (input.terms.empty()) cursor_.fail(block.header, "input '" + name.text + "': expected at least one TERM");
      set_range(input.min, input.max, block, input.terms, "input '" + name.text + "'");
      spec_.inputs.push_back(input);
    }
    if (spec_.inputs.empty()) cursor_.fail(at, "expected at least one VAR_INPUT variable");
    for (const Token& name : output_names_) {
      const auto found = defuzzify_.find(name.text);
      if (found == defuzzify_.end()) cursor_.fail(name, "output '" + name.text + "' has no DEFUZZIFY block");
      spec_.outputs.push_back(build_output(name, found->second, names));
    }
    if (spec_.outputs.empty()) cursor_.fail(at, "expected at least one VAR_OUTPUT variable");
  }

  // Without RANGE, fuzzylite's variable spans (-inf, inf): flcgen's tools need a finite range,
  // so it spans the terms, which changes nothing for a variable that does not lock its range.
  void set_range(double& lo, double& hi, const BlockDraft& block, const std::vector<Term>& terms, const std::string& what) {
    if (block.range) {
      std::tie(lo, hi) = *block.range;
      return;
    }
    double low = HUGE_VAL, high = -HUGE_VAL;
    for (const Term& term : terms) {
      std::vector<double> points = term.breakpoints();
      if (points.empty()) points.assign(term.points.begin(), term.points.begin() + term.point_count());
      for (double p : points)
        if (std::isfinite(p)) {
          low = std::min(low, p);
          high = std::max(high, p);
        }
    }
    if (!(low < high)) cursor_.fail(block.header, what + ": no RANGE, and its terms span none; expected RANGE := (min .. max)");
    lo = low;
    hi = high;
  }

  OutputVariable build_output(const Token& name, BlockDraft& block, NameScope& names) {
    OutputVariable output;
    names.take(name.text, output.name, output.label);
    output.where = cursor_.where(name);
    output.enabled = block.enabled;
    output.lock_range = block.lock_range;
    output.lock_previous = block.no_change;
    output.default_value = block.default_value ? *block.default_value : std::nan("");
    const std::string what = "output '" + name.text + "'";
    if (!block.method) cursor_.fail(block.header, what + ": missing METHOD (COG, COA, MM, LM, RM, COGS or COGSS)");
    static const std::pair<const char*, Defuzzifier> kMethods[] = {
        {"COG", Defuzzifier::kCentroid},         {"COA", Defuzzifier::kBisector},
        {"MM", Defuzzifier::kMeanOfMaximum},     {"LM", Defuzzifier::kSmallestOfMaximum},
        {"RM", Defuzzifier::kLargestOfMaximum},  {"COGS", Defuzzifier::kWeightedAverage},
        {"COGSS", Defuzzifier::kWeightedSum}};
    bool found = false;
    for (const auto& [method, d] : kMethods)
      if (block.method->text == method) {
        output.defuzzifier = d;
        found = true;
      }
    if (!found) cursor_.expected(block.method->token, "METHOD COG, COA, MM, LM, RM, COGS or COGSS");
    const bool weighted = defuzzifier_is_weighted(output.defuzzifier);
    bool sets = false;
    for (const TermDraft& t : block.terms) sets = sets || t.term.kind == FuzzyliteTerm::Kind::kSet;
    output.kind = !weighted ? OutputKind::kMamdani : sets ? OutputKind::kTsukamoto : OutputKind::kSugeno;
    for (const TermDraft& t : block.terms) {
      OutputTerm term;
      term.name = t.name;
      term.label = t.label;
      term.where = cursor_.where(t.name_token);
      if (output.kind == OutputKind::kSugeno) {
        if (t.term.kind == FuzzyliteTerm::Kind::kConstant) {
          term.form = OutputTerm::Form::kConstant;
          term.value = t.term.constant;
        } else if (t.term.kind == FuzzyliteTerm::Kind::kLinear) {
          term.form = OutputTerm::Form::kLinear;
          const size_t n = spec_.inputs.size();
          const std::vector<double>& c = t.term.coefficients;
          if (c.size() != n && c.size() != n + 1)
            cursor_.fail(t.value_token, "term '" + t.name_token.text + "' of " + what + ": Linear takes " +
                                            std::to_string(n) + " coefficients and an optional constant, got " +
                                            std::to_string(c.size()));
          term.coefficients.assign(c.begin(), c.begin() + static_cast<long>(n));
          term.value = c.size() > n ? c[n] : 0.0;
        } else {
          term.form = OutputTerm::Form::kFunction;
          term.function.text = t.term.formula;
          term.function.where = t.term.formula_where;
        }
      } else {
        if (t.term.kind == FuzzyliteTerm::Kind::kLinear)
          cursor_.fail(t.value_token, "term '" + t.name_token.text + "' of " + what +
                                          ": a Linear term in an output with fuzzy sets; expected a set");
        term.form = OutputTerm::Form::kSet;
        term.set = t.term.set;
      }
      output.terms.push_back(term);
    }
    if (output.terms.empty()) cursor_.fail(block.header, what + ": expected at least one TERM");
    std::vector<Term> extent;
    for (const OutputTerm& term : output.terms) {
      if (term.form == OutputTerm::Form::kSet) extent.push_back(term.set);
      if (term.form == OutputTerm::Form::kConstant) {
        Term point;
        point.shape = Shape::kTriangle;
        point.points = {term.value, term.value, term.value, 0};
        extent.push_back(point);
      }
    }
    set_range(output.min, output.max, block, extent, what);
    if (block.accu) output.aggregation = snorm_of(*block.accu);
    if (output.kind != OutputKind::kMamdani && output.aggregation == SNorm::kUnboundedSum) output.aggregation.reset();
    return output;
  }

  void rule_block(const Token& header) {
    if (!variables_built_) build_variables(header);
    RuleBlock block;
    block.where = cursor_.where(header);
    if (cursor_.peek().kind == Token::Kind::kWord && !is_rule_block_keyword(cursor_.peek())) block.name = cursor_.next().text;
    const int index = static_cast<int>(spec_.blocks.size());
    std::optional<TNorm> conjunction, implication;
    std::optional<SNorm> disjunction;
    std::vector<Rule> rules;
    for (;;) {
      const Token token = cursor_.next();
      if (is_keyword(token, "END_RULEBLOCK")) break;
      const std::string key = upper(token.text);
      if (key == "AND" || key == "OR" || key == "ACT" || key == "ACCU") {
        cursor_.expect_symbol(":");
        const Choice value = choice_value();
        end_statement();
        if (key == "AND") conjunction = tnorm_of(value);
        if (key == "OR") disjunction = snorm_of(value);
        if (key == "ACT") implication = tnorm_of(value);
        if (key == "ACCU") {  // IEC 61131-7 puts the accumulation in the rule block: every Mamdani output takes it
          const std::optional<SNorm> accu = snorm_of(value);
          for (OutputVariable& output : spec_.outputs)
            if (output.kind == OutputKind::kMamdani && !defuzzify_[output_names_[&output - spec_.outputs.data()].text].accu)
              output.aggregation = accu;
        }
      } else if (is_keyword(token, "ENABLED")) {
        cursor_.expect_symbol(":");
        block.enabled = boolean_value();
      } else if (is_keyword(token, "RULE")) {
        rules.push_back(rule(index));
      } else {
        cursor_.expected(token, "AND, OR, ACT, ACCU, ENABLED, RULE or END_RULEBLOCK");
      }
    }
    for (const Rule& rule : rules) {
      for (const Antecedent::Step& step : rule.antecedent.steps) {
        if (step.kind == Antecedent::Step::Kind::kAnd && !conjunction)
          cursor_.fail(block_token(rule), "rule uses AND but its RULEBLOCK has no AND operator; expected AND : MIN (or another T-norm)");
        if (step.kind == Antecedent::Step::Kind::kOr && !disjunction)
          cursor_.fail(block_token(rule), "rule uses OR but its RULEBLOCK has no OR operator; expected OR : MAX (or another S-norm)");
      }
      for (const Conclusion& c : rule.conclusions)
        if (spec_.outputs[static_cast<size_t>(c.output)].kind == OutputKind::kMamdani && !implication)
          cursor_.fail(block_token(rule), "rule concludes on the Mamdani output '" +
                                              spec_.outputs[static_cast<size_t>(c.output)].name +
                                              "' but its RULEBLOCK has no ACT operator; expected ACT : MIN (or PROD)");
    }
    if (conjunction) block.conjunction = *conjunction;
    if (disjunction) block.disjunction = *disjunction;
    if (implication) block.implication = *implication;
    for (const OutputVariable& output : spec_.outputs)
      if (output.kind == OutputKind::kMamdani && !output.aggregation)
        cursor_.fail(header, "output '" + output.name + "' is a Mamdani output without ACCU; expected ACCU : MAX (or "
                                                        "another S-norm) in its DEFUZZIFY block");
    spec_.blocks.push_back(block);
    spec_.rules.insert(spec_.rules.end(), rules.begin(), rules.end());
  }

  Token block_token(const Rule& rule) const {
    Token t;
    t.line = rule.where.line;
    t.column = rule.where.column;
    return t;
  }

  static bool is_rule_block_keyword(const Token& token) {
    for (const char* k : {"AND", "OR", "ACT", "ACCU", "ENABLED", "RULE", "END_RULEBLOCK"})
      if (is_keyword(token, k)) return true;
    return false;
  }

  // RULE 1 : IF a IS x AND b IS NOT y THEN z IS w [WITH 0.5];  the rule text (to ';' on its line)
  // in fuzzylite's syntax, keywords in any case.
  Rule rule(int block) {
    if (cursor_.peek().kind == Token::Kind::kNumber || cursor_.peek().kind == Token::Kind::kWord) cursor_.next();
    cursor_.expect_symbol(":");
    const Token first = cursor_.peek();
    while (!cursor_.peek().is_symbol(";") && !cursor_.at_end() && !is_keyword(cursor_.peek(), "RULE") &&
           !is_keyword(cursor_.peek(), "END_RULEBLOCK"))
      cursor_.next();
    std::string text = source_between(first, cursor_.peek());
    end_statement();
    // Keywords to the case fuzzylite's rule syntax has; names stay as written.
    std::string lowered = text;
    size_t i = 0;
    while (i < lowered.size()) {
      if (!std::isalpha(static_cast<unsigned char>(lowered[i])) && lowered[i] != '_') {
        ++i;
        continue;
      }
      const size_t start = i;
      while (i < lowered.size() && (std::isalnum(static_cast<unsigned char>(lowered[i])) || lowered[i] == '_')) ++i;
      std::string word = lowered.substr(start, i - start);
      std::string lower_word = word;
      for (char& c : lower_word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      for (const char* k : {"if", "is", "then", "and", "or", "with", "not", "very", "somewhat", "seldom", "extremely", "any"})
        if (lower_word == k && word != lower_word && !is_name(word)) lowered.replace(start, word.size(), lower_word);
    }
    Rule rule = parse_rule_text(lowered, spec_, cursor_.where(first));
    rule.block = block;
    rule.where = cursor_.where(first);
    return rule;
  }

  // A word that names a variable or a term, which must keep its case.
  bool is_name(const std::string& word) const {
    for (const InputVariable& input : spec_.inputs) {
      if (input.name == word || input.label == word) return true;
      for (const Term& term : input.terms)
        if (term.name == word || term.label == word) return true;
    }
    for (const OutputVariable& output : spec_.outputs) {
      if (output.name == word || output.label == word) return true;
      for (const OutputTerm& term : output.terms)
        if (term.name == word || term.label == word) return true;
    }
    return false;
  }

  std::vector<std::string> text_lines_;
  TokenCursor cursor_;
  Spec spec_;
  std::vector<std::string> declared_;
  std::vector<Token> input_names_, output_names_;
  std::map<std::string, BlockDraft> fuzzify_, defuzzify_;
  bool variables_built_ = false;
};

}  // namespace

Spec read_fcl(const std::string& text, const std::string& path) { return FclReader(text, path).read(); }

}  // namespace flcgen::interop::detail
