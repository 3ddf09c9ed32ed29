// IEC 61131-7 FCL (Fuzzy Control Language), with fuzzylite's extensions: a term may be written as
// a fuzzylite class ("TERM z := Gaussian 0 0.3;"), RANGE may stand in FUZZIFY, ACCU in DEFUZZIFY.
// Keywords are case-insensitive (IEC 61131-3); names are case-sensitive. The mapping onto
// flcgen's model is in docs/interop.md.
#include <algorithm>
#include <cctype>
#include <map>
#include <optional>

#include "interop/interop_detail.hpp"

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

struct Point {
  double x, m;
};

// A term as written: its points, a singleton, or a fuzzylite class.
struct TermDraft {
  Token name_token, value_token;
  enum class Kind { kPoints, kSingleton, kClass } kind = Kind::kPoints;
  std::vector<Point> points;
  double singleton = 0.0;
  FuzzyliteTerm fuzzylite;
};

struct BlockDraft {
  Token header;
  std::vector<TermDraft> terms;
  std::optional<std::pair<double, double>> range;
  std::optional<Choice> method, accu;
  std::optional<double> default_value;
};

class FclReader {
 public:
  FclReader(const std::string& text, const std::string& path)
      : cursor_(tokenize(text, path, {"#", true, true, false, false}), path) {}

  Spec read() {
    const Token start = cursor_.peek();
    if (!is_keyword(start, "FUNCTION_BLOCK")) cursor_.expected(start, "FUNCTION_BLOCK");
    cursor_.next();
    spec_.source_path = cursor_.path();
    spec_.name = sanitized_name(file_stem(cursor_.path()));
    if (cursor_.peek().kind == Token::Kind::kWord && !is_block_keyword(cursor_.peek()))
      spec_.name = checked_name(cursor_, cursor_.next(), "function block name");
    for (;;) {
      const Token token = cursor_.peek();
      if (is_keyword(token, "END_FUNCTION_BLOCK")) break;
      cursor_.next();
      if (is_keyword(token, "VAR_INPUT")) variables(true);
      else if (is_keyword(token, "VAR_OUTPUT")) variables(false);
      else if (is_keyword(token, "FUZZIFY")) fuzzify(token);
      else if (is_keyword(token, "DEFUZZIFY")) defuzzify(token);
      else if (is_keyword(token, "RULEBLOCK")) rule_block_header(token);
      else if (token.kind == Token::Kind::kEnd) cursor_.expected(token, "END_FUNCTION_BLOCK");
      else cursor_.expected(token, "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK");
    }
    cursor_.next();
    if (!cursor_.at_end()) cursor_.expected(cursor_.peek(), "the end of the file after END_FUNCTION_BLOCK");
    build();
    return spec_;
  }

 private:
  static bool is_block_keyword(const Token& token) {
    for (const char* k : {"VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK", "END_FUNCTION_BLOCK"})
      if (is_keyword(token, k)) return true;
    return false;
  }

  void expect_keyword(const char* keyword) {
    if (!is_keyword(cursor_.peek(), keyword)) cursor_.expected(cursor_.peek(), keyword);
    cursor_.next();
  }

  Choice choice_value() {
    const Token& token = cursor_.peek();
    if (token.kind != Token::Kind::kWord) cursor_.expected(token, "a name");
    cursor_.next();
    return {token, upper(token.text)};
  }

  // VAR_INPUT  name : REAL; ...  END_VAR
  void variables(bool input) {
    while (!is_keyword(cursor_.peek(), "END_VAR")) {
      const Token name = cursor_.expect_word("a variable name or END_VAR");
      cursor_.expect_symbol(":");
      const Token type = cursor_.expect_word("a type (REAL)");
      if (upper(type.text) != "REAL" && upper(type.text) != "LREAL")
        cursor_.fail(type, "variable '" + name.text + "': type " + type.text + " is not supported; expected REAL");
      cursor_.expect_symbol(";");
      const std::string checked = checked_name(cursor_, name, input ? "input name" : "output name");
      for (const auto& [earlier, token] : declared_)
        if (earlier == checked) cursor_.fail(name, "variable '" + checked + "' is declared twice");
      declared_.push_back({checked, name});
      if (input) {
        inputs_.push_back({checked, name});
      } else {
        if (output_) cursor_.fail(name, "a second output variable '" + checked + "'; flcgen controllers have exactly one output");
        output_ = std::make_pair(checked, name);
      }
    }
    cursor_.next();
  }

