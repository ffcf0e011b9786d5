// Viseme names, the English mnemonic table and the ARPAbet table.
#include <algorithm>
#include <array>
#include <string>

#include "mien/speech/viseme.hpp"

#include "mien/text.hpp"

namespace mien::speech {

namespace {

using V = Viseme;
constexpr PhoneVisemes S(V v) { return {PhoneKind::speech, v, std::nullopt, false}; }
constexpr PhoneVisemes W(V v) { return {PhoneKind::speech, v, std::nullopt, true}; }  // reduced
constexpr PhoneVisemes D(V a, V b) { return {PhoneKind::speech, a, b, false}; }
constexpr PhoneVisemes DW(V a, V b) { return {PhoneKind::speech, a, b, true}; }
constexpr PhoneVisemes P() { return {PhoneKind::pause, V::sil, std::nullopt, false}; }
constexpr PhoneVisemes N() { return {PhoneKind::neighbour, V::sil, std::nullopt, false}; }

// espeak-ng 1.51 English phonemes (phsource/ph_english, ph_english_us and the
// shared base table), with the IPA espeak-ng en-us reports for them in
// running speech, and the visemes of reference-data.md's suggested mapping.
// Where the en-us IPA says something else (see tests/firmware/host/speech), the mnemonic
// route keeps the suggested (British-based) viseme on purpose:
//   0 0# 02: en-us [ɑː]/[ʌ] -> aa by IPA, oh by mnemonic (en-gb [ɒ] -> oh);
//   A@ O@ o@ U@ e@ i@3: en-us adds an r-colouring (second half RR) by IPA;
//   ;: no IPA at all (a short empty-IPA segment takes its neighbour's shape).
constexpr MnemonicInfo kEnglish[] = {
    // vowels
    {"I", "ɪ", S(V::ih)},
    {"I2", "ɪ", S(V::ih)},
    {"I#", "ᵻ", W(V::ih)},
    {"I2#", "ɪ", S(V::ih)},
    {"i", "i", S(V::ih)},
    {"i:", "iː", S(V::ih)},
    {"E", "ɛ", S(V::E)},
    {"E#", "ɛ", S(V::E)},
    {"E2", "ɛ", S(V::E)},
    {"e#", "ɛ", S(V::E)},
    {"e:", "eː", S(V::E)},
    {"a", "æ", S(V::aa)},
    {"a2", "æ", S(V::aa)},
    {"a#", "ɐ", W(V::aa)},
    {"a#2", "ɐ", W(V::aa)},
    {"aa", "æ", S(V::aa)},
    {"A:", "ɑː", S(V::aa)},
    {"A@", "ɑːɹ", S(V::aa)},
    {"A#", "æ", S(V::aa)},
    {"A~", "ɑ̃", S(V::aa)},
    {"V", "ʌ", S(V::aa)},
    {"0", "ɑː", S(V::oh)},
    {"0#", "ɑː", S(V::oh)},
    {"02", "ʌ", S(V::oh)},
    {"O2", "ɔ", S(V::oh)},
    {"O", "ɔː", S(V::oh)},
    {"O:", "ɔː", S(V::oh)},
    {"O@", "ɔːɹ", S(V::oh)},
    {"o@", "oːɹ", S(V::oh)},
    {"o:", "oː", S(V::oh)},
    {"O~", "ɔ̃", S(V::oh)},
    {"U", "ʊ", S(V::ou)},
    {"u:", "uː", S(V::ou)},
    {"U@", "ʊɹ", S(V::ou)},
    {"3:", "ɜː", S(V::RR)},
    {"3", "ɚ", W(V::RR)},
    {"@", "ə", W(V::E)},
    {"@2", "ə", W(V::E)},
    {"@5", "ə", W(V::E)},
    {"@#", "ə", W(V::E)},
    {"@L", "əl", DW(V::E, V::nn)},
    {"e@", "ɛɹ", S(V::E)},
    {"i@", "iə", D(V::ih, V::E)},
    {"i@3", "ɪɹ", S(V::ih)},
    {"IR", "əɹ", DW(V::E, V::RR)},
    {"VR", "ʌɹ", D(V::aa, V::RR)},
    // diphthongs
    {"eI", "eɪ", D(V::E, V::ih)},
    {"aI", "aɪ", D(V::aa, V::ih)},
    {"aI2", "aɪ", D(V::aa, V::ih)},
    {"OI", "ɔɪ", D(V::oh, V::ih)},
    {"oU", "oʊ", D(V::oh, V::ou)},
    {"oU#", "oʊ", D(V::oh, V::ou)},
    {"aU", "aʊ", D(V::aa, V::ou)},
    {"aI@", "aɪə", D(V::aa, V::ih)},
    {"aI3", "aɪɚ", D(V::aa, V::ih)},
    {"aU@", "aʊə", D(V::aa, V::ou)},
    // consonants
    {"p", "p", S(V::PP)},
    {"b", "b", S(V::PP)},
    {"m", "m", S(V::PP)},
    {"m-", "m̩", S(V::PP)},
    {"f", "f", S(V::FF)},
    {"v", "v", S(V::FF)},
    {"T", "θ", S(V::TH)},
    {"D", "ð", S(V::TH)},
    {"t", "t", S(V::DD)},
    {"d", "d", S(V::DD)},
    {"t#", "ɾ", S(V::DD)},
    {"t2", "t", S(V::DD)},
    {"d#", "ɾ", S(V::DD)},
    {"t[", "t̪", S(V::DD)},
    {"k", "k", S(V::kk)},
    {"g", "ɡ", S(V::kk)},
    {"N", "ŋ", S(V::kk)},
    {"x", "x", S(V::kk)},
    {"tS", "tʃ", S(V::CH)},
    {"dZ", "dʒ", S(V::CH)},
    {"S", "ʃ", S(V::CH)},
    {"Z", "ʒ", S(V::CH)},
    {"s", "s", S(V::SS)},
    {"z", "z", S(V::SS)},
    {"z#", "z", S(V::SS)},
    {"z/2", "z", S(V::SS)},
    {"n", "n", S(V::nn)},
    {"n-", "n̩", S(V::nn)},
    {"l", "l", S(V::nn)},
    {"l/", "l", S(V::nn)},
    {"l/2", "ɫ", S(V::nn)},
    {"l-", "l̩", S(V::nn)},
    {"r", "ɹ", S(V::RR)},
    {"r-", "ɹ", S(V::RR)},
    {"w", "w", S(V::ou)},
    {"w#", "ʍ", S(V::ou)},
    {"j", "j", S(V::ih)},
    {";", "", S(V::ih)},
    {"h", "h", N()},
    {"?", "ʔ", N()},
    // pauses
    {"_", "", P()},
    {"_:", "", P()},
    {"_!", "", P()},
    {"_|", "", P()},
    {"_^_", "", P()},
};

std::string_view strip_stress(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == '\'' || s.front() == ',' || s.front() == '%' || s.front() == '=')) {
    s.remove_prefix(1);
  }
  return s;
}

