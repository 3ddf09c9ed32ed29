// fuzzylite's FLL: `Engine:`, `InputVariable:`, `OutputVariable:` and `RuleBlock:` sections of
// `key: value` lines. The mapping onto flcgen's model is in docs/interop.md.
#include <optional>
#include <sstream>

#include "interop/interop_detail.hpp"

namespace flcgen::interop::detail {
namespace {

constexpr const char* kHedges[] = {"not", "any", "very", "somewhat", "extremely", "seldom"};

bool is_hedge(const std::string& word) {
  for (const char* hedge : kHedges)
    if (word == hedge) return true;
  return false;
}

// Descriptions are free text, which the tokenizer would not take: they are cut out first.
std::string without_descriptions(const std::string& text, std::string* engine_description) {
  std::istringstream in(text);
  std::string out, line;
  bool engine_section = false;
  while (std::getline(in, line)) {
    const size_t start = line.find_first_not_of(" \t");
    const std::string body = start == std::string::npos ? "" : line.substr(start);
    if (body.rfind("Engine:", 0) == 0) engine_section = true;
    if (body.rfind("InputVariable:", 0) == 0 || body.rfind("OutputVariable:", 0) == 0 ||
        body.rfind("RuleBlock:", 0) == 0)
      engine_section = false;
    if (body.rfind("description:", 0) == 0) {
      if (engine_section) {
        std::string description = body.substr(12);
        const size_t first = description.find_first_not_of(" \t");
        description = first == std::string::npos ? "" : description.substr(first);
        while (!description.empty() && (description.back() == ' ' || description.back() == '\r')) description.pop_back();
        *engine_description = description;
      }
      out += "\n";
      continue;
    }
    out += line + "\n";
  }
  return out;
}

struct Choice {
  Token token;
  std::string text;
};

class FllReader {
 public:
  FllReader(const std::string& text, const std::string& path)
      : cursor_(tokenize(without_descriptions(text, &description_), path, {"#", false, false, false, true}), path) {}

  Spec read() {
    spec_.source_path = cursor_.path();
    spec_.name = sanitized_name(file_stem(cursor_.path()));
    spec_.description = description_;
    cursor_.skip_newlines();
    while (!cursor_.at_end()) {
      const Token section = cursor_.expect_word("a section (Engine:, InputVariable:, OutputVariable:, RuleBlock:)");
      cursor_.expect_symbol(":");
      if (section.text == "Engine") {
        // The engine's name names nothing a rule refers to: free text, made a flcgen name.
        std::string name;
        while (!cursor_.peek().at_line_end()) name += cursor_.next().text;
        if (!name.empty()) spec_.name = sanitized_name(name);
        cursor_.expect_line_end();
        engine_properties();
      } else if (section.text == "InputVariable") {
        input_variable(section);
      } else if (section.text == "OutputVariable") {
        output_variable(section);
      } else if (section.text == "RuleBlock") {
        rule_block(section);
      } else {
        cursor_.fail(section, "unknown section '" + section.text +
                                  "'; expected Engine, InputVariable, OutputVariable or RuleBlock");
      }
      cursor_.skip_newlines();
    }
    finish();
    return spec_;
  }

 private:
  // "lock-range" is three tokens.
  bool next_is_property() const {
    const Token& t = cursor_.peek();
    if (t.kind != Token::Kind::kWord) return false;
    return t.text != "Engine" && t.text != "InputVariable" && t.text != "OutputVariable" && t.text != "RuleBlock";
  }
  Token property_key() {
    Token key = cursor_.expect_word("a property");
    while (cursor_.peek().is_symbol("-") && cursor_.peek(1).kind == Token::Kind::kWord) {
      cursor_.next();
      key.text += "-" + cursor_.next().text;
    }
    cursor_.expect_symbol(":");
    return key;
  }
  Choice word_value(const std::string& key) {
    const Token& token = cursor_.peek();
    if (token.kind != Token::Kind::kWord) cursor_.expected(token, key + ": a name");
    cursor_.next();
    return {token, token.text};
  }
  bool bool_value(const std::string& key) {
    const Choice choice = word_value(key);
    if (choice.text != "true" && choice.text != "false") cursor_.expected(choice.token, key + ": true or false");
    return choice.text == "true";
  }
  [[noreturn]] void unknown_property(const Token& key, const char* section, const char* expected) {
    cursor_.fail(key, "unknown property '" + key.text + "' of " + section + "; expected one of " + expected);
  }

