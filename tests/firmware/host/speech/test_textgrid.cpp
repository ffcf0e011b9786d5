// Praat TextGrid import (Montreal Forced Aligner output).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>

#include "mien/speech/textgrid.hpp"

using namespace mien::speech;
using mien::Viseme;  // the engine's viseme set (mien/engine/viseme.hpp)
using mien::Expected;
using V = Viseme;

namespace {

const std::string kData = MIEN_SPEECH_TEST_DATA;

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// 1-based line of the n-th (0-based) line containing `needle`.
std::size_t line_of(const std::string& text, const std::string& needle, int nth = 0) {
  std::size_t line = 1, pos = 0;
  int seen = 0;
  while (pos <= text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::string l = text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    if (l.find(needle) != std::string::npos && seen++ == nth) return line;
    if (eol == std::string::npos) break;
    pos = eol + 1;
    ++line;
  }
  return 0;
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

void expect_hello(const TextGridPhones& t) {
  EXPECT_EQ(t.tier_name, "phones");
  EXPECT_DOUBLE_EQ(t.xmin, 0.0);
  EXPECT_DOUBLE_EQ(t.xmax, 1.0);
  const auto& s = t.segments;
  ASSERT_EQ(s.size(), 10u);
  const char* phonemes[] = {"_", "h", "@", "l", "oU", "w", "3:", "l", "d", "_"};
  const V visemes[] = {V::sil, V::E, V::E, V::nn, V::oh, V::ou, V::RR, V::nn, V::DD, V::sil};
  const double starts[] = {0, 0.05, 0.12, 0.18, 0.25, 0.4, 0.48, 0.62, 0.68, 0.75};
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(s[i].phoneme, phonemes[i]) << i;
    EXPECT_EQ(s[i].viseme, visemes[i]) << i;
    EXPECT_DOUBLE_EQ(s[i].start_s, starts[i]) << i;
    EXPECT_DOUBLE_EQ(s[i].end_s, i + 1 < 10 ? starts[i + 1] : 1.0) << i;
  }
  EXPECT_TRUE(s[1].borrowed);  // HH takes AH0's shape
  EXPECT_TRUE(s[2].reduced);   // AH0 is the schwa
  ASSERT_TRUE(s[4].second_half.has_value());  // OW1 is a diphthong
  EXPECT_EQ(*s[4].second_half, V::ou);
  EXPECT_EQ(s[4].ipa, "oʊ");
  EXPECT_EQ(s[0].ipa, "_");
}

}  // namespace

TEST(TextGrid, MfaLongFormat) {
  Expected<TextGridPhones> r = read_textgrid(kData + "/hello_mfa.TextGrid");
  ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
  expect_hello(*r);
}

TEST(TextGrid, ShortFormatGivesTheSame) {
  Expected<TextGridPhones> r = read_textgrid(kData + "/hello_short.TextGrid");
  ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
  expect_hello(*r);
}

TEST(TextGrid, Utf16AndBom) {
  const std::string utf8 = slurp(kData + "/hello_mfa.TextGrid");
  std::string le = "\xFF\xFE";
  std::string be = "\xFE\xFF";
  for (char c : utf8) {  // the file is ASCII
    le.push_back(c);
    le.push_back('\0');
    be.push_back('\0');
    be.push_back(c);
  }
  for (const std::string& text : {le, be, "\xEF\xBB\xBF" + utf8, replace_once(utf8, "\n", "\r\n")}) {
    Expected<TextGridPhones> r = parse_textgrid(text);
    ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
    expect_hello(*r);
  }
}