  // ( lo .. hi )
  std::pair<double, double> range_value(const Token& key) {
    cursor_.expect_symbol(":=");
    cursor_.expect_symbol("(");
    const double lo = cursor_.expect_number("RANGE");
    cursor_.expect_symbol("..");
    const double hi = cursor_.expect_number("RANGE");
    cursor_.expect_symbol(")");
    cursor_.expect_symbol(";");
    if (!(lo < hi)) cursor_.fail(key, "RANGE: expected (min .. max) with min < max, got (" + number_text(lo) + " .. " + number_text(hi) + ")");
    return {lo, hi};
  }

  TermDraft term(bool output) {
    TermDraft draft;
    draft.name_token = cursor_.expect_word("a term name");
    const std::string name = checked_name(cursor_, draft.name_token, "term name");
    cursor_.expect_symbol(":=");
    draft.value_token = cursor_.peek();
    if (draft.value_token.kind == Token::Kind::kNumber) {
      if (!output)
        cursor_.fail(draft.value_token, "term '" + name + "': a singleton belongs to a DEFUZZIFY block; expected a point list such as (0, 0) (1, 1)");
      draft.kind = TermDraft::Kind::kSingleton;
      draft.singleton = cursor_.next().number;
    } else if (draft.value_token.is_symbol("(")) {
      draft.kind = TermDraft::Kind::kPoints;
      while (cursor_.peek().is_symbol("(")) {
        cursor_.next();
        const Token x_token = cursor_.peek();
        if (x_token.kind == Token::Kind::kWord)
          cursor_.fail(x_token, "term '" + name + "': a point given by a variable ('" + x_token.text + "') is not supported; expected a number");
        const double x = cursor_.expect_number("term '" + name + "'");
        cursor_.expect_symbol(",");
        const Token m_token = cursor_.peek();
        const double m = cursor_.expect_number("term '" + name + "'");
        if (m < 0.0 || m > 1.0) cursor_.fail(m_token, "term '" + name + "': membership degree " + m_token.text + " is outside [0, 1]");
        cursor_.expect_symbol(")");
        if (!draft.points.empty() && x < draft.points.back().x)
          cursor_.fail(x_token, "term '" + name + "': point x = " + x_token.text + " comes after x = " +
                                    number_text(draft.points.back().x) + "; expected non-decreasing x");
        draft.points.push_back({x, m});
      }
    } else if (draft.value_token.kind == Token::Kind::kWord) {
      draft.kind = TermDraft::Kind::kClass;
      const Token class_token = cursor_.next();
      std::vector<double> parameters;
      std::vector<Token> tokens;
      while (!cursor_.peek().is_symbol(";") && !cursor_.peek().at_line_end()) {
        tokens.push_back(cursor_.peek());
        parameters.push_back(cursor_.expect_number("term '" + name + "'"));
      }
      draft.fuzzylite = fuzzylite_term(cursor_, class_token, name, parameters, tokens);
      draft.fuzzylite.term.where = cursor_.where(draft.name_token);
      if (!output && draft.fuzzylite.kind != FuzzyliteTerm::Kind::kShape)
        cursor_.fail(class_token, "term '" + name + "': " + class_token.text + " is an output term; expected a membership function");
    } else {
      cursor_.expected(draft.value_token, "a point list, a number or a term class after ':='");
    }
    cursor_.expect_symbol(";");
    return draft;
  }

