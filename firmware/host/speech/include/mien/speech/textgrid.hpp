// mien speech front-end: Praat TextGrid import (Montreal Forced Aligner output).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mien/diagnostic.hpp"
#include "mien/speech/segment.hpp"

namespace mien::speech {

// A word of the TextGrid's word tier (the tier named "words", any case,
// else one whose name contains "word"), in file time; empty labels left out.
struct TextGridWord {
  double start_s = 0.0, end_s = 0.0;
  std::string text;
};

struct TextGridPhones {
  std::string tier_name;          // the tier that was read
  double xmin = 0.0, xmax = 0.0;  // the TextGrid's time domain
  // Contiguous, in file time (seconds); empty intervals and sil/sp are pauses.
  // `phoneme` is the equivalent espeak-ng English mnemonic ("_" for pauses),
  // `ipa` its IPA; labels that are not ARPAbet are tried as IPA (MFA's IPA
  // models), and then `phoneme` is empty.
  std::vector<Segment> segments;
  std::vector<TextGridWord> words;  // empty when the file has no word tier
};

struct TextGridOptions {
  // The phone tier's exact name; empty: "phones" (any case), else the first
  // IntervalTier whose name contains "phone".
  std::string tier;
};

// Parses TextGrid text: Praat's long text format (`File type = "ooTextFile"`,
// `Object class = "TextGrid"`, as MFA writes it) or the short format; UTF-8
// (with or without BOM) or UTF-16 with BOM. Reads the IntervalTier named
// "phones" (case-insensitive), else the first IntervalTier whose name contains
// "phone". Labels: ARPAbet with optional stress digit (AA1, IY0), "sil",
// "sp", "" = silence, "spn" (spoken noise) = a weak neutral E.
// Labels that are not ARPAbet go through the IPA route (visemes_for_ipa),
// as espeak-ng's phonemes do: MFA's IPA phone sets with diacritics and
// length marks (d̪ tʰ aː), one-label affricates (tʃ dʒ ɟʝ), syllabic marks.
// Errors are at their line and column (1-based; column 0: line only): not a TextGrid, malformed number or
// string, truncated file, no phone tier, interval ending before it starts,
// intervals out of order, unknown label. A tier asked for by name that is
// not there is an error with Diagnostic::in_request set (at kNoPosition).
Expected<TextGridPhones> parse_textgrid(std::string_view text, const TextGridOptions& options = {});

// Reads the file and parses it; an unreadable file is an error (line 0).
Expected<TextGridPhones> read_textgrid(const std::string& path, const TextGridOptions& options = {});

}  // namespace mien::speech
