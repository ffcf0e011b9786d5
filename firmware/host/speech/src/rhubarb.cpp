// Rhubarb Lip Sync cues (rhubarb.hpp). JSON through json_reader.hpp
// (nlohmann-json with the line and column of every value); TSV by hand.
#include "mien/speech/rhubarb.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

#include "file_io.hpp"
#include "mien/speech/json_reader.hpp"

namespace mien::speech {
namespace {

struct Pos {
  std::size_t line = 1, column = 1;
};

Diagnostic err(Pos at, std::string message) {
  return Diagnostic{{static_cast<int>(at.line), static_cast<int>(at.column)}, std::move(message)};
}
Pos pos(Position p) { return {static_cast<std::size_t>(p.line), static_cast<std::size_t>(p.column)}; }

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

}  // namespace

Expected<std::vector<Segment>> rhubarb_cues(const JsonNode& doc_node) {
  const JsonNode* doc = &doc_node;
  using K = JsonNode::Kind;
  if (doc->kind != K::object) return err(pos(doc->at), "expected a JSON object with \"mouthCues\"");
  const JsonNode* cues = doc->member("mouthCues");
  if (cues == nullptr) return err(pos(doc->at), "no \"mouthCues\" in this JSON (is it Rhubarb's output?)");
  if (cues->kind != K::array) return err(pos(cues->at), "\"mouthCues\" must be an array");
  std::vector<Cue> out;
  for (const JsonNode& c : cues->items) {
    const Pos at = pos(c.at);
    if (c.kind != K::object) return err(at, "a mouth cue must be an object {start, end, value}");
    const JsonNode* start = c.member("start");
    const JsonNode* end = c.member("end");
    const JsonNode* value = c.member("value");
    for (const auto& [name, member] : {std::pair{"start", start}, std::pair{"end", end}}) {
      if (member == nullptr) return err(at, std::string("this mouth cue has no \"") + name + "\"");
      if (member->kind != K::number)
        return err(pos(member->at), std::string("\"") + name + "\" must be seconds, a number without quotes");
    }
    if (value == nullptr) return err(at, "this mouth cue has no \"value\"");
    if (value->kind != K::string) return err(pos(value->at), "\"value\" must be a shape letter such as \"A\"");
    Expected<Viseme> v = shape_at(value->text, pos(value->at));
    if (!v) return v.error();
    out.push_back({start->number, end->number, *v, value->text, at});
  }
  return to_segments(out, pos(cues->at));
}

namespace {

Expected<std::vector<Segment>> parse_json(std::string_view text) {
  Expected<JsonNode> doc = read_json(text);
  if (!doc) return doc.error();
  return rhubarb_cues(*doc);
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
