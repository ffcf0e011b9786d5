// Marks from another TTS (marks.hpp): Polly speech marks and Rhubarb cue
// lists to a timeline, and the client's clock to the session's ticks.
#include "mien/live/marks.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "mien/did_you_mean.hpp"
#include "mien/speech/rhubarb.hpp"

namespace mien::live {
namespace {

using speech::JsonNode;
using K = JsonNode::Kind;

constexpr double kLastVisemeS = 0.15;  // a last viseme that is not sil: about one phone
constexpr double kTailS = 0.3;         // the pause after the marks, for the lips to close
constexpr double kSentencePauseS = 0.3;  // a word's end at a pause of this or more (auto signals' sentence end)
constexpr double kLongestMarksMs = 600000;  // 10 minutes: far beyond what the session queues (about 20 s)

Diagnostic at(const JsonNode& n, std::string message) { return Diagnostic{n.at, std::move(message)}; }

struct PollyMark {
  double time_s;
  std::string type, value;
  const JsonNode* node;  // for positions
};

Expected<PollyMark> polly_mark(const JsonNode& m) {
  if (m.kind != K::object)
    return at(m, "a speech mark is an object {\"time\": ms, \"type\": \"word\" | \"viseme\" | \"sentence\", \"value\": ...}");
  const JsonNode* time = m.member("time");
  const JsonNode* type = m.member("type");
  const JsonNode* value = m.member("value");
  if (time == nullptr) return at(m, "this speech mark has no \"time\" (milliseconds from the audio's start)");
  if (time->kind != K::number || time->number < 0)
    return at(*time, "\"time\" is milliseconds from the audio's start, a number >= 0 without quotes");
  if (time->number > kLongestMarksMs)
    return at(*time, "\"time\" is milliseconds from the audio's start: at most 600000 (10 minutes)");
  if (type == nullptr) return at(m, "this speech mark has no \"type\" (\"word\", \"viseme\" or \"sentence\")");
  if (type->kind != K::string) return at(*type, "\"type\" is a string: \"word\", \"viseme\" or \"sentence\"");
  static const std::vector<std::string> kTypes = {"word", "viseme", "sentence", "ssml"};
  if (std::find(kTypes.begin(), kTypes.end(), type->text) == kTypes.end())
    return at(*type, "unknown speech mark type '" + type->text + "'" + did_you_mean(type->text, kTypes));
  if (value == nullptr) return at(m, "this speech mark has no \"value\"");
  if (value->kind != K::string) return at(*value, "\"value\" is a string (a word, a viseme, a sentence)");
  return PollyMark{time->number / 1000.0, type->text, value->text, &m};
}

// The marks of a JSON array, or of NDJSON text (positions in the text).
Expected<std::vector<PollyMark>> polly_marks(const JsonNode& marks, std::vector<JsonNode>& lines) {
  std::vector<const JsonNode*> nodes;
  if (marks.kind == K::array) {
    for (const JsonNode& m : marks.items) nodes.push_back(&m);
  } else {
    const std::string_view text = marks.text;
    std::size_t from = 0;
    for (int line = 1; from < text.size(); ++line) {
      std::size_t eol = text.find('\n', from);
      if (eol == std::string_view::npos) eol = text.size();
      const std::string_view l = text.substr(from, eol - from);
      from = eol + 1;
      if (l.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      Expected<JsonNode> n = speech::read_json(l, {line, 1});
      if (!n) return n.error();
      lines.push_back(std::move(*n));
    }
    for (const JsonNode& m : lines) nodes.push_back(&m);
  }
  std::vector<PollyMark> out;
  for (const JsonNode* n : nodes) {
    Expected<PollyMark> m = polly_mark(*n);
    if (!m) return m.error();
    if (!out.empty() && m->time_s < out.back().time_s)
      return at(*n->member("time"), "this mark's time (" + std::to_string(std::lround(m->time_s * 1000)) +
                                        " ms) is before the previous one's (" +
                                        std::to_string(std::lround(out.back().time_s * 1000)) +
                                        " ms): marks are in time order, as Polly writes them");
    out.push_back(std::move(*m));
  }
  if (out.empty()) return at(marks, "no speech marks");
  return out;
}

// Each viseme lasts until the next; a pause from 0 to the first, and after the last.
Expected<std::vector<speech::Segment>> polly_segments(const std::vector<PollyMark>& marks) {
  std::vector<speech::Segment> out;
  const auto push = [&](double a, double b, Viseme v, bool reduced) {
    if (b <= a) return;
    if (v == Viseme::sil && !out.empty() && out.back().is_pause()) {
      out.back().end_s = b;
      return;
    }
    speech::Segment s;
    s.start_s = a;
    s.end_s = b;
    s.viseme = v;
    s.reduced = reduced;
    s.phoneme = v == Viseme::sil ? "_" : std::string(kVisemeNames[index(v)]);
    out.push_back(std::move(s));
  };
  std::vector<const PollyMark*> visemes;
  for (const PollyMark& m : marks)
    if (m.type == "viseme") visemes.push_back(&m);
  if (visemes.empty()) return at(*marks.front().node, "no viseme marks: ask Polly for SpeechMarkTypes [\"viseme\", \"word\"]");
  push(0, visemes.front()->time_s, Viseme::sil, false);
  for (std::size_t i = 0; i < visemes.size(); ++i) {
    bool reduced = false;
    const std::optional<Viseme> v = polly_viseme(visemes[i]->value, reduced);
    if (!v)
      return at(*visemes[i]->node->member("value"),
                "unknown Polly viseme \"" + visemes[i]->value + "\" (one of sil p t S T f k i r s u @ a e E o O l)");
    const double end = i + 1 < visemes.size() ? visemes[i + 1]->time_s : visemes[i]->time_s + (*v == Viseme::sil ? 0 : kLastVisemeS);
    push(visemes[i]->time_s, end, *v, reduced);
  }
  push(out.empty() ? 0 : out.back().end_s, (out.empty() ? 0 : out.back().end_s) + kTailS, Viseme::sil, false);
  return out;
}

// Words: each until the next word or a pause; a sentence mark's
// punctuation on the last word before the next sentence.
std::vector<MarkWord> polly_words(const std::vector<PollyMark>& marks, const std::vector<speech::Segment>& segments) {
  std::vector<MarkWord> words;
  char punctuation = 0;  // the open sentence's
  const auto close_sentence = [&] {
    if (!words.empty() && punctuation != 0) words.back().punctuation = punctuation;
    punctuation = 0;
  };
  for (const PollyMark& m : marks) {
    if (m.type == "sentence") {
      close_sentence();
      const std::size_t last = m.value.find_last_not_of(" \t\r\n\"')");
      const char p = last == std::string::npos ? 0 : m.value[last];
      punctuation = p == '.' || p == '?' || p == '!' ? p : 0;
    } else if (m.type == "word") {
      MarkWord w;
      w.start_s = w.time_s = m.time_s;
      w.text = m.value;
      w.index = words.size();
      words.push_back(std::move(w));
    }
  }
  close_sentence();
  const double speech_end = segments.empty() ? 0 : segments.back().start_s;
  for (std::size_t i = 0; i < words.size(); ++i) {
    double end = i + 1 < words.size() ? words[i + 1].start_s : speech_end;
    for (const speech::Segment& s : segments)
      if (s.is_pause() && s.start_s > words[i].start_s && s.start_s < end && s.duration_s() >= kSentencePauseS) end = s.start_s;
    words[i].end_s = std::max(end, words[i].start_s);
  }
  return words;
}

bool looks_like_rhubarb(const JsonNode& marks) {
  if (marks.kind == K::object) return true;
  if (marks.kind != K::string) return false;
  const std::size_t first = marks.text.find_first_not_of(" \t\r\n");
  return marks.text.find("\"mouthCues\"") != std::string::npos ||
         (first != std::string::npos && marks.text[first] >= '0' && marks.text[first] <= '9');
}

Expected<MarkTimeline> rhubarb_marks(const JsonNode& marks) {
  Expected<std::vector<speech::Segment>> cues =
      marks.kind == K::object ? speech::rhubarb_cues(marks)
                              : speech::parse_rhubarb(marks.text, marks.text.find('{') != std::string::npos
                                                                      ? speech::RhubarbFormat::json
                                                                      : speech::RhubarbFormat::tsv);
  if (!cues) return cues.error();
  MarkTimeline t;
  t.segments = std::move(*cues);
  if (t.segments.front().start_s > 0) {
    speech::Segment lead;
    lead.end_s = t.segments.front().start_s;
    lead.phoneme = "_";
    t.segments.insert(t.segments.begin(), lead);
  }
  if (!t.segments.back().is_pause()) {
    speech::Segment tail;
    tail.start_s = t.segments.back().end_s;
    tail.end_s = tail.start_s + kTailS;
    tail.phoneme = "_";
    t.segments.push_back(tail);
  }
  return t;
}

}  // namespace

std::optional<Viseme> polly_viseme(std::string_view v, bool& reduced) {
  // Polly's phoneme/viseme tables: p (p b m), t (t d n), S (ʃ ʒ tʃ dʒ),
  // T (θ ð), f (f v), k (k g ŋ h), i (i ɪ j), r (ɹ), s (s z), u (u ʊ w),
  // @ (ə ɚ), a (æ ɑ aɪ aʊ), e (eɪ), E (ɛ ɝ ʌ), o (oʊ), O (ɔ ɔɪ), l (l, en-US).
  reduced = v == "@";
  static constexpr std::pair<std::string_view, Viseme> kMap[] = {
      {"sil", Viseme::sil}, {"p", Viseme::PP}, {"t", Viseme::DD}, {"S", Viseme::CH}, {"T", Viseme::TH},
      {"f", Viseme::FF},    {"k", Viseme::kk}, {"i", Viseme::ih}, {"r", Viseme::RR}, {"s", Viseme::SS},
      {"u", Viseme::ou},    {"@", Viseme::E},  {"a", Viseme::aa}, {"e", Viseme::E},  {"E", Viseme::E},
      {"o", Viseme::oh},    {"O", Viseme::oh}, {"l", Viseme::nn}};
  for (const auto& [name, viseme] : kMap)
    if (v == name) return viseme;
  return std::nullopt;
}

Expected<MarkTimeline> read_marks(const JsonNode& marks, std::string_view format) {
  if (format != "" && format != "polly" && format != "rhubarb")
    return at(marks, "unknown marks format '" + std::string(format) + "'" +
                         did_you_mean(std::string(format), std::vector<std::string>{"polly", "rhubarb"}));
  const bool rhubarb = format.empty() ? looks_like_rhubarb(marks) : format == "rhubarb";
  if (rhubarb) {
    if (marks.kind != K::object && marks.kind != K::string)
      return at(marks, "Rhubarb marks are its JSON ({\"mouthCues\": [...]}, an object or text) or its TSV text");
    Expected<MarkTimeline> t = rhubarb_marks(marks);
    if (t && t->end_s() > kLongestMarksMs / 1000)
      return at(marks, "these cues end at " + std::to_string(std::lround(t->end_s())) + " s: marks last at most 600 s");
    return t;
  }
  if (marks.kind != K::array && marks.kind != K::string)
    return at(marks, "Polly marks are an array of speech marks or their NDJSON text (one {\"time\": ...} a line)");
  std::vector<JsonNode> lines;
  Expected<std::vector<PollyMark>> m = polly_marks(marks, lines);
  if (!m) return m.error();
  Expected<std::vector<speech::Segment>> segments = polly_segments(*m);
  if (!segments) return segments.error();
  MarkTimeline t;
  t.words = polly_words(*m, *segments);
  t.segments = std::move(*segments);
  return t;
}

void drop_before(MarkTimeline& marks, double from_s) {
  std::erase_if(marks.segments, [&](const speech::Segment& s) { return s.end_s <= from_s; });
  if (!marks.segments.empty()) marks.segments.front().start_s = std::max(marks.segments.front().start_s, from_s);
  std::erase_if(marks.words, [&](const MarkWord& w) { return w.start_s < from_s; });
}

Tick ClockMapping::tick_of(double t) const {
  return shown + static_cast<Tick>(std::llround((t - client_s) * tick_hz));
}

MarksPlacement place_marks(Tick audio_start, std::int64_t earliest_q8, std::uint16_t tick_hz) {
  MarksPlacement p;
  p.base = audio_start;
  const std::int64_t behind_q8 = earliest_q8 - static_cast<std::int64_t>(audio_start) * 256;
  if (behind_q8 > 0) p.late_s = static_cast<double>(behind_q8) / (256.0 * tick_hz);
  return p;
}

}  // namespace mien::live
