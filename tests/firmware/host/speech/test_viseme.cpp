// Viseme names and the three phoneme -> viseme routes (IPA, espeak-ng
// English mnemonics, ARPAbet).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "mien/speech/viseme.hpp"

using namespace mien::speech;
using mien::Viseme;  // the engine's viseme set (mien/engine/viseme.hpp)
using V = Viseme;
using mien::kVisemeCount;

namespace {

std::string show(const PhoneVisemes& p) {
  std::string s;
  switch (p.kind) {
    case PhoneKind::speech: s = "speech "; break;
    case PhoneKind::pause: s = "pause "; break;
    case PhoneKind::neighbour: s = "neighbour "; break;
    case PhoneKind::unknown: s = "unknown "; break;
  }
  s += viseme_name(p.first);
  if (p.second) s += "+" + std::string(viseme_name(*p.second));
  if (p.reduced) s += " (reduced)";
  return s;
}

PhoneVisemes sp(V a) { return {PhoneKind::speech, a, std::nullopt, false}; }
PhoneVisemes sp(V a, V b) { return {PhoneKind::speech, a, b, false}; }
PhoneVisemes red(V a) { return {PhoneKind::speech, a, std::nullopt, true}; }
PhoneVisemes nb() { return {PhoneKind::neighbour, V::sil, std::nullopt, false}; }
PhoneVisemes pz() { return {PhoneKind::pause, V::sil, std::nullopt, false}; }

}  // namespace

