// JSON with positions (json_reader.hpp): nlohmann-json's SAX parser over a
// counting input adapter; the handler builds the tree and places each value.
#include "mien/speech/json_reader.hpp"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

namespace mien::speech {
namespace {

using nlohmann::json;

bool continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0u) == 0x80u; }

// What the lexer has read: bytes, and where each line starts, so a byte
// offset up to there has a line and a column (in characters).
class Counter {
 public:
  Counter(std::string_view text, Position first) : text_(text), first_(first) {}
  void read(std::size_t i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
    read_ = i + 1;
  }
  std::size_t bytes_read() const { return read_; }
  Position at(std::size_t offset) const {
    const auto next = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    const std::size_t line = static_cast<std::size_t>(next - line_starts_.begin()) - 1;
    int column = line == 0 ? first_.column : 1;
    for (std::size_t k = line_starts_[line]; k < offset && k < text_.size(); ++k)
      if (!continuation(text_[k])) ++column;
    return {first_.line + static_cast<int>(line), column};
  }

 private:
  std::string_view text_;
  Position first_;
  std::vector<std::size_t> line_starts_{0};
  std::size_t read_ = 0;
};

// The input adapter: nlohmann reads a char-sized iterator range one
// character at a time; each step is counted.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(std::string_view text, std::size_t i, Counter* counter) : text_(text), i_(i), counter_(counter) {}
  reference operator*() const { return text_[i_]; }
  CountingIterator& operator++() {
    counter_->read(i_);
    ++i_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const CountingIterator& o) const { return i_ == o.i_; }
  bool operator!=(const CountingIterator& o) const { return i_ != o.i_; }

 private:
  std::string_view text_;
  std::size_t i_;
  Counter* counter_;
};

constexpr std::size_t kMaxDepth = 64;

// The SAX handler. Events come once their token is read; a token starts
// at the first character after the previous one that is not blank, ','
// or ':' (those separate tokens and give no event).
class Builder {
 public:
  Builder(std::string_view text, const Counter& counter) : text_(text), counter_(counter) {}

