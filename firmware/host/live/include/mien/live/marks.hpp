// A live session's `marks` (docs/live.md): timed words and visemes from
// another TTS, whose audio the client plays itself, and the client's clock
// against the session's ticks for its `audio_started`.
//
// Two forms of marks:
//  * Amazon Polly's speech marks: {"time": ms, "type": "word" | "viseme" |
//    "sentence" | "ssml", "value": ...}, as a JSON array of those objects or
//    as the NDJSON text Polly writes (one a line). Polly's visemes (its
//    phoneme/viseme tables) map to mien's (polly_viseme).
//  * a Rhubarb Lip Sync cue list: the JSON Rhubarb writes ({"mouthCues":
//    [...]}, as an object or as text) or its TSV text (mien/speech/rhubarb.hpp).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mien/diagnostic.hpp"
#include "mien/engine/fixed.hpp"
#include "mien/speech/json_reader.hpp"
#include "mien/speech/segment.hpp"

namespace mien::live {

struct MarkWord {
  double start_s = 0, end_s = 0;  // from the audio's start
  double time_s = 0;              // the mark's own time (the word event's "time")
  std::string text;               // as the mark says
  char punctuation = 0;           // '.', '?' or '!' on a sentence's last word (its sentence mark's), else 0
  std::size_t index = 0;          // among the marks' words
};

// Marks as a timeline from the audio's start: segments contiguous from 0,
// ending in a pause (the lips close after the last viseme).
struct MarkTimeline {
  std::vector<speech::Segment> segments;
  std::vector<MarkWord> words;  // Polly's word marks; none from Rhubarb
  double end_s() const { return segments.empty() ? 0 : segments.back().end_s; }
};

// Polly viseme -> mien's (reduced: the schwa, @). nullopt: not one of
// Polly's (sil p t S T f k i r s u @ a e E o O, and l of its en-US table).
std::optional<Viseme> polly_viseme(std::string_view value, bool& reduced);

// The request's "marks" value, read with positions (speech::read_json of
// the request line): an array or text of Polly marks, or a Rhubarb cue
// list (object or text). format: "polly", "rhubarb" or empty (from the
// value: an object or text with "mouthCues", or TSV text, is Rhubarb's).
// Errors are at the value's position in the request line, or at the line
// and column of the marks text for marks given as text.
Expected<MarkTimeline> read_marks(const speech::JsonNode& marks, std::string_view format);

// Drops what comes before from_s (the marks a late audio_started has
// missed): segments before it, the one across it cut there, words that
// start before it.
void drop_before(MarkTimeline& marks, double from_s);

// The client's clock against the session's ticks, measured when the
// audio_started request is handled: the output showed tick `shown` on the
// wall clock (not the placement tick: that carries a margin that grows on a
// loaded machine, and the audio plays on the wall clock), and the client's
// clock read `client_s` when it sent the request. Network latency counts as
// 0 (it makes the lips late by as much).
struct ClockMapping {
  Tick shown = 0;
  double client_s = 0;
  std::uint16_t tick_hz = 100;

  // The tick the output shows while the client's clock reads t (s).
  Tick tick_of(double t) const;
};

// Where marks whose audio starts at tick `audio_start` go when their
// segments can start no earlier than earliest_q8 (Q8 ticks: the lip window
// of the ticks the engine has evaluated, and the speech already queued):
// base is the audio's start (lips in sync with the audio), late_s the
// seconds of the marks that come too early to be shown (0: none).
struct MarksPlacement {
  Tick base = 0;
  double late_s = 0;
};
MarksPlacement place_marks(Tick audio_start, std::int64_t earliest_q8, std::uint16_t tick_hz);

}  // namespace mien::live