TEST(Viseme, NamesAreTheMpeg4Oculus15InOrder) {
  const char* names[] = {"sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "ih", "oh", "ou"};
  ASSERT_EQ(kVisemeCount, 15u);
  for (std::size_t i = 0; i < kVisemeCount; ++i) {
    const auto v = static_cast<Viseme>(i);
    EXPECT_EQ(viseme_name(v), names[i]);
    ASSERT_TRUE(viseme_from_name(names[i]).has_value());
    EXPECT_EQ(*viseme_from_name(names[i]), v);
  }
  EXPECT_FALSE(viseme_from_name("pp").has_value());  // case matters
  EXPECT_FALSE(viseme_from_name("").has_value());
  EXPECT_FALSE(viseme_from_name("AA").has_value());
}

// reference-data.md, "espeak-ng 1.51 English mnemonics" and the suggested
// mapping. Mnemonics the suggested mapping does not mention get mien's choice
// (marked "mien").
TEST(Viseme, EveryEnglishMnemonicOfTheReferenceMapsAsSuggested) {
  const std::map<std::string, PhoneVisemes> expected = {
      // vowels
      {"I", sp(V::ih)}, {"E", sp(V::E)}, {"a", sp(V::aa)}, {"0", sp(V::oh)}, {"V", sp(V::aa)},
      {"U", sp(V::ou)}, {"aa", sp(V::aa)}, {"O2", sp(V::oh)}, {"i:", sp(V::ih)}, {"A:", sp(V::aa)},
      {"O:", sp(V::oh)}, {"u:", sp(V::ou)}, {"3:", sp(V::RR)}, {"A@", sp(V::aa)}, {"O@", sp(V::oh)},
      {"o@", sp(V::oh)}, {"U@", sp(V::ou)},
      {"i@", sp(V::ih, V::E)},  // mien: [iə] is two qualities
      {"i@3", sp(V::ih)}, {"e@", sp(V::E)}, {"i", sp(V::ih)}, {"@", red(V::E)}, {"3", red(V::RR)},
      {"e#", sp(V::E)}, {"I#", red(V::ih)}, {"I2", sp(V::ih)}, {"a#", red(V::aa)},
      // diphthongs
      {"eI", sp(V::E, V::ih)}, {"aI", sp(V::aa, V::ih)}, {"OI", sp(V::oh, V::ih)}, {"oU", sp(V::oh, V::ou)},
      {"aU", sp(V::aa, V::ou)},
      // consonants
      {"p", sp(V::PP)}, {"b", sp(V::PP)}, {"t", sp(V::DD)}, {"d", sp(V::DD)}, {"k", sp(V::kk)},
      {"g", sp(V::kk)}, {"m", sp(V::PP)}, {"n", sp(V::nn)}, {"N", sp(V::kk)}, {"f", sp(V::FF)},
      {"v", sp(V::FF)}, {"T", sp(V::TH)}, {"D", sp(V::TH)}, {"s", sp(V::SS)}, {"z", sp(V::SS)},
      {"S", sp(V::CH)}, {"Z", sp(V::CH)}, {"h", nb()}, {"tS", sp(V::CH)}, {"dZ", sp(V::CH)},
      {"l", sp(V::nn)}, {"r", sp(V::RR)}, {"w", sp(V::ou)}, {"j", sp(V::ih)}, {"?", nb()},
      // variants (mien: as their base phoneme)
      {"t#", sp(V::DD)}, {"t2", sp(V::DD)}, {"d#", sp(V::DD)}, {"z#", sp(V::SS)}, {"r-", sp(V::RR)},
      {"w#", sp(V::ou)}, {"l/", sp(V::nn)},
      // pauses
      {"_", pz()}, {"_:", pz()},
  };
  ASSERT_EQ(expected.size(), 66u);  // the whole list of reference-data.md
  for (const auto& [mn, want] : expected) {
    const MnemonicInfo* info = find_english_mnemonic(mn);
    ASSERT_NE(info, nullptr) << mn;
    EXPECT_EQ(show(info->visemes), show(want)) << "mnemonic " << mn;
    EXPECT_EQ(show(visemes_for_mnemonic(mn)), show(want)) << "mnemonic " << mn;
  }
}

TEST(Viseme, MnemonicLookupIgnoresStressAndRejectsUnknown) {
  EXPECT_EQ(show(visemes_for_mnemonic("'oU")), show(sp(V::oh, V::ou)));
  EXPECT_EQ(show(visemes_for_mnemonic(",aI")), show(sp(V::aa, V::ih)));
  EXPECT_EQ(visemes_for_mnemonic("Q").kind, PhoneKind::unknown);
  EXPECT_EQ(visemes_for_mnemonic("").kind, PhoneKind::unknown);
  EXPECT_EQ(visemes_for_mnemonic("oU:").kind, PhoneKind::unknown);
  EXPECT_EQ(find_english_mnemonic("xyz"), nullptr);
}

// Mnemonics whose en-us IPA deliberately maps to something else than the
// (British-based) mnemonic mapping; see viseme.cpp.
const std::map<std::string, std::string> kDeliberate = {
    {"0", "en-us unrounded [ɑː]: aa by IPA"},
    {"0#", "en-us unrounded [ɑː]: aa by IPA"},
    {"02", "en-us [ʌ]: aa by IPA"},
    {"A@", "en-us r-coloured [ɑːɹ]: second half RR"},
    {"O@", "en-us r-coloured [ɔːɹ]: second half RR"},
    {"o@", "en-us r-coloured [oːɹ]: second half RR"},
    {"U@", "en-us r-coloured [ʊɹ]: second half RR"},
    {"e@", "en-us r-coloured [ɛɹ]: second half RR"},
    {"i@3", "en-us r-coloured [ɪɹ]: second half RR"},
    {";", "no IPA: a short empty-IPA segment takes its neighbour's shape"},
};

TEST(Viseme, IpaRouteAgreesWithMnemonicRouteOnTheEnglishTable) {
  std::size_t checked = 0;
  for (const MnemonicInfo& m : english_mnemonics()) {
    const PhoneVisemes by_ipa = visemes_for_ipa(m.ipa);
    const std::string mn(m.mnemonic);
    if (kDeliberate.count(mn) != 0) {
      EXPECT_NE(show(by_ipa), show(m.visemes)) << mn << " is listed as a deliberate difference but agrees";
      if (mn != "0" && mn != "0#" && mn != "02" && mn != ";") {
        EXPECT_EQ(by_ipa.first, m.visemes.first) << mn;  // r-coloured: first halves agree
        ASSERT_TRUE(by_ipa.second.has_value()) << mn;
        EXPECT_EQ(*by_ipa.second, V::RR) << mn;
      }
      continue;
    }
    EXPECT_EQ(show(by_ipa), show(m.visemes)) << "mnemonic " << mn << " ipa [" << m.ipa << "]";
    ++checked;
  }
  EXPECT_GT(checked, 80u);
}

TEST(Viseme, IpaCasesAcrossLanguages) {
  const std::map<std::string, PhoneVisemes> cases = {
      // affricates, with and without tie bar, ligatures
      {"t͡ʃ", sp(V::CH)}, {"tʃ", sp(V::CH)}, {"ʧ", sp(V::CH)}, {"d͡ʒ", sp(V::CH)}, {"dʒ", sp(V::CH)},
      {"ts", sp(V::SS)}, {"t͡s", sp(V::SS)}, {"ʦ", sp(V::SS)}, {"dz", sp(V::SS)}, {"pf", sp(V::FF)},
      {"tɕ", sp(V::CH)}, {"ʈ͡ʂ", sp(V::CH)}, {"t̻͡s̪", sp(V::SS)}, {"tɬ", sp(V::nn)},
      // length, stress, diacritics, modifier letters
      {"iː", sp(V::ih)}, {"ˈa", sp(V::aa)}, {"ˌoː", sp(V::oh)}, {"n̩", sp(V::nn)}, {"i̯", sp(V::ih)},
      {"t̪", sp(V::DD)}, {"tʰ", sp(V::DD)}, {"kʷ", sp(V::kk)}, {"tʲ", sp(V::DD)}, {"ɡʲ", sp(V::kk)},
      {"e̞", sp(V::E)}, {"ʲ", sp(V::ih)}, {"ː", nb()},
      // rhotic vowels
      {"ɚ", red(V::RR)}, {"ɝ", sp(V::RR)}, {"ɜː", sp(V::RR)}, {"ə˞", red(V::RR)},
      // front rounded vowels (de, fr, fi, nl)
      {"y", sp(V::ou)}, {"yː", sp(V::ou)}, {"ʏ", sp(V::ou)}, {"ø", sp(V::oh)}, {"øː", sp(V::oh)},
      {"œ", sp(V::oh)}, {"œy", sp(V::oh, V::ou)}, {"ʉ", sp(V::ou)},
      // nasal vowels (fr, pt)
      {"ɑ̃", sp(V::aa)}, {"ɔ̃", sp(V::oh)}, {"ɛ̃", sp(V::E)}, {"œ̃", sp(V::oh)}, {"ɐ̃ʊ̃", sp(V::aa, V::ou)},
      // uvulars, palatals, fricatives of es/de
      {"ʁ", sp(V::kk)}, {"ʀ", sp(V::kk)}, {"χ", sp(V::kk)}, {"ɲ", sp(V::nn)}, {"ʎ", sp(V::nn)},
      {"β", sp(V::PP)}, {"ð", sp(V::TH)}, {"θ", sp(V::TH)}, {"ɣ", sp(V::kk)}, {"x", sp(V::kk)},
      {"ç", sp(V::CH)}, {"ʝ", sp(V::ih)}, {"ɾ", sp(V::DD)}, {"r", sp(V::RR)}, {"ɹ", sp(V::RR)},
      // labials
      {"ɱ", sp(V::FF)}, {"ʋ", sp(V::FF)}, {"ɸ", sp(V::PP)}, {"ᵐb", sp(V::PP)}, {"w", sp(V::ou)},
      {"ɥ", sp(V::ou)}, {"ʍ", sp(V::ou)}, {"ŋɡ", sp(V::kk)}, {"ŋ", sp(V::kk)},
      // diphthongs and longer
      {"aɪ", sp(V::aa, V::ih)}, {"aʊ", sp(V::aa, V::ou)}, {"eɪ", sp(V::E, V::ih)}, {"ɔɪ", sp(V::oh, V::ih)},
      {"oʊ", sp(V::oh, V::ou)}, {"əʊ", {PhoneKind::speech, V::E, V::ou, false}}, {"ɛɪ", sp(V::E, V::ih)},
      {"uo", sp(V::ou, V::oh)}, {"aɪə", sp(V::aa, V::ih)}, {"aɪɚ", sp(V::aa, V::ih)}, {"ɑːɹ", sp(V::aa, V::RR)},
      {"əl", {PhoneKind::speech, V::E, V::nn, true}}, {"ja", sp(V::ih, V::aa)}, {"iou", sp(V::ih, V::ou)},
      {"aa", sp(V::aa)},
      // glottals and pauses
      {"h", nb()}, {"ʔ", nb()}, {"ɦ", nb()}, {"ħ", nb()}, {"ʔe", sp(V::E)}, {"", pz()}, {"_", pz()},
      {"(en)", nb()},
      // ASCII fall-backs some espeak-ng tables emit in IPA mode
      {"tS", sp(V::CH)}, {"dZ", sp(V::CH)}, {"n^", sp(V::nn)}, {"s.", sp(V::SS)}, {"A", sp(V::aa)},
      {"N", sp(V::kk)}, {"ph", sp(V::PP)}, {"?a", sp(V::aa)}, {"l#", sp(V::nn)}, {"r#", sp(V::RR)},
      {"t[", sp(V::DD)}, {"ε", sp(V::E)}, {"Φ", sp(V::PP)}, {"ᵐ", sp(V::PP)},
  };
  for (const auto& [ipa, want] : cases) {
    EXPECT_EQ(show(visemes_for_ipa(ipa)), show(want)) << "IPA [" << ipa << "]";
  }
}

TEST(Viseme, IpaUnknownAndTruncated) {
  EXPECT_EQ(visemes_for_ipa("☃").kind, PhoneKind::unknown);
  EXPECT_EQ(visemes_for_ipa("a☃").kind, PhoneKind::unknown);
  // espeak-ng cuts names at 8 bytes, possibly inside a character.
  EXPECT_EQ(show(visemes_for_ipa("a\xc9\xaa\xc9")), show(sp(V::aa, V::ih)));
  EXPECT_EQ(show(visemes_for_ipa(std::string_view("t\xcd\xa1\xca\x83", 4))), show(sp(V::DD)));
}

TEST(Viseme, Arpabet) {
  const char* cmu[] = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D", "DH", "EH", "ER", "EY",
                       "F",  "G",  "HH", "IH", "IY", "JH", "K",  "L",  "M", "N",  "NG", "OW", "OY",
                       "P",  "R",  "S",  "SH", "T",  "TH", "UH", "UW", "V", "W",  "Y",  "Z",  "ZH"};
  for (const char* p : cmu) {
    const ArpabetInfo* a = find_arpabet(p);
    ASSERT_NE(a, nullptr) << p;
    // Same visemes as the espeak-ng mnemonic it stands for.
    const MnemonicInfo* m = find_english_mnemonic(a->mnemonic);
    ASSERT_NE(m, nullptr) << p;
    EXPECT_EQ(show(a->visemes), show(m->visemes)) << p;
  }
  auto vis = [](const char* label) { return show(find_arpabet(label)->visemes); };
  EXPECT_EQ(vis("AA1"), show(sp(V::aa)));
  EXPECT_EQ(vis("IY0"), show(sp(V::ih)));
  EXPECT_EQ(vis("AW1"), show(sp(V::aa, V::ou)));
  EXPECT_EQ(vis("AY2"), show(sp(V::aa, V::ih)));
  EXPECT_EQ(vis("EY1"), show(sp(V::E, V::ih)));
  EXPECT_EQ(vis("OW0"), show(sp(V::oh, V::ou)));
  EXPECT_EQ(vis("OY1"), show(sp(V::oh, V::ih)));
  EXPECT_EQ(vis("AH0"), show(red(V::E)));
  EXPECT_EQ(vis("AH1"), show(sp(V::aa)));
  EXPECT_EQ(vis("ER0"), show(red(V::RR)));
  EXPECT_EQ(vis("ER1"), show(sp(V::RR)));
  EXPECT_EQ(vis("HH"), show(nb()));
  EXPECT_EQ(vis("sil"), show(pz()));
  EXPECT_EQ(vis("sp"), show(pz()));
  EXPECT_EQ(vis(""), show(pz()));
  EXPECT_EQ(vis("spn"), show(red(V::E)));
  EXPECT_EQ(vis("aa1"), show(sp(V::aa)));  // case-insensitive
  EXPECT_EQ(std::string(find_arpabet("OW1")->mnemonic), "oU");
  EXPECT_EQ(find_arpabet("XX"), nullptr);
  EXPECT_EQ(find_arpabet("B1"), nullptr);   // stress digits only on vowels
  EXPECT_EQ(find_arpabet("AA3"), nullptr);
}