TEST(TextGrid, TierNamedLikePhonesPointTiersIpaLabels) {
  Expected<TextGridPhones> r = read_textgrid(kData + "/speakers.TextGrid");
  ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
  EXPECT_EQ(r->tier_name, "Speaker1 - phones");
  const auto& s = r->segments;
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0].viseme, V::sil);
  EXPECT_EQ(s[1].viseme, V::PP);
  EXPECT_EQ(s[2].viseme, V::aa);
  EXPECT_EQ(s[3].viseme, V::PP);  // lower-case ARPAbet
  EXPECT_EQ(s[4].viseme, V::aa);  // "aj": an IPA label (MFA's IPA models)
  ASSERT_TRUE(s[4].second_half.has_value());
  EXPECT_EQ(*s[4].second_half, V::ih);
  EXPECT_EQ(s[4].ipa, "aj");
  EXPECT_EQ(s[5].viseme, V::sil);  // sp
  EXPECT_DOUBLE_EQ(s[5].end_s, 0.9);
}

TEST(TextGrid, GapsAreSilenceAndPausesMerge) {
  std::string t = slurp(kData + "/hello_mfa.TextGrid");
  // Make the W interval start later (gap 0.40-0.42) and the D one a pause.
  t = replace_once(t, "            xmin = 0.4 \n            xmax = 0.48 ", "            xmin = 0.42 \n            xmax = 0.48 ");
  t = replace_once(t, "text = \"D\"", "text = \"sp\"");
  Expected<TextGridPhones> r = parse_textgrid(t);
  ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
  const auto& s = r->segments;
  ASSERT_EQ(s.size(), 10u);  // + gap, - the merged sp/""
  EXPECT_EQ(s[5].viseme, V::sil);
  EXPECT_DOUBLE_EQ(s[5].start_s, 0.4);
  EXPECT_DOUBLE_EQ(s[5].end_s, 0.42);
  EXPECT_EQ(s[9].viseme, V::sil);
  EXPECT_DOUBLE_EQ(s[9].start_s, 0.68);
  EXPECT_DOUBLE_EQ(s[9].end_s, 1.0);
}

struct Bad {
  std::string name;
  std::string text;
  std::size_t line;
  std::string message_part;
};

TEST(TextGrid, ErrorsGiveTheLine) {
  const std::string good = slurp(kData + "/hello_mfa.TextGrid");
  const std::string short_good = slurp(kData + "/hello_short.TextGrid");
  std::vector<Bad> cases;
  cases.push_back({"not praat", "hello world\n", 1, "not a Praat TextGrid"});
  cases.push_back({"empty", "", 1, "not a Praat TextGrid"});
  cases.push_back({"other class", replace_once(good, "\"TextGrid\"", "\"Sound\""), 2, "not a TextGrid"});
  {
    const std::string t = replace_once(good, "xmax = 0.18 ", "xmax = 0.1x8 ");
    cases.push_back({"bad number", t, line_of(t, "0.1x8"), "malformed number"});
  }
  {
    const std::string t = replace_once(good, "xmax = 0.12 ", "xmax = ");
    // The next token ("text") is taken as the value.
    cases.push_back({"missing number", t, line_of(t, "text = \"HH\""), "malformed number"});
  }
  {
    const std::string t = replace_once(good, "text = \"OW1\"", "text = \"XX1\"");
    cases.push_back({"unknown label", t, line_of(t, "XX1"), "unknown phone label \"XX1\""});
  }
  {
    const std::string t = replace_once(good, "name = \"phones\"", "name = \"segments\"");
    cases.push_back({"no phone tier", t, line_of(t, "size = 2"), "no phone tier"});
  }
  {
    const std::string t = replace_once(good, "            xmin = 0.68 \n            xmax = 0.75 ",
                                       "            xmin = 0.68 \n            xmax = 0.6 ");
    cases.push_back({"backwards", t, line_of(t, "xmin = 0.68"), "before it starts"});
  }
  {
    const std::string t = replace_once(good, "            xmin = 0.62 \n            xmax = 0.68 ",
                                       "            xmin = 0.55 \n            xmax = 0.68 ");
    cases.push_back({"overlap", t, line_of(t, "xmin = 0.55"), "before the previous one ends"});
  }
  {
    const std::string t = good.substr(0, good.find("text = \"ER1\""));
    // Reported at the end of the file.
    cases.push_back({"truncated", t, static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n')) + 1,
                     "unexpected end of file"});
  }
  {
    const std::string t = replace_once(good, "text = \"L\"", "text = \"L");
    cases.push_back({"unterminated string", t, line_of(t, "text = \"L"), "unterminated string"});
  }
  {
    const std::string t = replace_once(good, "intervals: size = 10 ", "intervals: size = 1.5 ");
    cases.push_back({"bad count", t, line_of(t, "size = 1.5"), "malformed count"});
  }
  {
    const std::string t = replace_once(short_good, "0.48\n", "0,48\n");
    cases.push_back({"short format bad number", t, line_of(t, "0,48"), "malformed number"});
  }
  {
    const std::string t = replace_once(good, "\"IntervalTier\"", "\"SomeTier\"");
    cases.push_back({"unknown tier class", t, line_of(t, "SomeTier"), "unknown tier class"});
  }
  for (const Bad& b : cases) {
    Expected<TextGridPhones> r = parse_textgrid(b.text);
    ASSERT_FALSE(r) << b.name;
    EXPECT_EQ(r.error().at.line, static_cast<int>(b.line)) << b.name << ": " << r.error().message;
    EXPECT_NE(r.error().message.find(b.message_part), std::string::npos) << b.name << ": " << r.error().message;
  }
}

