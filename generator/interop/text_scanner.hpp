// The tokenizer the .fis, .fll and .fcl readers share: words, numbers, quoted strings and
// punctuation, each with its line and column, so every message can say file:line:col.
#pragma once

#include <string>
#include <vector>

#include "spec/source_location.hpp"

namespace flcgen::interop {

struct Token {
  enum class Kind { kWord, kNumber, kString, kSymbol, kNewline, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;     // a word, a symbol (":=", "..", "(", ...), a string without its quotes, a number as written
  double number = 0.0;  // kNumber: the value, correctly rounded
  int line = 0, column = 0;

  bool is_word(const char* word) const { return kind == Kind::kWord && text == word; }
  bool is_symbol(const char* symbol) const { return kind == Kind::kSymbol && text == symbol; }
  bool at_line_end() const { return kind == Kind::kNewline || kind == Kind::kEnd; }
  // How the token reads in a message: "'trimf'", "end of line", "end of file".
  std::string describe() const;
};

// What counts as a comment, a string and a line break in a format.
struct LexerRules {
  std::string line_comment_chars;  // each starts a comment that runs to the end of the line ("%#")
  bool double_slash_comments = false;  // "// ..."
  bool block_comments = false;         // "(* ... *)", IEC 61131-3, and "/* ... */", as jFuzzyLogic writes them
  bool quoted_strings = false;         // '...'
  bool newlines = true;                // emit kNewline tokens (line-oriented formats)
};

// The whole text as tokens, ending with one kEnd. Words are [A-Za-z_][A-Za-z0-9_]*; a number
// may carry a sign when a digit or '.' follows it directly. Throws SpecError at a character that
// starts no token or at an unclosed string or comment.
std::vector<Token> tokenize(const std::string& text, const std::string& path, const LexerRules& rules);

// A cursor over the tokens, with the located errors the readers throw.
class TokenCursor {
 public:
  TokenCursor(std::vector<Token> tokens, std::string path) : tokens_(std::move(tokens)), path_(std::move(path)) {}

  const Token& peek(size_t ahead = 0) const;
  const Token& next();
  bool at_end() const { return peek().kind == Token::Kind::kEnd; }
  void skip_newlines();

  SourceLocation where(const Token& token) const { return {path_, token.line, token.column}; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const Token& token, const std::string& message) const;
  // "what is wrong; expected E, got <token>"
  [[noreturn]] void expected(const Token& token, const std::string& what) const;

  // Consumers that fail with "expected ..." naming what was there instead.
  const Token& expect_symbol(const char* symbol);
  const Token& expect_word(const std::string& what);  // any word
  void expect_line_end();
  // A finite number; `what` names it in the message.
  double expect_number(const std::string& what);

 private:
  std::vector<Token> tokens_;
  size_t position_ = 0;
  std::string path_;
};

}  // namespace flcgen::interop