  void engine_properties() {
    while (next_is_property()) {
      const Token key = property_key();
      unknown_property(key, "Engine", "description");
    }
  }

  void range_value(const Token& key, double* lo, double* hi) {
    *lo = cursor_.expect_number("range");
    *hi = cursor_.expect_number("range");
    if (!(*lo < *hi))
      cursor_.fail(key, "range: expected min < max, got " + number_text(*lo) + " " + number_text(*hi));
  }

  // "term: NAME Class p1 p2 ..."
  struct TermLine {
    Token name_token, class_token;
    FuzzyliteTerm term;
  };
  TermLine term_line() {
    TermLine line;
    line.name_token = cursor_.expect_word("a term name");
    const std::string name = checked_name(cursor_, line.name_token, "term name");
    line.class_token = cursor_.expect_word("a term class (Triangle, Trapezoid, ...)");
    std::vector<double> parameters;
    std::vector<Token> tokens;
    while (!cursor_.peek().at_line_end()) {
      tokens.push_back(cursor_.peek());
      parameters.push_back(cursor_.expect_number("term '" + name + "'"));
    }
    line.term = fuzzylite_term(cursor_, line.class_token, name, parameters, tokens);
    line.term.term.where = cursor_.where(line.name_token);
    return line;
  }

  void input_variable(const Token& section) {
    InputVariable input;
    input.where = cursor_.where(section);
    input.name = checked_name(cursor_, cursor_.expect_word("an input variable name"), "input name");
    cursor_.expect_line_end();
    bool has_range = false;
    while (next_is_property()) {
      const Token key = property_key();
      if (key.text == "enabled") {
        if (!bool_value(key.text)) cursor_.fail(key, "input '" + input.name + "' is disabled (enabled: false); flcgen has no disabled inputs; expected enabled: true");
      } else if (key.text == "range") {
        range_value(key, &input.min, &input.max);
        has_range = true;
      } else if (key.text == "lock-range") {
        bool_value(key.text);  // flcgen clamps every input into its range, as lock-range: true
      } else if (key.text == "term") {
        const TermLine line = term_line();
        if (line.term.kind != FuzzyliteTerm::Kind::kShape)
          cursor_.fail(line.class_token, "term '" + line.name_token.text + "' of input '" + input.name + "': " +
                                             line.class_token.text + " is an output term; expected a membership function");
        for (const Term& earlier : input.terms)
          if (earlier.name == line.term.term.name)
            cursor_.fail(line.name_token, "duplicate term name '" + earlier.name + "' in input '" + input.name + "'");
        input.terms.push_back(line.term.term);
      } else {
        unknown_property(key, "InputVariable", "description, enabled, range, lock-range, term");
      }
      cursor_.expect_line_end();
    }
    if (!has_range) cursor_.fail(section, "input '" + input.name + "': missing range");
    if (input.terms.empty()) cursor_.fail(section, "input '" + input.name + "': expected at least one term");
    for (const InputVariable& earlier : spec_.inputs)
      if (earlier.name == input.name) cursor_.fail(section, "duplicate input name '" + input.name + "'");
    if (output_seen_) cursor_.fail(section, "InputVariable '" + input.name + "' after the OutputVariable; expected the inputs first");
    spec_.inputs.push_back(input);
  }