TEST(TextGrid, UnreadableFile) {
  Expected<TextGridPhones> r = read_textgrid(kData + "/does-not-exist.TextGrid");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().at.line, 0);
  EXPECT_NE(r.error().message.find("does-not-exist.TextGrid: cannot open"), std::string::npos) << r.error().message;
  Expected<TextGridPhones> d = read_textgrid(kData);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("directory"), std::string::npos) << d.error().message;
}

// ---- Montreal Forced Aligner 2.x/3.x with IPA phone sets ----

namespace {

// UTF-8 -> UTF-16 with BOM (the fixtures are all in the BMP).
std::string to_utf16(const std::string& utf8, bool big_endian) {
  std::string out = big_endian ? "\xFE\xFF" : "\xFF\xFE";
  for (std::size_t i = 0; i < utf8.size();) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    char32_t cp = c;
    std::size_t n = 1;
    if (c >= 0xE0) {
      cp = ((c & 0x0Fu) << 12) | ((static_cast<unsigned char>(utf8[i + 1]) & 0x3Fu) << 6) |
           (static_cast<unsigned char>(utf8[i + 2]) & 0x3Fu);
      n = 3;
    } else if (c >= 0xC0) {
      cp = ((c & 0x1Fu) << 6) | (static_cast<unsigned char>(utf8[i + 1]) & 0x3Fu);
      n = 2;
    }
    i += n;
    const char hi = static_cast<char>(cp >> 8), lo = static_cast<char>(cp & 0xFFu);
    out += big_endian ? std::string{hi, lo} : std::string{lo, hi};
  }
  return out;
}

}  // namespace

TEST(TextGridMfa, EnglishMfaIpaWithUtteranceWordAndPhoneTiers) {
  Expected<TextGridPhones> r = read_textgrid(kData + "/mfa3_english_ipa.TextGrid");
  ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
  EXPECT_EQ(r->tier_name, "phones");  // not "utterances" or "words"
  const auto& s = r->segments;
  // "" m ej b iː sp b ɑ b m uː v d "" spn f aj v f iː tʰ sil
  ASSERT_EQ(s.size(), 22u);
  const V visemes[] = {V::sil, V::PP, V::E,  V::PP, V::ih, V::sil, V::PP, V::aa, V::PP, V::PP, V::ou,
                       V::FF,  V::DD, V::sil, V::E, V::FF, V::aa, V::FF, V::FF, V::ih, V::DD, V::sil};
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s[i].viseme, visemes[i]) << i << " " << s[i].ipa;
  EXPECT_EQ(s[2].ipa, "ej");
  ASSERT_TRUE(s[2].second_half.has_value());
  EXPECT_EQ(*s[2].second_half, V::ih);
  EXPECT_EQ(s[14].phoneme, "@");  // spn: a weak neutral vowel
  EXPECT_TRUE(s[14].reduced);
  EXPECT_DOUBLE_EQ(s[5].start_s, 0.72);  // sp
  EXPECT_DOUBLE_EQ(s[5].end_s, 0.8);
  EXPECT_DOUBLE_EQ(s[13].start_s, 1.55);  // ""
  EXPECT_DOUBLE_EQ(s.back().end_s, 3.0);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_DOUBLE_EQ(s[i].start_s, s[i - 1].end_s) << i;
}