struct ArpaRow {
  std::string_view label, mnemonic;
};

// ARPAbet (CMUdict / MFA english_us_arpa) -> espeak-ng English mnemonic.
constexpr ArpaRow kArpa[] = {
    {"AA", "A:"}, {"AE", "a"},   {"AH", "V"},   {"AH0", "@"}, {"AO", "O:"}, {"AW", "aU"},
    {"AX", "@"},  {"AXR", "3"},  {"AY", "aI"},  {"EH", "E"},  {"ER", "3:"}, {"ER0", "3"},
    {"EY", "eI"}, {"IH", "I"},   {"IX", "I#"},  {"IY", "i:"}, {"OW", "oU"}, {"OY", "OI"},
    {"UH", "U"},  {"UW", "u:"},  {"UX", "u:"},  {"B", "b"},   {"CH", "tS"}, {"D", "d"},
    {"DH", "D"},  {"DX", "t#"},  {"EL", "@L"},  {"EM", "m-"}, {"EN", "n-"}, {"F", "f"},
    {"G", "g"},   {"HH", "h"},   {"JH", "dZ"},  {"K", "k"},   {"L", "l"},   {"M", "m"},
    {"N", "n"},   {"NG", "N"},   {"NX", "n"},   {"P", "p"},   {"Q", "?"},   {"R", "r"},
    {"S", "s"},   {"SH", "S"},   {"T", "t"},    {"TH", "T"},  {"V", "v"},   {"W", "w"},
    {"WH", "w#"}, {"Y", "j"},    {"Z", "z"},    {"ZH", "Z"},  {"SIL", "_"}, {"SP", "_"},
    {"", "_"},
};

