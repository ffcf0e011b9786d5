// Rhubarb Lip Sync cues (rhubarb.hpp). The JSON reader is the small subset
// of JSON Rhubarb writes (objects, arrays, strings, numbers, true/false/null),
// complete enough to report any malformed input with its line and column.
#include "mien/speech/rhubarb.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "file_io.hpp"

namespace mien::speech {
namespace {

struct Pos {
  std::size_t line = 1, column = 1;
};

Diagnostic err(Pos at, std::string message) {
  return Diagnostic{{static_cast<int>(at.line), static_cast<int>(at.column)}, std::move(message)};
}

struct Json {
  enum class Kind { null, boolean, number, string, array, object } kind = Kind::null;
  Pos at;
  double number = 0;
  std::string text;
  std::vector<Json> items;          // array
  // object, in file order: keys[i] names values[i] (two vectors: a pair
  // would need Json complete here; a vector of it does not)
  std::vector<std::string> keys;
  std::vector<Json> values;

  const Json* member(std::string_view name) const {
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == name) return &values[i];
    return nullptr;
  }
};

class JsonReader {
 public:
  explicit JsonReader(std::string_view s) : s_(s) {}

  Expected<Json> document() {
    Expected<Json> v = value(0);
    if (!v) return v;
    skip_space();
    if (i_ < s_.size()) return err(pos(), "unexpected text after the JSON value");
    return v;
  }

 private:
  static constexpr int kMaxDepth = 64;

  Pos pos() const {
    Pos p;
    p.line = line_;
    for (std::size_t k = line_start_; k < i_ && k < s_.size(); ++k)
      if ((static_cast<unsigned char>(s_[k]) & 0xC0u) != 0x80u) ++p.column;
    return p;
  }
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r' || s_[i_] == '\n')) {
      if (s_[i_] == '\n') {
        ++line_;
        line_start_ = i_ + 1;
      }
      ++i_;
    }
  }

  Expected<Json> value(int depth) {
    skip_space();
    Json v;
    v.at = pos();
    if (depth > kMaxDepth) return err(v.at, "JSON nested too deeply");
    if (i_ >= s_.size()) return err(v.at, "unexpected end of file (expected a JSON value)");
    const char c = s_[i_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') {
      Expected<std::string> t = string();
      if (!t) return t.error();
      v.kind = Json::Kind::string;
      v.text = std::move(*t);
      return v;
    }
    for (const char* word : {"true", "false", "null"}) {
      const std::string_view w(word);
      if (s_.substr(i_, w.size()) == w) {
        i_ += w.size();
        v.kind = w == "null" ? Json::Kind::null : Json::Kind::boolean;
        return v;
      }
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t end = i_;
      while (end < s_.size() && (std::string_view("+-.eE").find(s_[end]) != std::string_view::npos ||
                                 (s_[end] >= '0' && s_[end] <= '9')))
        ++end;
      double d = 0;
      const auto [ptr, ec] = std::from_chars(s_.data() + i_, s_.data() + end, d);
      if (ec != std::errc() || ptr != s_.data() + end || !std::isfinite(d))
        return err(v.at, "malformed number '" + std::string(s_.substr(i_, end - i_)) + "'");
      i_ = end;
      v.kind = Json::Kind::number;
      v.number = d;
      return v;
    }
    return err(v.at, std::string("unexpected '") + c + "' (expected a JSON value)");
  }

  Expected<std::string> string() {
    const Pos at = pos();
    ++i_;  // "
    std::string out;
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c == '\n') return err(at, "unterminated string (missing closing \")");
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      switch (e) {
        case '"': case '\\': case '/': out.push_back(e); break;
        case 'b': out.push_back('\b'); break;
        case 'f': out.push_back('\f'); break;
        case 'n': out.push_back('\n'); break;
        case 'r': out.push_back('\r'); break;
        case 't': out.push_back('\t'); break;
        case 'u':
          // Kept as written: cue values and keys are ASCII; file names in the
          // metadata are not used.
          out += "\\u";
          break;
        default: return err(pos(), std::string("unknown escape '\\") + e + "' in a string");
      }
    }
    return err(at, "unterminated string (missing closing \")");
  }

  Expected<Json> array(int depth) {
    Json v;
    v.kind = Json::Kind::array;
    v.at = pos();
    ++i_;
    skip_space();
    if (i_ < s_.size() && s_[i_] == ']') {
      ++i_;
      return v;
    }
    while (true) {
      Expected<Json> item = value(depth + 1);
      if (!item) return item;
      v.items.push_back(std::move(*item));
      skip_space();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        skip_space();
        if (i_ < s_.size() && s_[i_] == ']') return err(pos(), "a comma before ']': remove the last comma (JSON has none there)");
        continue;
      }
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        return v;
      }
      return err(pos(), "expected ',' or ']' in an array");
    }
  }

  Expected<Json> object(int depth) {
    Json v;
    v.kind = Json::Kind::object;
    v.at = pos();
    ++i_;
    skip_space();
    if (i_ < s_.size() && s_[i_] == '}') {
      ++i_;
      return v;
    }
    while (true) {
      skip_space();
      if (i_ >= s_.size() || s_[i_] != '"') return err(pos(), "expected a quoted member name in an object");
      const Pos key_at = pos();
      Expected<std::string> key = string();
      if (!key) return key.error();
      if (v.member(*key) != nullptr) return err(key_at, "\"" + *key + "\" appears twice in this object; keep one");
      skip_space();
      if (i_ >= s_.size() || s_[i_] != ':') return err(pos(), "expected ':' after the member name");
      ++i_;
      Expected<Json> item = value(depth + 1);
      if (!item) return item;
      v.keys.push_back(std::move(*key));
      v.values.push_back(std::move(*item));
      skip_space();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == '}') {
        ++i_;
        return v;
      }
      return err(pos(), "expected ',' or '}' in an object");
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  std::size_t line_start_ = 0;
};

