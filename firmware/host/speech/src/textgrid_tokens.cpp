// The TextGrid reader's lexer and value reader (textgrid_tokens.hpp).
#include "textgrid_tokens.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <utility>

#include "utf8.hpp"

namespace mien::speech::textgrid_detail {

namespace {

// In the long format a string that swallowed the next "label =" lines lost
// its closing quote (Praat strings may span lines, but not like this).
bool looks_unterminated(const std::string& s) {
  static const char* const kLabels[] = {"xmin =", "xmax =", "text =", "intervals [", "intervals:", "item [",
                                        "name =", "class =", "number =", "mark =", "points ["};
  std::size_t pos = s.find('\n');
  while (pos != std::string::npos) {
    std::size_t a = pos + 1;
    while (a < s.size() && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
    for (const char* label : kLabels) {
      if (s.compare(a, std::strlen(label), label) == 0) return true;
    }
    pos = s.find('\n', a);
  }
  return false;
}

}  // namespace

Expected<Token> Lexer::next() {
  skip_space_and_comments();
  Token t;
  t.line = line_;
  t.column = column_here();
  if (i_ >= s_.size()) {
    t.kind = Tok::end;
    return t;
  }
  const char c = s_[i_];
  if (c == '"') {
    t.kind = Tok::string;
    ++i_;
    while (true) {
      if (i_ >= s_.size()) return err(t, "unterminated string (missing closing \")");
      const char d = s_[i_++];
      if (d == '"') {
        if (i_ < s_.size() && s_[i_] == '"') {  // "" is an escaped quote
          t.text.push_back('"');
          ++i_;
          continue;
        }
        break;
      }
      if (d == '\n') {
        ++line_;
        line_start_ = i_;
      }
      t.text.push_back(d);
    }
    return t;
  }
  if (c == '<') {
    t.kind = Tok::flag;
    while (i_ < s_.size() && !is_space(s_[i_])) t.text.push_back(s_[i_++]);
    return t;
  }
  t.kind = Tok::word;
  while (i_ < s_.size() && !is_space(s_[i_]) && s_[i_] != '"') t.text.push_back(s_[i_++]);
  return t;
}

void Lexer::skip_space_and_comments() {
  while (i_ < s_.size()) {
    const char c = s_[i_];
    if (c == '\n') {
      ++line_;
      ++i_;
      line_start_ = i_;
    } else if (is_space(c)) {
      ++i_;
    } else if (c == '!') {  // Praat comment (short format) up to the end of the line
      while (i_ < s_.size() && s_[i_] != '\n') ++i_;
    } else {
      break;
    }
  }
}

std::size_t Lexer::column_here() const {
  std::size_t col = 1;
  for (std::size_t k = line_start_; k < i_ && k < s_.size(); ++k)
    if ((static_cast<unsigned char>(s_[k]) & 0xC0u) != 0x80u) ++col;
  return col;
}

bool parse_number(const std::string& s, double& out) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last && std::isfinite(out);
}

Expected<Token> Reader::value(const char* what) {
  bool after_eq = false;
  while (true) {
    Expected<Token> r = lex_.next();
    if (!r) return r;
    Token t = std::move(r).value();
    last_ = t;
    if (t.kind == Tok::end) return err(t, std::string("unexpected end of file (expected ") + what + ")");
    if (t.kind == Tok::string && long_ && looks_unterminated(t.text)) {
      return err(t, "unterminated string (missing closing \")");
    }
    if (t.kind != Tok::word || !long_ || after_eq) return t;
    if (t.text == "=") {
      after_eq = true;
      continue;
    }
    double ignored = 0.0;
    if (parse_number(t.text, ignored)) return t;  // a bare value without a label
    // Otherwise a label ("xmin", "item", "[1]:", "intervals:") - skip it.
  }
}

Expected<double> Reader::number(const char* what, Token* at) {
  Expected<Token> r = value(what);
  if (!r) return r.error();
  if (at != nullptr) *at = *r;
  double v = 0.0;
  if (r->kind != Tok::word || !parse_number(r->text, v)) {
    return err(*r, std::string("malformed number for ") + what + ": '" + r->text + "'" +
                       (r->text.find(',') != std::string::npos ? "; the decimal separator is a point" : ""));
  }
  return v;
}

Expected<std::size_t> Reader::count(const char* what) {
  Token at;
  Expected<double> r = number(what, &at);
  if (!r) return r.error();
  const double v = *r;
  if (v < 0.0 || v != std::floor(v) || v > 1e8) {
    return err(at, std::string("malformed count for ") + what + ": " + std::to_string(v));
  }
  return static_cast<std::size_t>(v);
}

Expected<Token> Reader::string(const char* what) {
  Expected<Token> r = value(what);
  if (!r) return r;
  if (r->kind != Tok::string) {
    return err(*r, std::string("expected a quoted string for ") + what + ", got '" + r->text + "'");
  }
  return r;
}

Expected<Token> Reader::flag(const char* what) {
  Expected<Token> r = value(what);
  if (!r) return r;
  if (r->kind != Tok::flag) return err(*r, std::string("expected ") + what + ", got '" + r->text + "'");
  return r;
}

std::string from_utf16(std::string_view s, bool big_endian) {
  std::string out;
  out.reserve(s.size() / 2);
  auto unit = [&](std::size_t k) -> char32_t {
    const auto b0 = static_cast<unsigned char>(s[k]);
    const auto b1 = static_cast<unsigned char>(s[k + 1]);
    return big_endian ? static_cast<char32_t>((b0 << 8) | b1) : static_cast<char32_t>((b1 << 8) | b0);
  };
  for (std::size_t k = 2; k + 1 < s.size(); k += 2) {
    char32_t c = unit(k);
    if (c >= 0xD800 && c <= 0xDBFF && k + 3 < s.size()) {
      const char32_t lo = unit(k + 2);
      if (lo >= 0xDC00 && lo <= 0xDFFF) {
        c = 0x10000 + ((c - 0xD800) << 10) + (lo - 0xDC00);
        k += 2;
      }
    }
    detail::append_utf8(out, c);
  }
  return out;
}

}  // namespace mien::speech::textgrid_detail
