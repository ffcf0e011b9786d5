// The session's marks and audio_started (docs/live.md, "marks"): marks wait
// for their audio_started, which places them on the tick the output shows
// while the client's audio starts.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mien/compose/auto_signals.hpp"
#include "mien/live/session.hpp"

namespace mien::live {
namespace {

constexpr std::size_t kMaxWaitingMarks = 16;  // marks without their audio_started yet
constexpr std::size_t kKeptStarted = 64;      // ids of started marks, for "started already"
constexpr double kMaxAheadS = 30;             // audio_started's time at most this after its clock
constexpr double kMaxBehindS = 3600;          // ... and at most this before it

std::string seconds_text(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", s);
  return buffer;
}

// The marks' timeline as a script from the audio's start: lip segments
// (Q8 ticks) and the words for the auto signals (a TextGrid's word tier).
void to_script(const MarkTimeline& t, const EngineConfig& config, bool auto_signals, script::Script& s,
               compose::SpeechResult& speech) {
  const std::uint16_t hz = config.tick_hz;
  s.config = config;
  s.auto_signals = auto_signals;
  s.utterances.emplace_back();
  s.utterances.back().kind = script::UtteranceSpec::Kind::textgrid;
  const auto q8 = [&](double v) { return static_cast<std::int32_t>(std::llround(std::max(0.0, v) * hz * 256)); };
  for (const speech::Segment& seg : t.segments) {
    LipSegment ls;
    ls.start = q8(seg.start_s);
    ls.end = q8(seg.end_s);
    ls.viseme = seg.viseme;
    ls.reduced = seg.reduced;
    if (ls.end > ls.start) s.segments.push_back(ls);
  }
  s.last_tick = static_cast<Tick>(std::ceil(t.end_s() * hz));
  compose::ResolvedUtterance u;
  u.spec = &s.utterances.back();
  u.segments = t.segments;
  for (const MarkWord& w : t.words)
    u.textgrid_words.push_back({w.start_s, w.end_s, w.punctuation != 0 ? w.text + w.punctuation : w.text});
  speech.utterances.push_back(std::move(u));
}

}  // namespace

bool Session::waiting_marks(std::size_t n) const {
  return std::any_of(waiting_marks_.begin(), waiting_marks_.end(),
                     [&](const auto& w) { return w.second.request.number == n; });
}

std::optional<RequestError> Session::marks(const Request& r) {
  if (!r.body.contains("marks"))
    return error_at(r, 1, "a marks request needs \"marks\": Polly speech marks or a Rhubarb cue list");
  if (r.id.is_null()) return error_at(r, 1, "a marks request needs an \"id\": its audio_started names it");
  // Read again, with positions: the errors point into the request's line.
  Expected<speech::JsonNode> line = speech::read_json(r.line);
  if (!line) return error_at(r, line.error().at.column, line.error().message);  // a key twice
  const speech::JsonNode* value = line->member("marks");
  if (value == nullptr) return error_at(r, 1, "a marks request needs \"marks\"");
  const auto format = r.body.find("format");
  Expected<MarkTimeline> timeline = read_marks(*value, format == r.body.end() ? "" : format->get<std::string>());
  if (!timeline) {
    RequestError e = error_at(r, timeline.error().at.column, timeline.error().message);
    e.diagnostic.at = timeline.error().at;
    return e;
  }
  const std::string key = r.id.dump();
  if (waiting_marks_.count(key) > 0)
    return error_at(r, column_of_field(r.line, "id"),
                    "marks with the id " + key + " wait for their audio_started already: give these a new id");
  if (waiting_marks_.size() >= kMaxWaitingMarks)
    return error_at(r, 1, std::to_string(kMaxWaitingMarks) +
                              " marks wait for their audio_started: send theirs (or an interrupt) first");
  waiting_marks_[key] = {r, std::move(*timeline)};
  return std::nullopt;
}

std::optional<RequestError> Session::audio_started(const Request& r) {
  const auto name = r.body.find("marks");
  if (name == r.body.end())
    return error_at(r, 1, "an audio_started needs \"marks\": the id of the marks request whose audio starts");
  const auto time = r.body.find("time");
  if (time == r.body.end())
    return error_at(r, 1, "an audio_started needs \"time\": when the audio starts, in seconds on your clock");
  const double t = time->get<double>();
  const auto sent = r.body.find("clock");
  const double clock = sent == r.body.end() ? t : sent->get<double>();
  const std::string key = name->dump();
  const auto waiting = waiting_marks_.find(key);
  if (waiting == waiting_marks_.end()) {
    if (const auto s = started_marks_.find(key); s != started_marks_.end())
      return error_at(r, column_of_field(r.line, "marks"),
                      "the marks " + key + " started already (their audio at tick " + std::to_string(s->second) +
                          "): one audio_started per marks; send the marks again with a new id to play them again");
    return error_at(r, column_of_field(r.line, "marks"),
                    "no marks request with the id " + key + " waits for its audio_started (send the marks first)");
  }
  if (t - clock > kMaxAheadS)
    return error_at(r, column_of_field(r.line, "time"),
                    "'time' is " + seconds_text(t - clock) + " s after 'clock'; both are seconds on your clock, and the "
                    "audio starts at most " + std::to_string(static_cast<int>(kMaxAheadS)) + " s ahead (milliseconds?)");
  if (clock - t > kMaxBehindS)
    return error_at(r, column_of_field(r.line, "time"),
                    "'time' is " + seconds_text(clock - t) + " s before 'clock': both are seconds on your clock "
                    "(the audio started at most an hour ago)");
  const std::uint16_t hz = options_.engine.tick_hz;
  const ClockMapping mapping{shown_now(), clock, hz};
  const Tick audio = mapping.tick_of(t);
  // The lips' earliest start, as a say's: beyond the lip window of every
  // tick evaluated, after the speech queued; from rest (no speech reaches
  // the placement), at the placement itself (EngineCore::segment_admissible:
  // speech from rest has no anticipation before its first segment).
  const Tick placed = now();
  std::int64_t earliest = placed > 0 ? static_cast<std::int64_t>(placed - 1) * 256 + lip_radius_q8_ : 0;
  earliest = std::max<std::int64_t>(earliest, speech_end_q8_);
  if (placed > 0)
    earliest = std::min(earliest, std::max({static_cast<std::int64_t>(placed) * 256,
                                            static_cast<std::int64_t>(speech_end_q8_), quiet_q8_}));
  const MarksPlacement p = place_marks(audio, earliest, hz);
  MarkTimeline timeline = std::move(waiting->second.timeline);
  const Request request = std::move(waiting->second.request);
  waiting_marks_.erase(waiting);
  const double lead = static_cast<double>(options_.output_delay_ticks()) / hz + static_cast<double>(lip_radius_q8_) / (256.0 * hz);
  if (p.late_s > 0) {
    drop_before(timeline, p.late_s);
    const bool any = std::any_of(timeline.segments.begin(), timeline.segments.end(),
                                 [](const speech::Segment& s) { return !s.is_pause(); });
    if (!any)
      return error_at(r, column_of_field(r.line, "time"),
                      "the marks' audio is over by the first tick the face can show (" + seconds_text(p.late_s) +
                          " s into them): send audio_started with 'clock' at least " + seconds_text(lead) +
                          " s before 'time'");
    Json w = make_event("warning", r.id);
    w["request"] = r.number;
    w["message"] = "request " + std::to_string(r.number) + ": line 1:" + std::to_string(column_of_field(r.line, "time")) +
                   ": warning: the lips join the marks " + seconds_text(p.late_s) +
                   " s into them (too late for the start): send audio_started with 'clock' at least " +
                   seconds_text(lead) + " s before 'time', or after the speech queued";
    emit_(w, r.number);
  }
  if (auto e = play_marks(request, std::move(timeline), p.base)) {
    e->number = r.number;
    e->id = r.id;
    return e;
  }
  started_marks_[key] = p.base;
  if (started_marks_.size() > kKeptStarted)
    started_marks_.erase(std::min_element(started_marks_.begin(), started_marks_.end(),
                                          [](const auto& a, const auto& b) { return a.second < b.second; }));
  return std::nullopt;
}

// The marks as a say's plan from `base` (the audio's start): lips, word
// events, auto signals and blinks from the words.
std::optional<RequestError> Session::play_marks(const Request& r, MarkTimeline timeline, Tick base) {
  script::Script s;
  compose::SpeechResult speech;
  to_script(timeline, options_.engine, options_.auto_signals, s, speech);
  if (options_.auto_signals) {
    compose::TakenSpans queued;
    for (std::size_t c = 0; c < kChannelCount; ++c)
      for (const Queued& q : channels_[c]) queued[c].push_back({q.start - base, q.end - base});
    compose::add_auto_signals(s, speech, queued);
  }
  // A signal before what may still be placed (a brow raise leads its word) is left out.
  const Tick placed = now();
  std::erase_if(s.movements, [&](const script::SourcedMovement& m) { return m.spec.start + base < placed; });
  const std::uint16_t hz = options_.engine.tick_hz;
  words_.clear();
  for (const MarkWord& w : timeline.words) {
    Json e = make_event("word", r.id);
    e["index"] = w.index;
    e["text"] = w.text;
    e["time"] = std::round(w.time_s * 1000.0) / 1000.0;
    e["tick"] = static_cast<Tick>(std::llround(w.start_s * hz));  // from the base; commit adds it
    words_.push_back(std::move(e));
  }
  return commit(r, s, base);
}

void Session::drop_waiting_marks(std::uint32_t first_tag, Tick at) {
  for (auto it = waiting_marks_.begin(); it != waiting_marks_.end();) {
    if (it->second.request.number < first_tag) {
      ++it;
      continue;
    }
    Json e = make_event("interrupted", it->second.request.id);
    e["request"] = it->second.request.number;
    e["tick"] = at;
    emit_(e, it->second.request.number);
    it = waiting_marks_.erase(it);
  }
}

}  // namespace mien::live