  const Token& variable_name(const Token& block, bool input) {
    const Token& name = cursor_.expect_word(input ? "an input variable name" : "an output variable name");
    bool found = false;
    if (input) {
      for (const auto& [declared, token] : inputs_) found = found || declared == name.text;
    } else {
      found = output_ && output_->first == name.text;
    }
    if (!found)
      cursor_.fail(name, std::string(input ? "FUZZIFY" : "DEFUZZIFY") + " '" + name.text + "': no such " +
                             (input ? "VAR_INPUT" : "VAR_OUTPUT") + " variable");
    (void)block;
    return name;
  }

  void fuzzify(const Token& header) {
    const Token name = variable_name(header, true);
    if (fuzzify_.count(name.text)) cursor_.fail(name, "a second FUZZIFY block for '" + name.text + "'");
    BlockDraft& block = fuzzify_[name.text];
    block.header = name;
    for (;;) {
      const Token token = cursor_.next();
      if (is_keyword(token, "END_FUZZIFY")) break;
      if (is_keyword(token, "TERM")) block.terms.push_back(term(false));
      else if (is_keyword(token, "RANGE")) block.range = range_value(token);
      else cursor_.expected(token, "TERM, RANGE or END_FUZZIFY");
    }
  }

  void defuzzify(const Token& header) {
    const Token name = variable_name(header, false);
    if (defuzzify_) cursor_.fail(name, "a second DEFUZZIFY block");
    defuzzify_.emplace();
    BlockDraft& block = *defuzzify_;
    block.header = name;
    for (;;) {
      const Token token = cursor_.next();
      if (is_keyword(token, "END_DEFUZZIFY")) break;
      if (is_keyword(token, "TERM")) {
        block.terms.push_back(term(true));
      } else if (is_keyword(token, "RANGE")) {
        block.range = range_value(token);
      } else if (is_keyword(token, "METHOD")) {
        cursor_.expect_symbol(":");
        block.method = choice_value();
        cursor_.expect_symbol(";");
      } else if (is_keyword(token, "ACCU")) {
        cursor_.expect_symbol(":");
        accu_ = choice_value();
        cursor_.expect_symbol(";");
      } else if (is_keyword(token, "DEFAULT")) {
        cursor_.expect_symbol(":=");
        const Token value = cursor_.peek();
        if (is_keyword(value, "NC"))
          cursor_.fail(value, "DEFAULT := NC (keep the last output when no rule fires) is not supported; expected a number");
        block.default_value = cursor_.expect_number("DEFAULT");
        cursor_.expect_symbol(";");
      } else {
        cursor_.expected(token, "TERM, RANGE, METHOD, DEFAULT, ACCU or END_DEFUZZIFY");
      }
    }
  }

  // The rules need the variables' terms: the block is read once the blocks before it are built.
  void rule_block_header(const Token& header) {
    if (rule_block_seen_) cursor_.fail(header, "a second RULEBLOCK; flcgen controllers have one rule block");
    rule_block_seen_ = true;
    build_variables(header);
    if (cursor_.peek().kind == Token::Kind::kWord && !is_keyword(cursor_.peek(), "AND") &&
        !is_keyword(cursor_.peek(), "OR") && !is_keyword(cursor_.peek(), "ACT") && !is_keyword(cursor_.peek(), "ACCU") &&
        !is_keyword(cursor_.peek(), "RULE") && !is_keyword(cursor_.peek(), "END_RULEBLOCK"))
      cursor_.next();  // the block's name
    for (;;) {
      const Token token = cursor_.next();
      if (is_keyword(token, "END_RULEBLOCK")) break;
      if (is_keyword(token, "AND") || is_keyword(token, "OR") || is_keyword(token, "ACT") || is_keyword(token, "ACCU")) {
        cursor_.expect_symbol(":");
        const Choice value = choice_value();
        cursor_.expect_symbol(";");
        const std::string key = upper(token.text);
        (key == "AND" ? and_ : key == "OR" ? or_ : key == "ACT" ? act_ : accu_) = value;
      } else if (is_keyword(token, "RULE")) {
        rule();
      } else {
        cursor_.expected(token, "AND, OR, ACT, ACCU, RULE or END_RULEBLOCK");
      }
    }
  }

