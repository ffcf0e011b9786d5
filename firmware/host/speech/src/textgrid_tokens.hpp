// The TextGrid reader's tokens (textgrid.cpp reads the file's structure
// with them): the lexer of Praat's text formats (strings with "" escapes
// that may span lines, <flags>, words; ! comments) and the reader that
// walks the values in order, skipping the long format's labels. Positions
// are 1-based lines and columns in code points, for FILE:LINE:COL errors.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "mien/speech/textgrid.hpp"

namespace mien::speech::textgrid_detail {

enum class Tok { string, flag, word, end };

struct Token {
  Tok kind = Tok::end;
  std::string text;
  std::size_t line = 0;
  std::size_t column = 0;  // 1-based, in characters (code points)
};

// line 0: no place in the file; column 0: the line only.
inline Diagnostic err(std::size_t line, std::string message, std::size_t column = 0) {
  return Diagnostic{{static_cast<int>(line), static_cast<int>(column)}, std::move(message)};
}
inline Diagnostic err(const Token& at, std::string message) { return err(at.line, std::move(message), at.column); }

class Lexer {
 public:
  explicit Lexer(std::string_view s) : s_(s) {}

  Expected<Token> next();

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
  void skip_space_and_comments();
  std::size_t column_here() const;
  std::string_view s_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  std::size_t line_start_ = 0;  // byte offset of the current line's start
};

// A whole finite number in s (from_chars: a point, never a comma).
bool parse_number(const std::string& s, double& out);

class Reader {
 public:
  explicit Reader(std::string_view s) : lex_(s) {}

  void set_long(bool v) { long_ = v; }
  const Token& last_token() const { return last_; }

  // Next value token (string, flag, or word holding a number), skipping labels.
  Expected<Token> value(const char* what);
  Expected<double> number(const char* what, Token* at = nullptr);
  Expected<std::size_t> count(const char* what);
  Expected<Token> string(const char* what);
  Expected<Token> flag(const char* what);

  // Peeks whether the next token is a label (long format) without consuming values.
  Lexer& lexer() { return lex_; }

 private:
  Lexer lex_;
  bool long_ = true;
  Token last_;
};

// UTF-16 with its byte-order mark (s starts with it) as UTF-8.
std::string from_utf16(std::string_view s, bool big_endian);

}  // namespace mien::speech::textgrid_detail