  bool null() { return leaf(JsonNode::Kind::null, end_of_word()); }
  bool boolean(bool b) {
    JsonNode n;
    n.kind = JsonNode::Kind::boolean;
    n.boolean = b;
    return add(std::move(n), end_of_word());
  }
  bool number_integer(json::number_integer_t v) { return number(static_cast<double>(v), true); }
  bool number_unsigned(json::number_unsigned_t v) { return number(static_cast<double>(v), true); }
  bool number_float(json::number_float_t v, const std::string&) { return number(v, false); }
  bool string(std::string& s) {
    JsonNode n;
    n.kind = JsonNode::Kind::string;
    n.text = std::move(s);
    return add(std::move(n), counter_.bytes_read());  // the closing quote is the last character read
  }
  bool binary(json::binary_t&) { return false; }  // never from JSON text
  bool start_object(std::size_t) { return open(JsonNode::Kind::object); }
  bool start_array(std::size_t) { return open(JsonNode::Kind::array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    const std::size_t start = token_start();
    cursor_ = counter_.bytes_read();
    Frame& f = stack_.back();
    if (!f.seen.insert(k).second)
      return fail(start, "\"" + k + "\" appears twice in this object; keep one");
    f.node.keys.push_back(std::move(k));
    f.node.key_at.push_back(counter_.at(start));
    after_key_ = true;
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& ex);

  bool failed() const { return failed_; }
  Diagnostic error() const { return error_; }
  JsonNode take() { return std::move(root_); }

 private:
  struct Frame {
    JsonNode node;
    std::set<std::string> seen;  // an object's keys
  };

  std::size_t token_start() const {
    std::size_t i = cursor_;
    while (i < text_.size() && std::string_view(" \t\r\n,:").find(text_[i]) != std::string_view::npos) ++i;
    return i;
  }
  // true, false, null: read to their last letter.
  std::size_t end_of_word() const { return counter_.bytes_read(); }
  bool leaf(JsonNode::Kind kind, std::size_t end) {
    JsonNode n;
    n.kind = kind;
    return add(std::move(n), end);
  }
  bool number(double v, bool integer) {
    // The lexer reads one character past a number (and puts it back): the
    // number ends where its characters do.
    std::size_t end = token_start();
    while (end < text_.size() && std::string_view("+-.eE0123456789").find(text_[end]) != std::string_view::npos) ++end;
    JsonNode n;
    n.kind = JsonNode::Kind::number;
    n.number = v;
    n.integer = integer;
    return add(std::move(n), end);
  }
  // A value whose token starts at the cursor and ends at `end`.
  bool add(JsonNode n, std::size_t end) {
    n.at = counter_.at(token_start());
    return attach(std::move(n), end);
  }
  bool attach(JsonNode n, std::size_t end) {
    cursor_ = end;
    after_key_ = false;
    if (stack_.empty()) {
      root_ = std::move(n);
      done_ = true;
    } else if (stack_.back().node.kind == JsonNode::Kind::array) {
      stack_.back().node.items.push_back(std::move(n));
    } else {
      stack_.back().node.values.push_back(std::move(n));
    }
    return true;
  }
  bool open(JsonNode::Kind kind) {
    const std::size_t start = token_start();
    if (stack_.size() >= kMaxDepth)
      return fail(start, "JSON nested more than " + std::to_string(kMaxDepth) + " levels deep");
    Frame f;
    f.node.kind = kind;
    f.node.at = counter_.at(start);
    stack_.push_back(std::move(f));
    cursor_ = counter_.bytes_read();
    after_key_ = false;
    return true;
  }
  bool close() {
    JsonNode n = std::move(stack_.back().node);  // placed at its opening bracket
    stack_.pop_back();
    return attach(std::move(n), counter_.bytes_read());
  }
  bool fail(std::size_t offset, std::string message) {
    failed_ = true;
    error_ = Diagnostic{counter_.at(offset), std::move(message)};
    return false;
  }

  std::string_view text_;
  const Counter& counter_;
  std::vector<Frame> stack_;
  JsonNode root_;
  std::size_t cursor_ = 0;
  bool after_key_ = false;
  bool done_ = false;
  bool failed_ = false;
  Diagnostic error_;
};

// What the parser stopped at, in words.
std::string found_at(std::string_view text, std::size_t at) {
  if (at >= text.size()) return "the end of the text";
  std::size_t n = 1;
  while (at + n < text.size() && continuation(text[at + n])) ++n;
  return "'" + std::string(text.substr(at, n)) + "'";
}

bool Builder::parse_error(std::size_t position, const std::string& last_token, const json::exception& ex) {
  // position: bytes the lexer read, the one it stopped at included. The
  // token it could not take starts after the last one taken and the
  // separator the parser accepted after it, if any (its own token string
  // is not reliable for this).
  std::size_t at = std::min(position > 0 ? position - 1 : 0, text_.size());
  const auto blank = [&](std::size_t i) {
    while (i < text_.size() && std::string_view(" \t\r\n").find(text_[i]) != std::string_view::npos) ++i;
    return i;
  };
  std::size_t start = blank(cursor_);
  if (start < at && (text_[start] == ',' || text_[start] == ':')) start = blank(start + 1);
  if (start <= at) at = start;
  static_cast<void>(last_token);
  std::size_t back = at;
  while (back > 0 && std::string_view(" \t\r\n").find(text_[back - 1]) != std::string_view::npos) --back;
  const char prev = back > 0 ? text_[back - 1] : 0;
  const std::string found = found_at(text_, at);
  // nlohmann's own words for a token that is not JSON ("invalid string: ...").
  std::string what = ex.what();
  if (const std::size_t dash = what.find(" - "); dash != std::string::npos) what = what.substr(dash + 3);
  if (const std::size_t last = what.find("; last read"); last != std::string::npos) what = what.substr(0, last);
  const bool lexical = what.rfind("invalid", 0) == 0;
  if (done_ && stack_.empty()) return fail(at, "unexpected text after the JSON value: " + found + " (one JSON value only)");
  if (lexical && what.find("U+000A") != std::string::npos)
    return fail(at, "unterminated string: no closing '\"' before the end of the line");
  if (lexical) return fail(at, what);
  if (at < text_.size() && (text_[at] == ']' || text_[at] == '}') && prev == ',')
    return fail(at, "a comma before " + found + ": remove the last comma (JSON has none there)");
  if (stack_.empty()) return fail(at, "expected a JSON value, found " + found);
  const bool object = stack_.back().node.kind == JsonNode::Kind::object;
  if (object && after_key_ && prev != ':') return fail(at, "expected ':' after the member name, found " + found);
  if (prev == ':' || (!object && (prev == '[' || prev == ',')))
    return fail(at, "expected a JSON value, found " + found);
  if (object && (prev == '{' || prev == ','))
    return fail(at, "expected a quoted member name in an object, found " + found);
  return fail(at, std::string(object ? "expected ',' or '}' in an object" : "expected ',' or ']' in an array") +
                      ", found " + found);
}

}  // namespace

Expected<JsonNode> read_json(std::string_view text, Position first) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark is no character
  Counter counter(text, first);
  Builder builder(text, counter);
  const bool ok = json::sax_parse(CountingIterator(text, 0, &counter), CountingIterator(text, text.size(), &counter),
                                  &builder, json::input_format_t::json, true);
  if (!ok || builder.failed()) {
    if (builder.failed()) return builder.error();
    return Diagnostic{counter.at(counter.bytes_read()), "not JSON"};
  }
  return builder.take();
}

}  // namespace mien::speech
