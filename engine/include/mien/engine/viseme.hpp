// The visemes: MPEG-4 FAP 1 / Oculus 15 (docs/reference-data.md, "Visemes
// (channel 2)"), in that order. The one definition of the set: the engine's
// viseme table is indexed by it, the speech front-end maps phonemes onto it,
// the cue format stores its numeric values and the Oculus export writes its
// names, so the values and the order are stable.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien {

enum class Viseme : std::uint8_t { sil, PP, FF, TH, DD, kk, CH, SS, nn, RR, aa, E, ih, oh, ou };
inline constexpr std::size_t kVisemeCount = 15;

// "sil", "PP", ..., "ou", indexed by the enum's value (exact spelling of
// reference-data.md: case matters, "E" and "ih" are not "e" and "IH").
inline constexpr const char* kVisemeNames[kVisemeCount] = {"sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS",
                                                           "nn",  "RR", "aa", "E",  "ih", "oh", "ou"};

constexpr std::size_t index(Viseme v) { return static_cast<std::size_t>(v); }

}  // namespace mien
