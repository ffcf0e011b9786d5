// The hosted front-end: reads a script in the paper's flat markup (section 2)
// and turns it into an engine configuration and a plan of movements in ticks.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mien/engine/engine.hpp"
#include "mien/diagnostic.hpp"

namespace mien::script {

// Positions and diagnostics are the project's one hosted pair
// (mien/diagnostic.hpp): mien::Position, mien::Diagnostic, printed
// by mien::format_diagnostic.

struct SourcedMovement {
  MovementSpec spec;
  Position at;  // the tag it came from
  // A nod of the auto signals: with idle_motion on, the generators take it
  // out and the head drift carries it (docs/generators.md).
  bool on_drift = false;
};

// One <PHONEME>: what the markup says; the speech front-end resolves it.
struct UtteranceSpec {
  enum class Kind { text, phones, textgrid, rhubarb };
  Position at;               // the tag
  double time = 0;           // s: when the utterance starts
  Kind kind = Kind::text;
  std::string source;        // the text, the phones, or the TextGrid / Rhubarb cues path
  Position source_at;        // where that value starts
  std::string voice;         // text: espeak-ng voice (default en-us)
  Position voice_at;
  int rate = 0;              // text: words per minute, 0 = espeak-ng's default
  std::string audio;         // phones/textgrid/rhubarb: a WAV to play with it
  Position audio_at;
  std::string tier;          // textgrid: the phone tier's name (empty: "phones")
  Position tier_at;
};

struct Script {
  std::string path;
  EngineConfig config = EngineConfig::at_rate(100);
  // The generators (docs/generators.md): on unless the script's CONFIG
  // turns them off.
  bool random_blinks = true;
  bool idle_motion = true;
  bool auto_signals = true;
  // CONFIG gaze_frame: eye angles (GAZE, any movement's eye_yaw/eye_pitch)
  // are directions in the world, the engine's reflex keeping them there as
  // the head moves (true, "world", the default), or angles in the head
  // (false, "head": the paper's rule). docs/markup.md, "CONFIG".
  bool gaze_in_world = true;
  // Sorted by start tick (stable: file order among equal starts), all channels.
  std::vector<SourcedMovement> movements;
  Tick last_tick = 0;  // the last tick to output: the end of the last movement or utterance
  std::vector<UtteranceSpec> utterances;  // in file order
  // Filled by the speech front-end (speech_plan.hpp): the lip channel's
  // segments in time order, and where each utterance's phonemes came from.
  std::vector<LipSegment> segments;
  std::vector<std::size_t> utterance_of_segment_id;  // LipSegment::utterance -> index into utterances

  // The movements as the engine takes them (sorted by start).
  std::vector<MovementSpec> movement_plan() const {
    std::vector<MovementSpec> plan;
    plan.reserve(movements.size());
    for (const auto& m : movements) plan.push_back(m.spec);
    return plan;
  }
  std::vector<std::string> warnings;
  // What a verbose run may tell: not problems (e.g. generated movements dropped); printed by `--verbose`.
  std::vector<std::string> notes;
};

struct ParseResult {
  Script script;
  std::vector<Diagnostic> errors;  // empty on success
};

// Parses text (the file's bytes) named path. Never throws on bad input:
// every problem becomes a Diagnostic. Times become ticks at tick_hz unless
// a CONFIG says another rate (a live request's markup has none: the
// session's rate).
ParseResult parse_script(const std::string& path, std::string text, std::uint16_t tick_hz = 100);

// Reads and parses a file; an unreadable file is a Diagnostic at 1:1.
ParseResult load_script(const std::string& path);

}  // namespace mien::script
