#include "spec/rule_text.hpp"

#include <cctype>
#include <vector>

#include "common/number_format.hpp"

namespace flcgen {
namespace {

struct Word {
  std::string text;
  int offset = 0;
};

std::vector<Word> split_words(const std::string& text) {
  std::vector<Word> words;
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::isspace(c)) {
      ++i;
      continue;
    }
    if (c == '(' || c == ')') {
      words.push_back({std::string(1, text[i]), static_cast<int>(i)});
      ++i;
      continue;
    }
    const size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != '(' && text[i] != ')') ++i;
    words.push_back({text.substr(start, i - start), static_cast<int>(start)});
  }
  return words;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

template <typename T>
int find_named(const std::vector<T>& items, const std::string& name) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  for (size_t i = 0; i < items.size(); ++i)
    if (!items[i].label.empty() && items[i].label == name) return static_cast<int>(i);
  return -1;
}

template <typename T>
std::string names_of(const std::vector<T>& items) {
  std::string out;
  for (const T& item : items) out += (out.empty() ? "" : ", ") + item.name;
  return out;
}

class Parser {
 public:
  Parser(const std::string& text, const Spec& spec, const SourceLocation& where)
      : words_(split_words(text)), spec_(spec), where_(where), length_(static_cast<int>(text.size())) {}

  Antecedent antecedent_only() {
    Antecedent a;
    parse_disjunction(a);
    if (!at_end()) fail(peek(), "expected 'and', 'or' or the end of the condition, got " + quoted(peek().text));
    return a;
  }

  Rule rule() {
    Rule rule;
    rule.where = where_;
    expect_keyword("if");
    parse_disjunction(rule.antecedent);
    expect_keyword("then");
    for (;;) {
      rule.conclusions.push_back(conclusion());
      if (!at_end() && peek().text == "and") {
        next();
        continue;
      }
      break;
    }
    if (!at_end() && peek().text == "with") {
      next();
      if (at_end()) fail_at_end("expected the rule's weight after 'with'");
      const Word w = next();
      try {
        size_t used = 0;
        rule.weight = std::stod(w.text, &used);
        if (used != w.text.size()) throw std::invalid_argument(w.text);
      } catch (const std::exception&) {
        fail(w, "expected a number for the rule's weight, got " + quoted(w.text));
      }
      if (!(rule.weight >= 0.0)) fail(w, "expected a weight >= 0, got " + w.text);
    }
    if (!at_end()) fail(peek(), "expected 'and', 'with' or the end of the rule, got " + quoted(peek().text));
    return rule;
  }

 private:
  bool at_end() const { return position_ >= words_.size(); }
  const Word& peek() const { return words_[position_]; }
  Word next() { return words_[position_++]; }

  [[noreturn]] void fail(const Word& word, const std::string& message) const {
    SourceLocation at = where_;
    if (at.line > 0) at.column += word.offset;
    throw SpecError(at, message);
  }
  [[noreturn]] void fail_at_end(const std::string& message) const { fail(Word{"", length_}, message); }

  void expect_keyword(const char* keyword) {
    if (at_end()) fail_at_end(std::string("expected '") + keyword + "'");
    const Word w = next();
    if (w.text != keyword) fail(w, std::string("expected '") + keyword + "', got " + quoted(w.text));
  }

  void parse_disjunction(Antecedent& a) {
    parse_conjunction(a);
    while (!at_end() && peek().text == "or") {
      next();
      parse_conjunction(a);
      a.steps.push_back({Antecedent::Step::Kind::kOr, 0});
    }
  }

  void parse_conjunction(Antecedent& a) {
    parse_factor(a);
    while (!at_end() && peek().text == "and") {
      next();
      parse_factor(a);
      a.steps.push_back({Antecedent::Step::Kind::kAnd, 0});
    }
  }

  void parse_factor(Antecedent& a) {
    if (at_end()) fail_at_end("expected a proposition 'variable is term'");
    if (peek().text == "(") {
      next();
      parse_disjunction(a);
      if (at_end()) fail_at_end("expected ')' before the end of the condition");
      const Word close = next();
      if (close.text != ")") fail(close, "expected ')', got " + quoted(close.text));
      return;
    }
    const Word variable = next();
    Proposition p;
    p.where = where_;
    if (p.where.line > 0) p.where.column += variable.offset;
    int index = find_named(spec_.inputs, variable.text);
    if (index < 0) {
      index = find_named(spec_.outputs, variable.text);
      p.on_output = true;
    }
    if (index < 0)
      fail(variable, "unknown variable " + quoted(variable.text) + "; expected an input (" + names_of(spec_.inputs) +
                         ") or an output (" + names_of(spec_.outputs) + ")");
    p.variable = index;
    expect_keyword("is");
    for (;;) {
      if (at_end()) fail_at_end("expected a hedge or a term after 'is'");
      const Word w = next();
      if (w.text == "any") {
        p.hedges.push_back(Hedge::kAny);
        break;
      }
      if (const std::optional<Hedge> hedge = hedge_from_word(w.text)) {
        p.hedges.push_back(*hedge);
        continue;
      }
      const int term = p.on_output ? find_named(spec_.outputs[static_cast<size_t>(index)].terms, w.text)
                                   : find_named(spec_.inputs[static_cast<size_t>(index)].terms, w.text);
      if (term < 0)
        fail(w, "unknown term " + quoted(w.text) + " of " + (p.on_output ? "output " : "input ") + quoted(variable.text) +
                    "; expected one of " +
                    (p.on_output ? names_of(spec_.outputs[static_cast<size_t>(index)].terms)
                                 : names_of(spec_.inputs[static_cast<size_t>(index)].terms)) +
                    " (or a hedge: " + hedge_words() + ")");
      p.term = term;
      break;
    }
    a.steps.push_back({Antecedent::Step::Kind::kProposition, static_cast<int>(a.propositions.size())});
    a.propositions.push_back(p);
  }