  void output_variable(const Token& section) {
    if (output_seen_)
      cursor_.fail(section, "a second OutputVariable; flcgen controllers have exactly one output");
    output_seen_ = true;
    output_token_ = section;
    OutputVariable& output = spec_.output;
    output.where = cursor_.where(section);
    output.name = checked_name(cursor_, cursor_.expect_word("an output variable name"), "output name");
    cursor_.expect_line_end();
    bool has_range = false, has_default = false;
    while (next_is_property()) {
      const Token key = property_key();
      if (key.text == "enabled") {
        if (!bool_value(key.text)) cursor_.fail(key, "output '" + output.name + "' is disabled (enabled: false); expected enabled: true");
      } else if (key.text == "range") {
        range_value(key, &output.min, &output.max);
        has_range = true;
      } else if (key.text == "lock-range") {
        lock_range_ = Choice{key, bool_value(key.text) ? "true" : "false"};
      } else if (key.text == "lock-previous") {
        if (bool_value(key.text))
          cursor_.fail(key, "lock-previous: true (keep the last output when no rule fires) is not supported; expected false");
      } else if (key.text == "aggregation") {
        aggregation_ = word_value(key.text);
      } else if (key.text == "defuzzifier") {
        defuzzifier_ = word_value(key.text);
        if (cursor_.peek().kind == Token::Kind::kNumber) {
          const Token resolution = cursor_.next();
          if (resolution.number != static_cast<int>(resolution.number) || resolution.number < 1)
            cursor_.fail(resolution, "defuzzifier resolution: expected a positive whole number, got " + resolution.text);
          resolution_ = static_cast<int>(resolution.number);
        } else if (cursor_.peek().kind == Token::Kind::kWord) {
          weighted_type_ = word_value("defuzzifier type");
        }
      } else if (key.text == "default") {
        const Token& value = cursor_.peek();
        if (value.kind == Token::Kind::kWord || value.is_symbol("-"))
          cursor_.fail(value, "default: '" + value.text + (value.is_symbol("-") ? cursor_.peek(1).text : "") +
                                  "' is not supported; expected a number (the output when no rule fires)");
        output.default_value = cursor_.expect_number("default");
        has_default = true;
      } else if (key.text == "term") {
        output_terms_.push_back(term_line());
      } else {
        unknown_property(key, "OutputVariable",
                         "description, enabled, range, lock-range, aggregation, defuzzifier, default, lock-previous, term");
      }
      cursor_.expect_line_end();
    }
    if (!has_range) cursor_.fail(section, "output '" + output.name + "': missing range");
    if (!has_default)
      cursor_.fail(section, "output '" + output.name + "': missing default (fuzzylite's is nan); expected a number, "
                            "the output when no rule fires");
    if (output_terms_.empty()) cursor_.fail(section, "output '" + output.name + "': expected at least one term");
  }

  void rule_block(const Token& section) {
    if (rule_block_seen_) cursor_.fail(section, "a second RuleBlock; flcgen controllers have one rule block");
    if (!output_seen_) cursor_.fail(section, "RuleBlock before the OutputVariable; expected the variables first");
    rule_block_seen_ = true;
    build_output();
    if (cursor_.peek().kind == Token::Kind::kWord) cursor_.next();  // the block's name
    cursor_.expect_line_end();
    while (next_is_property()) {
      const Token key = property_key();
      if (key.text == "enabled") {
        if (!bool_value(key.text)) cursor_.fail(key, "the rule block is disabled (enabled: false); expected enabled: true");
      } else if (key.text == "conjunction") {
        conjunction_ = word_value(key.text);
      } else if (key.text == "disjunction") {
        disjunction_ = word_value(key.text);
      } else if (key.text == "implication") {
        implication_ = word_value(key.text);
      } else if (key.text == "activation") {
        const Choice activation = word_value(key.text);
        if (activation.text != "General")
          cursor_.fail(activation.token, "activation '" + activation.text + "' is not supported; expected General");
        while (!cursor_.peek().at_line_end()) cursor_.next();
      } else if (key.text == "rule") {
        rule();
      } else {
        unknown_property(key, "RuleBlock", "description, enabled, conjunction, disjunction, implication, activation, rule");
      }
      cursor_.expect_line_end();
    }
  }