struct Cue {
  double start, end;
  Viseme viseme;
  std::string shape;
  Pos at;
};

// Cues -> contiguous segments (gaps and X are pauses; consecutive pauses merge).
Expected<std::vector<Segment>> to_segments(const std::vector<Cue>& cues, Pos end_of_file) {
  if (cues.empty()) return err(end_of_file, "no mouth cues");
  std::vector<Segment> out;
  const auto push = [&](double a, double b, Viseme v, const std::string& shape) {
    if (b <= a) return;
    if (v == Viseme::sil && !out.empty() && out.back().viseme == Viseme::sil) {
      out.back().end_s = b;
      return;
    }
    Segment s;
    s.start_s = a;
    s.end_s = b;
    s.viseme = v;
    s.phoneme = v == Viseme::sil ? "_" : shape;
    out.push_back(std::move(s));
  };
  double prev_end = cues.front().start;
  for (const Cue& c : cues) {
    constexpr double kEps = 1e-9;
    // A mouth shape is a sound's: held for seconds only at rest (X).
    constexpr double kLongestShape = 10;  // s
    if (c.viseme != Viseme::sil && c.end - c.start > kLongestShape) {
      char message[160];
      std::snprintf(message, sizeof message,
                    " cue lasts %g s; cue times are in seconds: if these are milliseconds, did you mean %g to %g?",
                    c.end - c.start, c.start / 1000, c.end / 1000);
      return err(c.at, "this " + c.shape + message);
    }
    if (c.start < 0) return err(c.at, "a cue starts before 0 s");
    if (c.end < c.start) return err(c.at, "this cue ends before it starts");
    if (c.start < prev_end - kEps) return err(c.at, "this cue starts before the previous one ends");
    if (c.start > prev_end + kEps) push(prev_end, c.start, Viseme::sil, "X");
    push(c.start, c.end, c.viseme, c.shape);
    prev_end = c.end;
  }
  if (out.empty()) return err(cues.front().at, "the mouth cues last no time");
  return out;
}

Expected<Viseme> shape_at(const std::string& shape, Pos at) {
  if (const auto v = rhubarb_viseme(shape)) return *v;
  return err(at, "unknown Rhubarb mouth shape \"" + shape + "\" (expected one of A B C D E F G H X)");
}