struct LabelCase {
  const char* label;
  V first;
  std::optional<V> second;
};

// Labels of MFA's IPA models across languages: diacritics (dental, aspirated,
// syllabic, nasalised, labialised, palatalised), length marks, one-label
// affricates, diphthongs written with glides (ej ow aj aw ɔj).
TEST(TextGridMfa, IpaLabelsOfMfaModelsGoThroughTheIpaRoute) {
  const LabelCase cases[] = {
      {"d̪", V::DD, {}},  {"t̪", V::DD, {}},  {"tʰ", V::DD, {}},  {"ɾ", V::DD, {}},       {"ɣ", V::kk, {}},
      {"ʎ", V::nn, {}},  {"aː", V::aa, {}},  {"tʃ", V::CH, {}},  {"dʒ", V::CH, {}},      {"ɟʝ", V::ih, {}},
      {"n̩", V::nn, {}},  {"ɫ̩", V::nn, {}},  {"m̩", V::PP, {}},  {"ɚ", V::RR, {}},       {"ow", V::oh, V::ou},
      {"ej", V::E, V::ih}, {"aj", V::aa, V::ih}, {"aw", V::aa, V::ou}, {"ɔj", V::oh, V::ih}, {"ç", V::CH, {}},
      {"ʔ", V::kk, {}},  // glottal stop: the next phone's shape (x)
      {"x", V::kk, {}},  {"β", V::PP, {}},   {"ð", V::TH, {}},   {"ɲ", V::nn, {}},       {"r", V::RR, {}},
      {"ʁ", V::kk, {}},  {"y", V::ou, {}},   {"øː", V::oh, {}},  {"ɛː", V::E, {}},       {"ɒː", V::oh, {}},
      {"ʉː", V::ou, {}}, {"cʰ", V::kk, {}},  {"ɟ", V::kk, {}},   {"ɡʷ", V::kk, {}},      {"kʷ", V::kk, {}},
      {"pʲ", V::PP, {}}, {"tʲ", V::DD, {}},  {"ɾ̃", V::DD, {}},  {"ŋ", V::kk, {}},       {"θ", V::TH, {}},
      {"ʃ", V::CH, {}},  {"ʒ", V::CH, {}},   {"ɹ", V::RR, {}},   {"ɐ", V::aa, {}},       {"ə", V::E, {}},
      {"ɪ", V::ih, {}},  {"ʊ", V::ou, {}},   {"ɑː", V::aa, {}},  {"ɔ", V::oh, {}},       {"e", V::E, {}},
      {"o", V::oh, {}},  {"u", V::ou, {}},   {"i", V::ih, {}},   {"a", V::aa, {}},       {"pf", V::FF, {}},
      {"ts", V::SS, {}}, {"ɕ", V::CH, {}},   {"ʑ", V::CH, {}},   {"ɕː", V::CH, {}},      {"ʋ", V::FF, {}},
      {"ɱ", V::FF, {}},  {"l̩", V::nn, {}},  {"s̪", V::SS, {}},  {"ʝ", V::ih, {}},       {"ʈʂ", V::CH, {}},
  };
  Expected<TextGridPhones> r = read_textgrid(kData + "/mfa_ipa_labels.TextGrid");
  ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
  const auto& s = r->segments;
  ASSERT_EQ(s.size(), std::size(cases) + 2);  // + the opening and closing silence
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    const Segment& seg = s[i + 1];
    EXPECT_EQ(seg.ipa, cases[i].label) << i;
    EXPECT_EQ(seg.viseme, cases[i].first) << cases[i].label;
    EXPECT_EQ(seg.second_half, cases[i].second) << cases[i].label;
    EXPECT_DOUBLE_EQ(seg.start_s, 0.1 * static_cast<double>(i + 1)) << cases[i].label;
  }
}