  // if A is X and B is Y then Z is W [with 1]
  void rule() {
    Rule rule;
    const Token first = cursor_.peek();
    rule.where = cursor_.where(first);
    rule.antecedent.assign(spec_.inputs.size(), Rule::kAnyTerm);
    if (!first.is_word("if")) cursor_.expected(first, "'if'");
    cursor_.next();
    std::optional<Token> connective;
    for (;;) {
      const Token variable = cursor_.peek();
      if (variable.is_symbol("(")) cursor_.fail(variable, "parentheses in rules are not supported; expected 'input is term'");
      if (variable.kind != Token::Kind::kWord) cursor_.expected(variable, "an input variable");
      cursor_.next();
      const int input = rule_input(cursor_, spec_, variable);
      const Token is = cursor_.peek();
      if (!is.is_word("is")) cursor_.expected(is, "'is'");
      cursor_.next();
      const Token term = cursor_.peek();
      if (term.kind == Token::Kind::kWord && is_hedge(term.text))
        cursor_.fail(term, "hedge '" + term.text + "' is not supported; expected a term of input '" + variable.text + "'");
      if (term.kind != Token::Kind::kWord) cursor_.expected(term, "a term of input '" + variable.text + "'");
      cursor_.next();
      add_antecedent(cursor_, spec_, rule, input, variable, term);
      const Token join = cursor_.peek();
      if (join.is_word("then")) {
        cursor_.next();
        break;
      }
      if (!join.is_word("and") && !join.is_word("or")) cursor_.expected(join, "'and', 'or' or 'then'");
      if (connective && connective->text != join.text)
        cursor_.fail(join, "rule mixes 'and' and 'or'; flcgen rules join their tests with one connective");
      connective = join;
      cursor_.next();
    }
    rule.connective = connective && connective->text == "or" ? Connective::kOr : Connective::kAnd;
    if (connective) (rule.connective == Connective::kOr ? uses_or_ : uses_and_) = Choice{*connective, connective->text};
    const Token output = cursor_.peek();
    if (output.kind != Token::Kind::kWord || output.text != spec_.output.name)
      cursor_.expected(output, "the output variable '" + spec_.output.name + "'");
    cursor_.next();
    if (!cursor_.peek().is_word("is")) cursor_.expected(cursor_.peek(), "'is'");
    cursor_.next();
    const Token term = cursor_.peek();
    if (term.kind == Token::Kind::kWord && is_hedge(term.text))
      cursor_.fail(term, "hedge '" + term.text + "' is not supported; expected a term of output '" + output.text + "'");
    if (term.kind != Token::Kind::kWord) cursor_.expected(term, "a term of output '" + output.text + "'");
    cursor_.next();
    rule.consequent = spec_.output.term_index(term.text);
    if (rule.consequent < 0) {
      std::string names;
      for (const OutputTerm& t : spec_.output.terms) names += (names.empty() ? "" : ", ") + t.name;
      cursor_.fail(term, "unknown term '" + term.text + "' of output '" + output.text + "'; expected one of " + names);
    }
    if (cursor_.peek().is_word("with")) {
      cursor_.next();
      const Token weight = cursor_.peek();
      if (cursor_.expect_number("rule weight") != 1.0)
        cursor_.fail(weight, "rule weight " + weight.text + " is not supported; expected 1 (or no 'with')");
    }
    if (cursor_.peek().is_word("and"))
      cursor_.fail(cursor_.peek(), "a rule with more than one consequent is not supported; expected the end of the rule");
    if (!cursor_.peek().at_line_end()) cursor_.expected(cursor_.peek(), "the end of the rule");
    spec_.rules.push_back(rule);
  }

