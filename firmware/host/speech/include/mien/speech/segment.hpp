// mien speech front-end: timed phoneme segments.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/speech/viseme.hpp"

namespace mien::speech {

// One phoneme of an utterance. Times are seconds from the start of the
// utterance (synthesis, phones) or of the file (TextGrid).
//
// A sequence of segments returned by this library is contiguous and ordered:
// segments[i].end_s == segments[i + 1].start_s, start_s < end_s.
struct Segment {
  double start_s = 0.0;
  double end_s = 0.0;
  // espeak-ng mnemonic without stress marks; "_" for a pause. Empty when
  // only IPA was asked for (synthesize(); see synthesize_with_mnemonics()).
  std::string phoneme;
  // IPA as espeak-ng reports it; "_" for a pause. Can be empty for the few
  // espeak-ng phonemes that have no IPA (e.g. ";" palatal off-glide).
  std::string ipa;
  Viseme viseme = Viseme::sil;
  // Diphthongs (aI -> aa then ih) and r/l-coloured vowels are split in two
  // halves: `viseme` holds the first half, `second_half` the second; the
  // engine gives each half half of the segment.
  std::optional<Viseme> second_half;
  bool reduced = false;   // schwa-like vowel (weak dominance)
  bool borrowed = false;  // h, ʔ, ...: viseme taken from a neighbour

  double duration_s() const noexcept { return end_s - start_s; }
  bool is_pause() const noexcept { return viseme == Viseme::sil; }
};

// "aa", or "aa+ih" for a segment with two halves.
std::string viseme_label(const Segment& s);

// Lip shape of a segment whose phoneme has none of its own (h, ʔ): the
// following segment's viseme (its first half); if that is a pause or there is
// none, the previous segment's (its last half); else sil. Chains (h ʔ a) are
// looked through. Applied by every function of this library that builds
// segments; exposed for callers that build sequences themselves.
// `kinds[i]` says whether segments[i] still needs a neighbour's shape.
void resolve_neighbours(std::span<Segment> segments, std::span<const PhoneKind> kinds);

// Makes sure a sequence opens and closes with silence: if the first segment
// is not a pause, a sil segment of `lead_s` is put in front and every segment
// moves `lead_s` later; if the last is not a pause, a sil segment of `tail_s`
// is appended. Returns the shift applied to the original times (0 or lead_s).
// synthesize() always returns sequences that already open and close with sil;
// parse_phones() and read_textgrid() return what their input says.
double add_silence_bounds(std::vector<Segment>& segments, double lead_s, double tail_s);

}  // namespace mien::speech
