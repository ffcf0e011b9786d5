// mien speech front-end: visemes and the phoneme -> viseme mappings.
//
// The viseme set is MPEG-4 FAP 1 / Oculus 15, the engine's. Three routes
// lead to it:
//   * IPA, as espeak-ng reports it with espeakINITIALIZE_PHONEME_IPA. This is
//     the route used for synthesis, so every espeak-ng language gets lip sync
//     without a table of its own;
//   * espeak-ng's English phoneme mnemonics (what `espeak-ng -x` prints), for
//     `phones="h:80 @:60 ..."` and as a cross-check of the IPA route;
//   * ARPAbet (the phone labels Montreal Forced Aligner writes).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "mien/engine/viseme.hpp"

namespace mien::speech {

// The viseme set is the engine's (mien/engine/viseme.hpp: mien::Viseme,
// kVisemeCount, kVisemeNames), found unqualified from this namespace.

// "sil", "PP", ..., "ou"; "?" for a value outside the enum.
std::string_view viseme_name(Viseme v) noexcept;
// Exact (case-sensitive) name -> viseme; nullopt for anything else.
std::optional<Viseme> viseme_from_name(std::string_view name) noexcept;

// What one phoneme does to the mouth.
enum class PhoneKind : std::uint8_t {
  speech,     // a sound with its own mouth shape: `first` (and `second`)
  pause,      // silence: Viseme::sil
  neighbour,  // no shape of its own (h, ʔ, ...): takes a neighbour's shape once
              // the sequence is known (see Segment / resolve_neighbours)
  unknown,    // not recognised
};

struct PhoneVisemes {
  PhoneKind kind = PhoneKind::unknown;
  Viseme first = Viseme::sil;
  // Second half of a diphthong (aI -> aa then ih) or of a vowel with an
  // r/l colouring (en-us [ɑːɹ] -> aa then RR); the segment is split in two.
  std::optional<Viseme> second;
  // A reduced vowel (schwa-like: ə ɐ ᵻ ɚ): the engine may give it less dominance.
  bool reduced = false;

  friend bool operator==(const PhoneVisemes&, const PhoneVisemes&) = default;
};

// IPA phoneme (one espeak-ng phoneme event's text) -> visemes.
//
// Accepts what espeak-ng 1.51 reports across its languages: length marks
// (ː ˑ), stress (ˈ ˌ), tie bars (t͡ʃ), diacritics (nasal ̃, syllabic ̩,
// non-syllabic ̯, dental ̪, ...), modifier letters (ʰ ʲ ʷ ˠ ˤ ⁿ), affricates
// written with or without a tie bar, rhotic vowels (ɚ ɝ, ˞), front rounded
// vowels (y ø œ ʏ), nasal vowels, uvulars, and the ASCII/Kirshenbaum
// fall-backs some espeak-ng phoneme tables emit in IPA mode (tS, n^, s., A ...).
//
// Rules: one vowel quality -> that viseme; two or more qualities (diphthong,
// vowel + r/l colouring) -> first and last (after dropping a trailing reduced
// vowel of a triphthong), as `first` and `second`; consonant clusters within
// one phoneme are single gestures (stop + fricative affricate -> the
// fricative's viseme, nasal + stop -> the stop's); h ɦ ʔ ħ ʕ -> neighbour;
// "" and "_..." -> pause; a language-switch marker such as "(en)" -> neighbour.
PhoneVisemes visemes_for_ipa(std::string_view ipa) noexcept;

// espeak-ng English mnemonic (stress marks ' , allowed and ignored) -> visemes.
// kind == unknown for a mnemonic that is not in the English table.
PhoneVisemes visemes_for_mnemonic(std::string_view mnemonic) noexcept;

// One row of the English mnemonic table.
struct MnemonicInfo {
  std::string_view mnemonic;  // as espeak-ng writes it, e.g. "oU", "tS", "_:"
  std::string_view ipa;       // espeak-ng 1.51 en-us IPA in running speech ("" for pauses)
  PhoneVisemes visemes;
};
// The whole English table (every phoneme of espeak-ng's en / en-us tables that
// can appear in `espeak-ng -x` output or be written by hand).
std::span<const MnemonicInfo> english_mnemonics() noexcept;
// Lookup (stress marks ignored); nullptr if unknown.
const MnemonicInfo* find_english_mnemonic(std::string_view mnemonic) noexcept;

// One ARPAbet phone (as MFA writes it: "AA1", "IY0", "sil", "sp", "spn", "").
struct ArpabetInfo {
  std::string_view label;     // upper case, stress digit dropped except "AH0", "ER0"
  std::string_view mnemonic;  // the equivalent espeak-ng English mnemonic
  std::string_view ipa;
  PhoneVisemes visemes;
};
// Lookup, case-insensitive, with an optional stress digit 0/1/2 (AH0 is the
// schwa, AH1/AH2 the vowel of "cup"; ER0 is the reduced ɚ). nullptr if unknown.
const ArpabetInfo* find_arpabet(std::string_view label) noexcept;

}  // namespace mien::speech
