// mien speech front-end: Rhubarb Lip Sync's mouth cues as phoneme segments.
//
// Rhubarb (github.com/DanielSWolf/rhubarb-lip-sync) writes, for a recording,
// which of its nine mouth shapes to show when: TSV (one "SECONDS<TAB>SHAPE"
// line per change; the last line marks the end of the recording) or JSON
// ({"metadata": {...}, "mouthCues": [{"start": S, "end": S, "value": "A"}, ...]}).
// Each cue becomes a segment with a viseme, so the engine's coarticulation
// blends them instead of holding each drawing:
//   A closed mouth, slight pressure (P B M)      -> PP
//   B slightly open, clenched teeth (K S T, EE)  -> SS
//   C open (EH, AE)                              -> E
//   D wide open (AA)                             -> aa
//   E slightly rounded (AO, ER)                  -> oh
//   F puckered (UW, OW, W)                       -> ou
//   G upper teeth on the lower lip (F, V)        -> FF
//   H long L, tongue behind the upper teeth      -> nn
//   X idle, rest position (pauses)               -> silence
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mien/diagnostic.hpp"
#include "mien/speech/json_reader.hpp"
#include "mien/speech/segment.hpp"

namespace mien::speech {

// Shape letter (A-H, X) -> viseme; X is Viseme::sil. nullopt for others.
std::optional<Viseme> rhubarb_viseme(std::string_view shape) noexcept;

enum class RhubarbFormat { tsv, json };

// Segments in file time (seconds), contiguous; `phoneme` is the shape letter
// ("_" for X), `ipa` empty. Consecutive X cues merge into one pause; a gap
// between JSON cues is a pause. Errors are at their line and column:
// malformed JSON or TSV, a cue that ends before it starts or starts before
// the previous one ends, an unknown shape, no cues.
Expected<std::vector<Segment>> parse_rhubarb(std::string_view text, RhubarbFormat format);

// The same from Rhubarb's JSON already read (a live session's marks):
// errors at the positions the document was read with.
Expected<std::vector<Segment>> rhubarb_cues(const JsonNode& doc);

// Reads the file: JSON when its first non-blank character is '{', else TSV.
// An unreadable file is an error at kNoPosition (line 0).
Expected<std::vector<Segment>> read_rhubarb(const std::string& path);

}  // namespace mien::speech
