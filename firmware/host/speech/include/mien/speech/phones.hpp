// mien speech front-end: phoneme strings with durations, no TTS.
#pragma once

#include <string_view>
#include <vector>

#include "mien/diagnostic.hpp"
#include "mien/speech/segment.hpp"

namespace mien::speech {

// Parses `phones="h:80 @:60 l:70 oU:250 _:100"`: whitespace-separated
// MNEMONIC:MILLISECONDS items, the mnemonic an espeak-ng English one (see
// english_mnemonics(); leading stress marks ' , are ignored; "_" and "_:" are
// pauses), the duration a positive decimal number. The split is at the last
// ':' so "i::120" is [i:] for 120 ms. Segments start at 0 and follow each
// other; `phoneme` is the mnemonic as written minus stress marks, `ipa` the
// en-us IPA, h and ? take a neighbour's viseme.
// Errors (unknown phoneme, missing/bad/<=0 duration, garbage, empty input)
// are at line 1, column 1 + the 0-based code-point offset of the offending
// item (or of the bad duration) within `text`.
Expected<std::vector<Segment>> parse_phones(std::string_view text);

}  // namespace mien::speech