  // RULE 1 : IF a IS x AND b IS y THEN z IS w [WITH 1];
  void rule() {
    if (cursor_.peek().kind == Token::Kind::kNumber) cursor_.next();
    cursor_.expect_symbol(":");
    Rule rule;
    const Token first = cursor_.peek();
    rule.where = cursor_.where(first);
    rule.antecedent.assign(spec_.inputs.size(), Rule::kAnyTerm);
    expect_keyword("IF");
    std::optional<Choice> connective;
    for (;;) {
      const Token variable = cursor_.peek();
      if (variable.is_symbol("(")) cursor_.fail(variable, "parentheses in rules are not supported; expected 'input IS term'");
      if (variable.kind != Token::Kind::kWord) cursor_.expected(variable, "an input variable");
      cursor_.next();
      const int input = rule_input(cursor_, spec_, variable);
      expect_keyword("IS");
      const Token term = cursor_.peek();
      if (is_keyword(term, "NOT"))
        cursor_.fail(term, "negation (NOT) is not supported; expected a term of input '" + variable.text + "'");
      for (const char* hedge : {"very", "somewhat", "extremely", "seldom", "any"})
        if (term.kind == Token::Kind::kWord && term.text == hedge)
          cursor_.fail(term, "hedge '" + term.text + "' is not supported; expected a term of input '" + variable.text + "'");
      if (term.kind != Token::Kind::kWord) cursor_.expected(term, "a term of input '" + variable.text + "'");
      cursor_.next();
      add_antecedent(cursor_, spec_, rule, input, variable, term);
      const Token join = cursor_.peek();
      if (is_keyword(join, "THEN")) {
        cursor_.next();
        break;
      }
      if (!is_keyword(join, "AND") && !is_keyword(join, "OR")) cursor_.expected(join, "AND, OR or THEN");
      if (connective && connective->text != upper(join.text))
        cursor_.fail(join, "rule mixes AND and OR; flcgen rules join their tests with one connective");
      connective = Choice{join, upper(join.text)};
      cursor_.next();
    }
    rule.connective = connective && connective->text == "OR" ? Connective::kOr : Connective::kAnd;
    if (connective) (rule.connective == Connective::kOr ? uses_or_ : uses_and_) = connective;
    const Token output = cursor_.peek();
    if (output.kind != Token::Kind::kWord || output.text != spec_.output.name)
      cursor_.expected(output, "the output variable '" + spec_.output.name + "'");
    cursor_.next();
    expect_keyword("IS");
    const Token term = cursor_.peek();
    if (term.kind != Token::Kind::kWord) cursor_.expected(term, "a term of output '" + output.text + "'");
    cursor_.next();
    rule.consequent = spec_.output.term_index(term.text);
    if (rule.consequent < 0) {
      std::string names;
      for (const OutputTerm& t : spec_.output.terms) names += (names.empty() ? "" : ", ") + t.name;
      cursor_.fail(term, "unknown term '" + term.text + "' of output '" + output.text + "'; expected one of " + names);
    }
    if (is_keyword(cursor_.peek(), "WITH")) {
      cursor_.next();
      const Token weight = cursor_.peek();
      if (cursor_.expect_number("rule weight") != 1.0)
        cursor_.fail(weight, "rule weight " + weight.text + " is not supported; expected 1 (or no WITH)");
    }
    if (cursor_.peek().is_symbol(","))
      cursor_.fail(cursor_.peek(), "a rule with more than one consequent is not supported; expected ';'");
    cursor_.expect_symbol(";");
    spec_.rules.push_back(rule);
  }

