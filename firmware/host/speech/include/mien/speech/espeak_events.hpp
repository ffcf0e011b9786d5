// From the phoneme events of one espeak-ng synthesis, as recorded, to its
// segments (espeak.hpp describes the result): a pure function, no
// espeak-ng, so it is tested on recorded events.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "mien/speech/espeak.hpp"

namespace mien::speech {

// One espeakEVENT_PHONEME: the exact sample it starts at (espeak.cpp's
// event_sample) and its name, IPA or mnemonic by the event mode ("" for a
// phoneme with no IPA, "(en)" for a language switch).
struct PhonemeEvent {
  std::size_t sample = 0;
  std::string name;
};

// The silence build_segments added: `lead` samples of zeros before the
// recorded audio and `tail` after it (the audio must get the same).
struct SilencePadding {
  std::size_t lead = 0;
  std::size_t tail = 0;
};

// Fills out.segments from the events (in order) of a synthesis of
// out.sample_count samples at out.sample_rate; mnemonics is empty or one per
// event. Opens with at least options.lead_in_s of silence (at least one
// sample) and closes with at least options.min_tail_s; out.sample_count
// grows by the padding and out.words' start_s goes from a sample index to
// seconds. out.samples is not touched.
SilencePadding build_segments(const std::vector<PhonemeEvent>& events, const std::vector<std::string>& mnemonics,
                              const SynthOptions& options, Synthesis& out);

}  // namespace mien::speech
