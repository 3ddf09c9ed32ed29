#include "interop/text_scanner.hpp"

#include <charconv>
#include <cmath>
#include <utility>

namespace flcgen::interop {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_word_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_word_char(char c) { return is_word_start(c) || is_digit(c); }

class Lexer {
 public:
  Lexer(const std::string& text, const std::string& path, const LexerRules& rules)
      : text_(text), path_(path), rules_(rules) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        if (rules_.newlines) tokens.push_back(make(Token::Kind::kNewline, "\n"));
        advance(1);
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        advance(1);
        continue;
      }
      if (rules_.line_comment_chars.find(c) != std::string::npos || (rules_.double_slash_comments && starts("//"))) {
        while (i_ < text_.size() && text_[i_] != '\n') advance(1);
        continue;
      }
      if (rules_.block_comments && (starts("(*") || starts("/*"))) {
        const int line = line_, column = column_;
        const char* close = starts("(*") ? "*)" : "*/";
        advance(2);
        while (i_ < text_.size() && !starts(close)) advance(1);
        if (i_ >= text_.size())
          throw SpecError({path_, line, column},
                          std::string("unclosed comment; expected '") + close + "' before the end of the file");
        advance(2);
        continue;
      }
      if (rules_.quoted_strings && c == '\'') {
        Token token = make(Token::Kind::kString, "");
        advance(1);
        while (i_ < text_.size() && text_[i_] != '\'' && text_[i_] != '\n') {
          token.text += text_[i_];
          advance(1);
        }
        if (i_ >= text_.size() || text_[i_] != '\'')
          throw SpecError({path_, token.line, token.column}, "unclosed string; expected a closing ' on the same line");
        advance(1);
        tokens.push_back(token);
        continue;
      }
      if (starts_number()) {
        tokens.push_back(number());
        continue;
      }
      if (is_word_start(c)) {
        Token token = make(Token::Kind::kWord, "");
        while (i_ < text_.size() && is_word_char(text_[i_])) {
          token.text += text_[i_];
          advance(1);
        }
        tokens.push_back(token);
        continue;
      }
      if (starts(":=") || starts("..")) {
        tokens.push_back(make(Token::Kind::kSymbol, text_.substr(i_, 2)));
        advance(2);
        continue;
      }
      if (std::string("[](),;:=.-+*/|<>{}").find(c) != std::string::npos) {
        tokens.push_back(make(Token::Kind::kSymbol, std::string(1, c)));
        advance(1);
        continue;
      }
      throw SpecError({path_, line_, column_}, "unexpected character '" + std::string(1, c) + "'");
    }
    tokens.push_back(make(Token::Kind::kEnd, ""));
    return tokens;
  }

 private:
  bool starts(const char* s) const { return text_.compare(i_, std::char_traits<char>::length(s), s) == 0; }
  char at(size_t k) const { return k < text_.size() ? text_[k] : '\0'; }

  bool starts_number() const {
    size_t k = i_;
    if (at(k) == '-' || at(k) == '+') ++k;
    return is_digit(at(k)) || (at(k) == '.' && is_digit(at(k + 1)));
  }

  // [sign] digits [. digits] [e [sign] digits]; "0..1" is 0, "..", 1 (an FCL range).
  Token number() {
    Token token = make(Token::Kind::kNumber, "");
    size_t k = i_;
    if (at(k) == '-' || at(k) == '+') ++k;
    while (is_digit(at(k))) ++k;
    if (at(k) == '.' && at(k + 1) != '.') {
      ++k;
      while (is_digit(at(k))) ++k;
    }
    if (at(k) == 'e' || at(k) == 'E') {
      size_t e = k + 1;
      if (at(e) == '-' || at(e) == '+') ++e;
      if (is_digit(at(e))) {
        while (is_digit(at(e))) ++e;
        k = e;
      }
    }
    token.text = text_.substr(i_, k - i_);
    const char* first = token.text.data() + (token.text[0] == '+' ? 1 : 0);
    const auto result = std::from_chars(first, token.text.data() + token.text.size(), token.number);
    if (result.ec != std::errc() || !std::isfinite(token.number))
      throw SpecError({path_, token.line, token.column}, "number '" + token.text + "' is out of range; expected a finite number");
    advance(k - i_);
    return token;
  }

  Token make(Token::Kind kind, std::string text) const {
    Token token;
    token.kind = kind;
    token.text = std::move(text);
    token.line = line_;
    token.column = column_;
    return token;
  }

  void advance(size_t n) {
    for (size_t k = 0; k < n && i_ < text_.size(); ++k, ++i_) {
      if (text_[i_] == '\n') {
        ++line_;
        column_ = 1;
      } else {
        ++column_;
      }
    }
  }

  const std::string& text_;
  const std::string& path_;
  const LexerRules& rules_;
  size_t i_ = 0;
  int line_ = 1, column_ = 1;
};

}  // namespace

std::string Token::describe() const {
  switch (kind) {
    case Kind::kNewline: return "end of line";
    case Kind::kEnd: return "end of file";
    case Kind::kString: return "string '" + text + "'";
    default: return "'" + text + "'";
  }
}

std::vector<Token> tokenize(const std::string& text, const std::string& path, const LexerRules& rules) {
  return Lexer(text, path, rules).run();
}

const Token& TokenCursor::peek(size_t ahead) const {
  const size_t k = position_ + ahead;
  return k < tokens_.size() ? tokens_[k] : tokens_.back();
}

const Token& TokenCursor::next() {
  const Token& token = peek();
  if (position_ + 1 < tokens_.size()) ++position_;
  return token;
}

void TokenCursor::skip_newlines() {
  while (peek().kind == Token::Kind::kNewline) next();
}

void TokenCursor::fail(const Token& token, const std::string& message) const { throw SpecError(where(token), message); }

void TokenCursor::expected(const Token& token, const std::string& what) const {
  fail(token, "expected " + what + ", got " + token.describe());
}

const Token& TokenCursor::expect_symbol(const char* symbol) {
  if (!peek().is_symbol(symbol)) expected(peek(), std::string("'") + symbol + "'");
  return next();
}

const Token& TokenCursor::expect_word(const std::string& what) {
  if (peek().kind != Token::Kind::kWord) expected(peek(), what);
  return next();
}

void TokenCursor::expect_line_end() {
  if (!peek().at_line_end()) expected(peek(), "the end of the line");
  if (peek().kind == Token::Kind::kNewline) next();
}

double TokenCursor::expect_number(const std::string& what) {
  const Token& token = peek();
  if (token.kind == Token::Kind::kNumber) return next().number;
  if (token.kind == Token::Kind::kWord && (token.text == "nan" || token.text == "inf" || token.text == "NaN" ||
                                           token.text == "Inf"))
    fail(token, what + ": expected a finite number, got '" + token.text + "'");
  if (token.is_symbol("-") && peek(1).kind == Token::Kind::kWord)
    fail(token, what + ": expected a finite number, got '-" + peek(1).text + "'");
  fail(token, what + ": expected a number, got " + token.describe());
}

}  // namespace flcgen::interop