  // A point list that is one of flcgen's breakpoint shapes. Outside its first and last points a
  // point-list term keeps the first and last degrees (IEC 61131-7), as a shoulder does.
  Term shape_of_points(const TermDraft& draft) {
    std::vector<Point> p;
    for (const Point& point : draft.points)
      if (p.empty() || point.x != p.back().x || point.m != p.back().m) p.push_back(point);
    while (p.size() >= 2 && p[0].m == p[1].m) p.erase(p.begin());
    while (p.size() >= 2 && p[p.size() - 1].m == p[p.size() - 2].m) p.pop_back();
    for (size_t k = 1; k + 1 < p.size();)
      if (p[k - 1].m == p[k].m && p[k].m == p[k + 1].m) p.erase(p.begin() + static_cast<long>(k));
      else ++k;
    std::string pattern;
    for (const Point& point : p) pattern += point.m == 0.0 ? '0' : point.m == 1.0 ? '1' : 'x';
    Term term;
    term.name = draft.name_token.text;
    term.where = cursor_.where(draft.name_token);
    if (pattern == "10") {
      term.shape = Shape::kLeftShoulder;
      term.points = {p[0].x, p[1].x, 0, 0};
    } else if (pattern == "01") {
      term.shape = Shape::kRightShoulder;
      term.points = {p[0].x, p[1].x, 0, 0};
    } else if (pattern == "010") {
      term.shape = Shape::kTriangle;
      term.points = {p[0].x, p[1].x, p[2].x, 0};
    } else if (pattern == "0110") {
      term.shape = Shape::kTrapezoid;
      term.points = {p[0].x, p[1].x, p[2].x, p[3].x};
    } else {
      std::string points;
      for (const Point& point : draft.points) points += (points.empty() ? "" : " ") + std::string("(") + number_text(point.x) + ", " + number_text(point.m) + ")";
      cursor_.fail(draft.value_token, "term '" + term.name + "': the points " + points +
                                          " are not a triangle, trapezoid or shoulder; expected degrees 0 1 0, "
                                          "0 1 1 0, 1 0 or 0 1");
    }
    return term;
  }

  Term membership_term(const TermDraft& draft) {
    if (draft.kind == TermDraft::Kind::kPoints) return shape_of_points(draft);
    return draft.fuzzylite.term;
  }

