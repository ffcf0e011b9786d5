// The steps of resolve_speech (speech_plan.hpp), each testable alone:
// reading each utterance's source (speech_sources.cpp), placing the
// utterances on the script's timeline and building the lip channel's
// segments (speech_segments.cpp), and assembling the audio track
// (speech_audio.cpp).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mien/compose/speech_plan.hpp"
#include "mien/script/script.hpp"
#include "mien/speech/espeak.hpp"
#include "mien/speech/segment.hpp"
#include "mien/speech/textgrid.hpp"

namespace mien::compose::detail {

// One utterance read from its source, its times still its own.
struct PendingUtterance {
  const script::UtteranceSpec* spec = nullptr;
  std::vector<speech::Segment> segments;             // utterance-relative
  double offset = 0;                                 // s: segment time + offset = script time
  std::vector<speech::Word> words;                   // text utterances: utterance-relative
  std::vector<speech::TextGridWord> textgrid_words;  // textgrid utterances: file time
  std::vector<std::int16_t> samples;                 // utterance audio, sample 0 at the utterance's time
  int sample_rate = 0;
};

// ---- speech_sources.cpp ----

// Every utterance of the script read from its source (espeak-ng for text=,
// the phones, the TextGrid or the Rhubarb cues, and the recording named by
// audio=), in file order. Problems are appended to errors (the utterance is
// then left out); a missing audio= when options.audio, to warnings.
std::vector<PendingUtterance> read_utterances(const script::Script& script, const SpeechOptions& options,
                                              std::vector<Diagnostic>& errors, std::vector<std::string>& warnings);

// ---- speech_segments.cpp ----

// Sorts the utterances by their first segment's script time and checks that
// they fit the lip channel: none overlaps the one before it, at most 65535,
// and the last ends before kMaxLipTick at tick_hz. The problems, in that
// order (empty: the timeline holds).
std::vector<Diagnostic> place_on_timeline(std::vector<PendingUtterance>& pending, double tick_hz);

// p in script time: every time plus its offset, cut at 0; the segments a cut
// leaves empty dropped.
ResolvedUtterance to_script_time(const PendingUtterance& p);

// Appends the lip segments (Q8 ticks at tick_hz) of segments, in script
// seconds, tagged with utterance. A segment under 1/256 tick is left out; a
// diphthong of at least 2/256 tick is split into its two halves.
void append_lip_segments(const std::vector<speech::Segment>& segments, std::uint16_t utterance, double tick_hz,
                         std::vector<LipSegment>& out);

// The first tick at which the lips are back at rest after the segment
// ending at end_q8 (Q8 ticks): its end plus the lip channel's radius for
// the table at tick_hz (the carry-over of the last sounds fades there), so
// the frames show the mouth closing whatever the trailing silence.
Tick lips_at_rest_tick(std::int32_t end_q8, const VisemeTable& table, std::uint16_t tick_hz);

// ---- speech_audio.cpp ----

// Linear resampling of in from rate `from` to rate `to` (Hz).
std::vector<std::int16_t> resample(const std::vector<std::int16_t>& in, int from, int to);

// The speech of every utterance on one mono track long enough for ticks
// 0..last_tick at tick_hz, each at its utterance's time, at the first
// utterance's sample rate that has one (22050 Hz if none has).
SpeechTrack assemble_track(const std::vector<PendingUtterance>& pending, Tick last_tick, double tick_hz);

}  // namespace mien::compose::detail