constexpr std::size_t kArpaCount = sizeof(kArpa) / sizeof(kArpa[0]);

struct ArpaTable {
  std::array<ArpabetInfo, kArpaCount + 1> rows{};
  ArpaTable() {
    for (std::size_t k = 0; k < kArpaCount; ++k) {
      const MnemonicInfo* m = find_english_mnemonic(kArpa[k].mnemonic);
      std::string_view label = kArpa[k].label;
      if (label == "SIL") label = "sil";
      if (label == "SP") label = "sp";
      rows[k] = ArpabetInfo{label, m->mnemonic, m->ipa, m->visemes};
    }
    // "spn" (MFA: spoken noise / unknown word): speech of unknown shape, a weak
    // neutral E keeps the mouth moving without claiming a sound.
    rows[kArpaCount] = ArpabetInfo{"spn", "@", "ə", W(V::E)};
  }
};

}  // namespace

std::string_view viseme_name(Viseme v) noexcept {
  const std::size_t i = index(v);
  return i < kVisemeCount ? kVisemeNames[i] : std::string_view{"?"};
}

std::optional<Viseme> viseme_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kVisemeCount; ++i) {
    if (kVisemeNames[i] == name) return static_cast<Viseme>(i);
  }
  return std::nullopt;
}

std::span<const MnemonicInfo> english_mnemonics() noexcept { return kEnglish; }

const MnemonicInfo* find_english_mnemonic(std::string_view mnemonic) noexcept {
  mnemonic = strip_stress(mnemonic);
  for (const MnemonicInfo& m : kEnglish) {
    if (m.mnemonic == mnemonic) return &m;
  }
  return nullptr;
}

PhoneVisemes visemes_for_mnemonic(std::string_view mnemonic) noexcept {
  if (const MnemonicInfo* m = find_english_mnemonic(mnemonic)) return m->visemes;
  return PhoneVisemes{};
}

const ArpabetInfo* find_arpabet(std::string_view label) noexcept {
  static const ArpaTable table;
  if (label.size() > 8) return nullptr;
  std::string up = ascii_upper(label);
  if (up == "SPN") return &table.rows[kArpaCount];
  auto find = [&](std::string_view key) -> const ArpabetInfo* {
    for (std::size_t k = 0; k < kArpaCount; ++k) {
      if (kArpa[k].label == key) return &table.rows[k];
    }
    return nullptr;
  };
  if (const ArpabetInfo* exact = find(up)) return exact;  // AH0, ER0
  if (!up.empty() && (up.back() == '0' || up.back() == '1' || up.back() == '2')) {
    up.pop_back();
    // A stress digit only belongs on a vowel.
    const ArpabetInfo* r = find(up);
    if (r != nullptr && r->visemes.kind == PhoneKind::speech && !up.empty() &&
        std::string_view("AEIOU").find(up.front()) != std::string_view::npos) {
      return r;
    }
    return nullptr;
  }
  return find(up);
}

}  // namespace mien::speech