  void build_variables(const Token& at) {
    if (inputs_.empty()) cursor_.fail(at, "expected VAR_INPUT with at least one input before the rules");
    if (!output_) cursor_.fail(at, "expected VAR_OUTPUT with the output before the rules");
    for (const auto& [name, token] : inputs_) {
      if (!fuzzify_.count(name)) cursor_.fail(token, "input '" + name + "' has no FUZZIFY block before the RULEBLOCK");
      const BlockDraft& block = fuzzify_.at(name);
      InputVariable input;
      input.name = name;
      input.where = cursor_.where(token);
      for (const TermDraft& draft : block.terms) {
        for (const Term& earlier : input.terms)
          if (earlier.name == draft.name_token.text)
            cursor_.fail(draft.name_token, "duplicate term name '" + earlier.name + "' in input '" + name + "'");
        input.terms.push_back(membership_term(draft));
      }
      if (input.terms.empty()) cursor_.fail(block.header, "FUZZIFY '" + name + "': expected at least one TERM");
      if (block.range) {
        std::tie(input.min, input.max) = *block.range;
      } else {
        // Point-list terms are constant beyond their outer points, so clamping to the span of all
        // points changes nothing: that span is the range.
        bool spanned = false;
        for (const TermDraft& draft : block.terms) {
          if (draft.kind != TermDraft::Kind::kPoints)
            cursor_.fail(block.header, "FUZZIFY '" + name + "': missing RANGE := (min .. max); expected one for a term that is not a point list");
          for (const Point& point : draft.points) {
            input.min = spanned ? std::min(input.min, point.x) : point.x;
            input.max = spanned ? std::max(input.max, point.x) : point.x;
            spanned = true;
          }
        }
        if (!(input.min < input.max)) cursor_.fail(block.header, "FUZZIFY '" + name + "': missing RANGE := (min .. max)");
      }
      spec_.inputs.push_back(input);
    }

    if (!defuzzify_) cursor_.fail(output_->second, "output '" + output_->first + "' has no DEFUZZIFY block before the RULEBLOCK");
    const BlockDraft& block = *defuzzify_;
    OutputVariable& output = spec_.output;
    output.name = output_->first;
    output.where = cursor_.where(output_->second);
    bool sets = false, linear = false, singletons = false;
    for (const TermDraft& draft : block.terms) {
      const bool is_set = draft.kind == TermDraft::Kind::kPoints ||
                          (draft.kind == TermDraft::Kind::kClass && draft.fuzzylite.kind == FuzzyliteTerm::Kind::kShape);
      sets = sets || is_set;
      linear = linear || (draft.kind == TermDraft::Kind::kClass && draft.fuzzylite.kind == FuzzyliteTerm::Kind::kLinear);
      singletons = singletons || (!is_set && !linear);
    }
    if (sets && (linear || singletons))
      cursor_.fail(block.header, "DEFUZZIFY '" + output.name + "' mixes fuzzy sets and singletons; expected one kind of term");
    if (block.terms.empty()) cursor_.fail(block.header, "DEFUZZIFY '" + output.name + "': expected at least one TERM");
    output.kind = sets ? OutputKind::kMamdani : linear ? OutputKind::kLinear : OutputKind::kConstant;
    const size_t n = spec_.inputs.size();
    for (const TermDraft& draft : block.terms) {
      OutputTerm term;
      term.name = draft.name_token.text;
      term.where = cursor_.where(draft.name_token);
      for (const OutputTerm& earlier : output.terms)
        if (earlier.name == term.name) cursor_.fail(draft.name_token, "duplicate term name '" + term.name + "' in output '" + output.name + "'");
      if (output.kind == OutputKind::kMamdani) {
        term.set = membership_term(draft);
      } else if (draft.kind == TermDraft::Kind::kSingleton || draft.fuzzylite.kind == FuzzyliteTerm::Kind::kConstant) {
        term.value = draft.kind == TermDraft::Kind::kSingleton ? draft.singleton : draft.fuzzylite.values[0];
        if (linear) term.coefficients.assign(n, 0.0);
      } else {
        const std::vector<double>& c = draft.fuzzylite.values;
        if (c.size() != n && c.size() != n + 1)
          cursor_.fail(draft.value_token, "term '" + term.name + "': Linear takes " + std::to_string(n + 1) +
                                              " coefficients (one per input, then the constant), got " + std::to_string(c.size()));
        term.coefficients.assign(c.begin(), c.begin() + static_cast<long>(n));
        term.value = c.size() > n ? c[n] : 0.0;
      }
      output.terms.push_back(term);
    }
    if (!block.default_value)
      cursor_.fail(block.header, "DEFUZZIFY '" + output.name + "': missing DEFAULT := value; expected the output for when no rule fires");
    output.default_value = *block.default_value;
    if (block.range) {
      std::tie(output.min, output.max) = *block.range;
    } else if (output.kind == OutputKind::kConstant) {
      output.min = output.max = output.default_value;
      for (const OutputTerm& term : output.terms) {
        output.min = std::min(output.min, term.value);
        output.max = std::max(output.max, term.value);
      }
      if (!(output.min < output.max)) cursor_.fail(block.header, "DEFUZZIFY '" + output.name + "': missing RANGE := (min .. max)");
    } else {
      cursor_.fail(block.header, "DEFUZZIFY '" + output.name + "': missing RANGE := (min .. max)");
    }
    if (!block.method) cursor_.fail(block.header, "DEFUZZIFY '" + output.name + "': missing METHOD; expected e.g. METHOD : COG;");
    method_ = block.method;
  }