  Conclusion conclusion() {
    if (at_end()) fail_at_end("expected a conclusion 'output is term'");
    const Word output = next();
    Conclusion c;
    c.where = where_;
    if (c.where.line > 0) c.where.column += output.offset;
    c.output = find_named(spec_.outputs, output.text);
    if (c.output < 0)
      fail(output, "unknown output " + quoted(output.text) + "; expected one of " + names_of(spec_.outputs));
    expect_keyword("is");
    for (;;) {
      if (at_end()) fail_at_end("expected a hedge or a term after 'is'");
      const Word w = next();
      if (const std::optional<Hedge> hedge = hedge_from_word(w.text); hedge && *hedge != Hedge::kAny) {
        c.hedges.push_back(*hedge);
        continue;
      }
      const OutputVariable& variable = spec_.outputs[static_cast<size_t>(c.output)];
      c.term = find_named(variable.terms, w.text);
      if (c.term < 0)
        fail(w, "unknown term " + quoted(w.text) + " of output " + quoted(variable.name) + "; expected one of " +
                    names_of(variable.terms));
      return c;
    }
  }

  std::vector<Word> words_;
  const Spec& spec_;
  SourceLocation where_;
  int length_;
  size_t position_ = 0;
};

std::string proposition_text(const Proposition& p, const Spec& spec) {
  std::string text = p.on_output ? spec.outputs[static_cast<size_t>(p.variable)].name : spec.inputs[static_cast<size_t>(p.variable)].name;
  text += " is";
  for (Hedge h : p.hedges) text += std::string(" ") + hedge_name(h);
  if (p.hedges.empty() || p.hedges.back() != Hedge::kAny)
    text += " " + (p.on_output ? spec.outputs[static_cast<size_t>(p.variable)].terms[static_cast<size_t>(p.term)].name
                               : spec.inputs[static_cast<size_t>(p.variable)].terms[static_cast<size_t>(p.term)].name);
  return text;
}

}  // namespace

std::optional<Hedge> hedge_from_word(const std::string& word) {
  for (Hedge h : {Hedge::kNot, Hedge::kSeldom, Hedge::kSomewhat, Hedge::kVery, Hedge::kExtremely, Hedge::kAny})
    if (word == hedge_name(h)) return h;
  return std::nullopt;
}

std::string hedge_words() { return "not, seldom, somewhat, very, extremely, any"; }

Antecedent parse_antecedent_text(const std::string& text, const Spec& spec, const SourceLocation& where) {
  return Parser(text, spec, where).antecedent_only();
}

Rule parse_rule_text(const std::string& text, const Spec& spec, const SourceLocation& where) {
  return Parser(text, spec, where).rule();
}

std::string antecedent_text(const Antecedent& antecedent, const Spec& spec) {
  // Rebuild infix from postfix; an OR operand of an AND needs parentheses, and so does a right
  // operand of the same operator (the parser groups to the left).
  struct Piece {
    std::string text;
    int precedence;  // 3 proposition, 2 and, 1 or
  };
  std::vector<Piece> stack;
  for (const Antecedent::Step& step : antecedent.steps) {
    if (step.kind == Antecedent::Step::Kind::kProposition) {
      stack.push_back({proposition_text(antecedent.propositions[static_cast<size_t>(step.proposition)], spec), 3});
      continue;
    }
    const int precedence = step.kind == Antecedent::Step::Kind::kAnd ? 2 : 1;
    Piece right = stack.back();
    stack.pop_back();
    Piece left = stack.back();
    stack.pop_back();
    if (left.precedence < precedence) left.text = "(" + left.text + ")";
    if (right.precedence <= precedence && right.precedence != 3) right.text = "(" + right.text + ")";
    stack.push_back({left.text + (precedence == 2 ? " and " : " or ") + right.text, precedence});
  }
  return stack.empty() ? "" : stack.back().text;
}

std::string rule_text(const Rule& rule, const Spec& spec) {
  std::string text = "if " + antecedent_text(rule.antecedent, spec) + " then ";
  for (size_t k = 0; k < rule.conclusions.size(); ++k) {
    const Conclusion& c = rule.conclusions[k];
    const OutputVariable& output = spec.outputs[static_cast<size_t>(c.output)];
    if (k > 0) text += " and ";
    text += output.name + " is";
    for (Hedge h : c.hedges) text += std::string(" ") + hedge_name(h);
    text += " " + output.terms[static_cast<size_t>(c.term)].name;
  }
  if (rule.weight != 1.0) text += " with " + format_number(rule.weight);
  return text;
}

}  // namespace flcgen