  // The output's terms, once the inputs are known (a Linear term has one coefficient per input).
  void build_output() {
    OutputVariable& output = spec_.output;
    bool shapes = false, linear = false, constants = false;
    for (const TermLine& line : output_terms_) {
      shapes = shapes || line.term.kind == FuzzyliteTerm::Kind::kShape;
      linear = linear || line.term.kind == FuzzyliteTerm::Kind::kLinear;
      constants = constants || line.term.kind == FuzzyliteTerm::Kind::kConstant;
    }
    if (shapes && (linear || constants)) {
      for (const TermLine& line : output_terms_)
        if (line.term.kind != FuzzyliteTerm::Kind::kShape)
          cursor_.fail(line.class_token, "output '" + output.name + "' mixes fuzzy sets and " + line.class_token.text +
                                             " terms; expected all Mamdani sets or all Constant/Linear terms");
    }
    output.kind = shapes ? OutputKind::kMamdani : linear ? OutputKind::kLinear : OutputKind::kConstant;
    const size_t n = spec_.inputs.size();
    for (const TermLine& line : output_terms_) {
      OutputTerm term;
      term.name = line.name_token.text;
      term.where = cursor_.where(line.name_token);
      for (const OutputTerm& earlier : output.terms)
        if (earlier.name == term.name)
          cursor_.fail(line.name_token, "duplicate term name '" + term.name + "' in output '" + output.name + "'");
      switch (line.term.kind) {
        case FuzzyliteTerm::Kind::kShape: term.set = line.term.term; break;
        case FuzzyliteTerm::Kind::kConstant:
          term.value = line.term.values[0];
          if (linear) term.coefficients.assign(n, 0.0);
          break;
        case FuzzyliteTerm::Kind::kLinear: {
          const std::vector<double>& c = line.term.values;
          if (c.size() != n && c.size() != n + 1)
            cursor_.fail(line.class_token, "term '" + term.name + "': Linear takes " + std::to_string(n + 1) +
                                               " coefficients (one per input, then the constant), got " +
                                               std::to_string(c.size()));
          term.coefficients.assign(c.begin(), c.begin() + static_cast<long>(n));
          term.value = c.size() > n ? c[n] : 0.0;
          break;
        }
      }
      output.terms.push_back(term);
    }
  }