  void build() {
    if (!rule_block_seen_) cursor_.fail(cursor_.peek(), "expected a RULEBLOCK with the rules");
    if (spec_.rules.empty()) cursor_.fail(cursor_.peek(), "the RULEBLOCK has no rules; expected at least one");
    Inference& inference = spec_.inference;
    const bool mamdani = spec_.is_mamdani();
    if (and_ && and_->text == "MIN") inference.and_operator = AndOperator::kMin;
    else if (and_ && and_->text == "PROD") inference.and_operator = AndOperator::kProduct;
    else if (and_) cursor_.fail(and_->token, "AND : " + and_->token.text + " is not supported; expected MIN or PROD");
    else if (uses_and_) cursor_.fail(uses_and_->token, "rule uses AND but the RULEBLOCK sets no AND operator; expected AND : MIN; or AND : PROD;");
    if (or_ && or_->text == "MAX") inference.or_operator = OrOperator::kMax;
    else if (or_ && or_->text == "ASUM") inference.or_operator = OrOperator::kProbabilistic;
    else if (or_) cursor_.fail(or_->token, "OR : " + or_->token.text + " is not supported; expected MAX or ASUM");
    else if (uses_or_) cursor_.fail(uses_or_->token, "rule uses OR but the RULEBLOCK sets no OR operator; expected OR : MAX; or OR : ASUM;");

    const Choice& method = *method_;
    if (mamdani) {
      static const std::pair<const char*, Defuzzifier> kMethods[] = {
          {"COG", Defuzzifier::kCentroid}, {"COA", Defuzzifier::kBisector}, {"MM", Defuzzifier::kMeanOfMaximum},
          {"LM", Defuzzifier::kSmallestOfMaximum}, {"RM", Defuzzifier::kLargestOfMaximum}};
      bool found = false;
      for (const auto& [name, defuzzifier] : kMethods)
        if (method.text == name) {
          inference.defuzzifier = defuzzifier;
          found = true;
        }
      if (!found) cursor_.fail(method.token, "METHOD : " + method.token.text + " does not suit fuzzy-set output terms; expected COG, COA, MM, LM or RM");
      // fuzzylite's defuzzifiers sample 100 cell midpoints; FCL has no place to say otherwise.
      inference.resolution = 100;
      inference.sampling = Inference::Sampling::kMidpoint;
      if (!act_) cursor_.fail(cursor_.peek(), "the RULEBLOCK sets no ACT (implication); expected ACT : MIN; or ACT : PROD;");
      if (act_->text == "MIN") inference.implication = Implication::kMin;
      else if (act_->text == "PROD") inference.implication = Implication::kProduct;
      else cursor_.fail(act_->token, "ACT : " + act_->token.text + " is not supported; expected MIN or PROD");
      if (!accu_) cursor_.fail(cursor_.peek(), "no ACCU (aggregation) for the Mamdani output; expected ACCU : MAX;");
      if (accu_->text == "MAX") inference.aggregation = Aggregation::kMax;
      else if (accu_->token.text == "UnboundedSum") inference.aggregation = Aggregation::kSum;
      else cursor_.fail(accu_->token, "ACCU : " + accu_->token.text + " is not supported (BSUM bounds and NSUM normalises the sum); expected MAX or UnboundedSum");
    } else {
      if (method.text == "COGS") inference.defuzzifier = Defuzzifier::kWeightedAverage;
      else if (method.text == "COGSS") inference.defuzzifier = Defuzzifier::kWeightedSum;
      else cursor_.fail(method.token, "METHOD : " + method.token.text + " does not suit singleton output terms; expected COGS or COGSS");
      if (accu_ && accu_->token.text != "UnboundedSum" && accu_->text != "NONE") {
        if (accu_->text != "MAX")
          cursor_.fail(accu_->token, "ACCU : " + accu_->token.text + " is not supported for singletons; expected MAX or none");
        if (!consequents_unique(spec_))
          cursor_.fail(accu_->token, "ACCU : MAX merges the rules of one output term by max, and flcgen sums every "
                                     "rule's weight; expected no ACCU");
      }
    }
  }

  TokenCursor cursor_;
  Spec spec_;
  std::vector<std::pair<std::string, Token>> inputs_, declared_;
  std::optional<std::pair<std::string, Token>> output_;
  std::map<std::string, BlockDraft> fuzzify_;
  std::optional<BlockDraft> defuzzify_;
  bool rule_block_seen_ = false;
  std::optional<Choice> and_, or_, act_, accu_, method_, uses_and_, uses_or_;
};

}  // namespace

Spec read_fcl(const std::string& text, const std::string& path) { return FclReader(text, path).read(); }

}  // namespace flcgen::interop::detail