Expected<std::vector<Segment>> parse_json(std::string_view text) {
  JsonReader reader(text);
  Expected<Json> doc = reader.document();
  if (!doc) return doc.error();
  if (doc->kind != Json::Kind::object) return err(doc->at, "expected a JSON object with \"mouthCues\"");
  const Json* cues = doc->member("mouthCues");
  if (cues == nullptr) return err(doc->at, "no \"mouthCues\" in this JSON (is it Rhubarb's output?)");
  if (cues->kind != Json::Kind::array) return err(cues->at, "\"mouthCues\" must be an array");
  std::vector<Cue> out;
  for (const Json& c : cues->items) {
    if (c.kind != Json::Kind::object) return err(c.at, "a mouth cue must be an object {start, end, value}");
    const Json* start = c.member("start");
    const Json* end = c.member("end");
    const Json* value = c.member("value");
    for (const auto& [name, member] : {std::pair{"start", start}, std::pair{"end", end}}) {
      if (member == nullptr) return err(c.at, std::string("this mouth cue has no \"") + name + "\"");
      if (member->kind != Json::Kind::number)
        return err(member->at, std::string("\"") + name + "\" must be seconds, a number without quotes");
    }
    if (value == nullptr) return err(c.at, "this mouth cue has no \"value\"");
    if (value->kind != Json::Kind::string) return err(value->at, "\"value\" must be a shape letter such as \"A\"");
    Expected<Viseme> v = shape_at(value->text, value->at);
    if (!v) return v.error();
    out.push_back({start->number, end->number, *v, value->text, c.at});
  }
  return to_segments(out, cues->at);
}

Expected<std::vector<Segment>> parse_tsv(std::string_view text) {
  std::vector<Cue> cues;
  std::size_t line = 0;
  std::size_t pos = 0;
  Pos last_at;
  bool have_last = false;
  double last_time = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view l = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (l.find_first_not_of(" \t") == std::string_view::npos) continue;
    const std::size_t tab = l.find('\t');
    const Pos at{line, 1};
    if (tab == std::string_view::npos)
      return err(at, "expected SECONDS<TAB>SHAPE (Rhubarb's TSV), got '" + std::string(l) + "'");
    double t = 0;
    const auto [ptr, ec] = std::from_chars(l.data(), l.data() + tab, t);
    if (ec != std::errc() || ptr != l.data() + tab || !std::isfinite(t))
      return err(at, "malformed time '" + std::string(l.substr(0, tab)) + "' (seconds expected)");
    std::string shape(l.substr(tab + 1));
    while (!shape.empty() && (shape.back() == ' ' || shape.back() == '\t')) shape.pop_back();
    const Pos shape_pos{line, tab + 2};
    Expected<Viseme> v = shape_at(shape, shape_pos);
    if (!v) return v.error();
    if (have_last && t < last_time) return err(at, "this cue starts before the previous one");
    if (!cues.empty()) cues.back().end = t;
    cues.push_back({t, t, *v, shape, at});
    last_at = at;
    have_last = true;
    last_time = t;
  }
  // The last line marks the end of the recording: not a cue of its own.
  if (cues.size() < 2) return err(have_last ? last_at : Pos{line + 1, 1}, "no mouth cues (at least two lines: the last marks the end)");
  cues.pop_back();
  return to_segments(cues, last_at);
}

}  // namespace

std::optional<Viseme> rhubarb_viseme(std::string_view shape) noexcept {
  if (shape.size() != 1) return std::nullopt;
  switch (shape[0]) {
    case 'A': return Viseme::PP;
    case 'B': return Viseme::SS;
    case 'C': return Viseme::E;
    case 'D': return Viseme::aa;
    case 'E': return Viseme::oh;
    case 'F': return Viseme::ou;
    case 'G': return Viseme::FF;
    case 'H': return Viseme::nn;
    case 'X': return Viseme::sil;
    default: return std::nullopt;
  }
}

Expected<std::vector<Segment>> parse_rhubarb(std::string_view text, RhubarbFormat format) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return format == RhubarbFormat::json ? parse_json(text) : parse_tsv(text);
}

Expected<std::vector<Segment>> read_rhubarb(const std::string& path) {
  std::string text, why;
  if (!detail::read_whole_file(path, text, why)) {
    return Diagnostic::unplaced(path + ": " + why);
  }
  std::string_view view = text;
  if (view.substr(0, 3) == "\xEF\xBB\xBF") view.remove_prefix(3);
  const std::size_t first = view.find_first_not_of(" \t\r\n");
  const bool json = first != std::string_view::npos && view[first] == '{';
  return parse_rhubarb(view, json ? RhubarbFormat::json : RhubarbFormat::tsv);
}

}  // namespace mien::speech