  void finish() {
    if (spec_.inputs.empty()) cursor_.fail(cursor_.peek(), "expected at least one InputVariable");
    if (!output_seen_) cursor_.fail(cursor_.peek(), "expected an OutputVariable");
    if (!rule_block_seen_) cursor_.fail(cursor_.peek(), "expected a RuleBlock with the rules");
    if (spec_.rules.empty()) cursor_.fail(cursor_.peek(), "the RuleBlock has no rules; expected at least one");
    Inference& inference = spec_.inference;
    const bool mamdani = spec_.is_mamdani();

    if (conjunction_ && conjunction_->text == "Minimum") inference.and_operator = AndOperator::kMin;
    else if (conjunction_ && conjunction_->text == "AlgebraicProduct") inference.and_operator = AndOperator::kProduct;
    else if (conjunction_ && conjunction_->text != "none")
      cursor_.fail(conjunction_->token, "conjunction '" + conjunction_->text + "' is not supported; expected Minimum or AlgebraicProduct");
    else if (uses_and_) cursor_.fail(uses_and_->token, "rule uses 'and' but the RuleBlock has no conjunction; expected conjunction: Minimum or AlgebraicProduct");

    if (disjunction_ && disjunction_->text == "Maximum") inference.or_operator = OrOperator::kMax;
    else if (disjunction_ && disjunction_->text == "AlgebraicSum") inference.or_operator = OrOperator::kProbabilistic;
    else if (disjunction_ && disjunction_->text != "none")
      cursor_.fail(disjunction_->token, "disjunction '" + disjunction_->text + "' is not supported; expected Maximum or AlgebraicSum");
    else if (uses_or_) cursor_.fail(uses_or_->token, "rule uses 'or' but the RuleBlock has no disjunction; expected disjunction: Maximum or AlgebraicSum");

    if (!defuzzifier_) cursor_.fail(output_token_, "output '" + spec_.output.name + "': missing defuzzifier");
    const std::string& d = defuzzifier_->text;
    if (mamdani) {
      static const std::pair<const char*, Defuzzifier> kMethods[] = {
          {"Centroid", Defuzzifier::kCentroid}, {"Bisector", Defuzzifier::kBisector},
          {"MeanOfMaximum", Defuzzifier::kMeanOfMaximum}, {"SmallestOfMaximum", Defuzzifier::kSmallestOfMaximum},
          {"LargestOfMaximum", Defuzzifier::kLargestOfMaximum}};
      bool found = false;
      for (const auto& [name, defuzzifier] : kMethods)
        if (d == name) {
          inference.defuzzifier = defuzzifier;
          found = true;
        }
      if (!found)
        cursor_.fail(defuzzifier_->token, "defuzzifier '" + d + "' does not suit fuzzy-set output terms; expected one of "
                                          "Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum, LargestOfMaximum");
      inference.resolution = resolution_;
      inference.sampling = Inference::Sampling::kMidpoint;
      if (!implication_ || implication_->text == "none")
        cursor_.fail(implication_ ? implication_->token : output_token_, "a Mamdani rule block needs an implication; expected Minimum or AlgebraicProduct");
      if (implication_->text == "Minimum") inference.implication = Implication::kMin;
      else if (implication_->text == "AlgebraicProduct") inference.implication = Implication::kProduct;
      else cursor_.fail(implication_->token, "implication '" + implication_->text + "' is not supported; expected Minimum or AlgebraicProduct");
      if (!aggregation_ || aggregation_->text == "none")
        cursor_.fail(aggregation_ ? aggregation_->token : output_token_, "a Mamdani output needs an aggregation; expected Maximum or UnboundedSum");
      if (aggregation_->text == "Maximum") inference.aggregation = Aggregation::kMax;
      else if (aggregation_->text == "UnboundedSum") inference.aggregation = Aggregation::kSum;
      else cursor_.fail(aggregation_->token, "aggregation '" + aggregation_->text + "' is not supported; expected Maximum or UnboundedSum");
    } else {
      if (d == "WeightedAverage") inference.defuzzifier = Defuzzifier::kWeightedAverage;
      else if (d == "WeightedSum") inference.defuzzifier = Defuzzifier::kWeightedSum;
      else cursor_.fail(defuzzifier_->token, "defuzzifier '" + d + "' does not suit Constant/Linear output terms; expected WeightedAverage or WeightedSum");
      if (weighted_type_ && weighted_type_->text != "TakagiSugeno" && weighted_type_->text != "Automatic")
        cursor_.fail(weighted_type_->token, "defuzzifier type '" + weighted_type_->text + "' is not supported; expected TakagiSugeno");
      if (aggregation_ && aggregation_->text != "none" && aggregation_->text != "UnboundedSum") {
        if (aggregation_->text != "Maximum")
          cursor_.fail(aggregation_->token, "aggregation '" + aggregation_->text + "' is not supported for Constant/Linear terms; expected none");
        if (!consequents_unique(spec_))
          cursor_.fail(aggregation_->token, "aggregation 'Maximum' merges the rules of one output term by max, and "
                                            "flcgen sums every rule's weight; expected none");
      }
    }
    if (lock_range_ && lock_range_->text == "true" &&
        (spec_.output.kind == OutputKind::kLinear || inference.defuzzifier == Defuzzifier::kWeightedSum))
      cursor_.fail(lock_range_->token, "lock-range: true clamps the output into its range, which flcgen does not do; expected false");
  }

  std::string description_;
  TokenCursor cursor_;
  Spec spec_;
  bool output_seen_ = false, rule_block_seen_ = false;
  Token output_token_;
  std::vector<TermLine> output_terms_;
  std::optional<Choice> aggregation_, defuzzifier_, weighted_type_, conjunction_, disjunction_, implication_, lock_range_;
  std::optional<Choice> uses_and_, uses_or_;
  int resolution_ = 100;  // fuzzylite's default
};

}  // namespace

Spec read_fll(const std::string& text, const std::string& path) { return FllReader(text, path).read(); }

}  // namespace flcgen::interop::detail
