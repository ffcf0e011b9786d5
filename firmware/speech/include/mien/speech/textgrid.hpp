// mien speech front-end: Praat TextGrid import (Montreal Forced Aligner output).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mien/speech/result.hpp"
#include "mien/speech/segment.hpp"

namespace mien::speech {

struct TextGridPhones {
  std::string tier_name;          // the tier that was read
  double xmin = 0.0, xmax = 0.0;  // the TextGrid's time domain
  // Contiguous, in file time (seconds); empty intervals and sil/sp are pauses.
  // `phoneme` is the equivalent espeak-ng English mnemonic ("_" for pauses),
  // `ipa` its IPA; labels that are not ARPAbet are tried as IPA (MFA's IPA
  // models), and then `phoneme` is empty.
  std::vector<Segment> segments;
};

// Parses TextGrid text: Praat's long text format (`File type = "ooTextFile"`,
// `Object class = "TextGrid"`, as MFA writes it) or the short format; UTF-8
// (with or without BOM) or UTF-16 with BOM. Reads the IntervalTier named
// "phones" (case-insensitive), else the first IntervalTier whose name contains
// "phone". Labels: ARPAbet with optional stress digit (AA1, IY0), "sil",
// "sp", "" = silence, "spn" (spoken noise) = a weak neutral E.
// Errors carry Error::line (1-based): not a TextGrid, malformed number or
// string, truncated file, no phone tier, interval ending before it starts,
// intervals out of order, unknown label.
Result<TextGridPhones> parse_textgrid(std::string_view text);

// Reads the file and parses it; an unreadable file is an error (line 0).
Result<TextGridPhones> read_textgrid(const std::string& path);

}  // namespace mien::speech
