// The hosted speech front-end: turns a script's <PHONEME> utterances into
// phoneme segments (espeak-ng, hand-written phones, or a TextGrid), the lip
// channel's segments in Q8 ticks, and the speech audio aligned with the frames.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mien/script/script.hpp"
#include "mien/speech/espeak.hpp"
#include "mien/speech/segment.hpp"
#include "mien/speech/textgrid.hpp"

namespace mien::compose {

struct SpeechOptions {
  bool mnemonics = false;  // also espeak-ng's mnemonics (mien phonemes); synthesises twice
  bool audio = false;      // build the audio track (mien speak)
  double lead_in_s = 0.05; // espeak-ng text: silence before the first sound (SynthOptions::lead_in_s)
};

struct ResolvedUtterance {
  const script::UtteranceSpec* spec = nullptr;
  std::vector<speech::Segment> segments;  // times in seconds from the script's start
  std::vector<speech::Word> words;        // text= utterances (espeak-ng), times as segments
  std::vector<speech::TextGridWord> textgrid_words;  // textgrid= utterances with a word tier, times as segments
};

struct SpeechTrack {
  std::vector<std::int16_t> samples;  // mono; sample i plays at i / sample_rate s
  int sample_rate = 22050;
};

struct SpeechResult {
  std::vector<ResolvedUtterance> utterances;  // in time order
  SpeechTrack track;                          // with SpeechOptions::audio
  std::vector<std::string> warnings;
};

// Resolves every utterance of the script, fills script.segments and extends
// script.last_tick to the end of the speech. Problems become diagnostics
// (script line:column); nothing is partly resolved when there are any.
std::vector<Diagnostic> resolve_speech(script::Script& script, const SpeechOptions& options, SpeechResult& out);

}  // namespace mien::compose