TEST(TextGridMfa, Utf16LeBeAndBomReadTheSameAsUtf8) {
  const std::string utf8 = slurp(kData + "/mfa_ipa_labels.TextGrid");
  Expected<TextGridPhones> ref = parse_textgrid(utf8);
  ASSERT_TRUE(ref);
  // Praat's own UTF-16 file (long format), and the short one re-encoded.
  Expected<TextGridPhones> praat = read_textgrid(kData + "/mfa_ipa_labels_utf16.TextGrid");
  ASSERT_TRUE(praat) << praat.error().message << " line " << praat.error().at.line;
  for (const std::string& text :
       {to_utf16(utf8, false), to_utf16(utf8, true), "\xEF\xBB\xBF" + utf8, replace_once(utf8, "\n", "\r\n")}) {
    Expected<TextGridPhones> r = parse_textgrid(text);
    ASSERT_TRUE(r) << r.error().message << " line " << r.error().at.line;
    ASSERT_EQ(r->segments.size(), ref->segments.size());
    for (std::size_t i = 0; i < r->segments.size(); ++i) {
      EXPECT_EQ(r->segments[i].ipa, ref->segments[i].ipa) << i;
      EXPECT_EQ(praat->segments[i].ipa, ref->segments[i].ipa) << i;
      EXPECT_DOUBLE_EQ(r->segments[i].start_s, ref->segments[i].start_s) << i;
    }
  }
}

TEST(TextGridMfa, TierByName) {
  TextGridOptions o;
  o.tier = "words";  // not a phone tier, but asked for: its labels are read as phones
  const std::string text = slurp(kData + "/mfa3_english_ipa.TextGrid");
  Expected<TextGridPhones> w = parse_textgrid(text, o);
  ASSERT_FALSE(w);  // "maybe" reads as IPA letters, but "<unk>" is no phone label
  EXPECT_NE(w.error().message.find("unknown phone label \"<unk>\""), std::string::npos) << w.error().message;
  o.tier = "phones";
  Expected<TextGridPhones> p = parse_textgrid(text, o);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->tier_name, "phones");
  o.tier = "Phones";  // exact names only
  Expected<TextGridPhones> miss = parse_textgrid(text, o);
  ASSERT_FALSE(miss);
  EXPECT_TRUE(miss.error().in_request);
  EXPECT_EQ(miss.error().at.line, 0);
  EXPECT_NE(miss.error().message.find("no tier named \"Phones\""), std::string::npos) << miss.error().message;
}

TEST(TextGridMfa, UnknownLabelAndBrokenFilesGiveLineAndColumn) {
  const std::string text = slurp(kData + "/mfa3_english_ipa.TextGrid");
  {
    const std::string t = replace_once(text, "text = \"aj\" ", "text = \"a\xE2\x82\xAC\" ");  // a€
    Expected<TextGridPhones> r = parse_textgrid(t);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().at.line, static_cast<int>(line_of(t, "a\xE2\x82\xAC")));
    EXPECT_EQ(r.error().at.column, 20);  // the opening quote: 12 spaces, "text = "
    EXPECT_NE(r.error().message.find("unknown phone label \"a\xE2\x82\xAC\""), std::string::npos);
    // The same in UTF-16: lines and columns count characters, not bytes.
    Expected<TextGridPhones> r16 = parse_textgrid(to_utf16(t, false));
    ASSERT_FALSE(r16);
    EXPECT_EQ(r16.error().at.line, r.error().at.line);
    EXPECT_EQ(r16.error().at.column, r.error().at.column);
  }
  {
    const std::string t = replace_once(text, "xmax = 0.39 ", "xmax = 0.3ə9 ");
    Expected<TextGridPhones> r = parse_textgrid(t);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().at.line, static_cast<int>(line_of(t, "0.3ə9")));
    EXPECT_EQ(r.error().at.column, 20);
    EXPECT_NE(r.error().message.find("malformed number"), std::string::npos);
  }
}
