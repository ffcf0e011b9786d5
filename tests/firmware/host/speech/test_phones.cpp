// phones="h:80 @:60 ..." strings.
#include <gtest/gtest.h>

#include "mien/speech/phones.hpp"

using namespace mien::speech;
using mien::Viseme;  // the engine's viseme set (mien/engine/viseme.hpp)
using mien::Expected;
using V = Viseme;

TEST(Phones, IssueExample) {
  Expected<std::vector<Segment>> r = parse_phones("h:80 @:60 l:70 oU:250 _:100");
  ASSERT_TRUE(r) << r.error().message;
  const std::vector<Segment>& s = *r;
  ASSERT_EQ(s.size(), 5u);
  const double starts[] = {0.0, 0.08, 0.14, 0.21, 0.46};
  const double ends[] = {0.08, 0.14, 0.21, 0.46, 0.56};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(s[i].start_s, starts[i]) << i;
    EXPECT_DOUBLE_EQ(s[i].end_s, ends[i]) << i;
    if (i + 1 < 5) {
      EXPECT_EQ(s[i].end_s, s[i + 1].start_s);
    }
  }
  EXPECT_EQ(s[0].phoneme, "h");
  EXPECT_TRUE(s[0].borrowed);
  EXPECT_EQ(s[0].viseme, V::E);  // takes the following schwa's shape
  EXPECT_EQ(s[1].phoneme, "@");
  EXPECT_EQ(s[1].viseme, V::E);
  EXPECT_TRUE(s[1].reduced);
  EXPECT_EQ(s[2].viseme, V::nn);
  EXPECT_EQ(s[3].phoneme, "oU");
  EXPECT_EQ(s[3].ipa, "oʊ");
  EXPECT_EQ(s[3].viseme, V::oh);
  ASSERT_TRUE(s[3].second_half.has_value());
  EXPECT_EQ(*s[3].second_half, V::ou);
  EXPECT_EQ(s[4].phoneme, "_");
  EXPECT_EQ(s[4].ipa, "_");
  EXPECT_EQ(s[4].viseme, V::sil);
}

TEST(Phones, ColonsStressWhitespaceDecimals) {
  Expected<std::vector<Segment>> r = parse_phones("  _:50\ti::120\n'oU:100 ,aI:80.5  _::30 ?:20 p:10 ");
  ASSERT_TRUE(r) << r.error().message;
  const std::vector<Segment>& s = *r;
  ASSERT_EQ(s.size(), 7u);
  EXPECT_EQ(s[0].phoneme, "_");
  EXPECT_EQ(s[1].phoneme, "i:");
  EXPECT_DOUBLE_EQ(s[1].duration_s(), 0.120);
  EXPECT_EQ(s[2].phoneme, "oU");
  EXPECT_EQ(s[3].phoneme, "aI");
  EXPECT_NEAR(s[3].duration_s(), 0.0805, 1e-12);
  EXPECT_EQ(s[4].phoneme, "_");  // "_:" for 30 ms
  EXPECT_TRUE(s[5].borrowed);
  EXPECT_EQ(s[5].viseme, V::PP);  // ? before p
  EXPECT_DOUBLE_EQ(s.back().end_s, 0.4105);
}

TEST(Phones, GlottalBeforePauseTakesThePrevious) {
  Expected<std::vector<Segment>> r = parse_phones("aI:100 h:50 _:100");
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)[1].viseme, V::ih);  // second half of aI
  Expected<std::vector<Segment>> alone = parse_phones("h:50");
  ASSERT_TRUE(alone);
  EXPECT_EQ((*alone)[0].viseme, V::sil);
}

struct BadCase {
  const char* text;
  std::size_t offset;
  const char* message_part;
};

TEST(Phones, ErrorsCarryTheCharacterOffset) {
  const BadCase cases[] = {
      {"h:80 Q:60", 5, "unknown espeak-ng English phoneme 'Q'"},
      {"h:0", 2, "> 0"},
      {"h:80 @:-5", 7, "> 0"},
      {"h:abc", 2, "bad duration"},
      {"h:80 l:7x", 7, "bad duration"},
      {"h:1e3", 2, "bad duration"},
      {"h:nan", 2, "bad duration"},
      {"h80", 0, "PHONEME:MILLISECONDS"},
      {"h:80 garbage", 5, "PHONEME:MILLISECONDS"},
      {"h:", 2, "missing duration"},
      {":80", 0, "missing phoneme"},
      {"", 0, "no phonemes"},
      {"   ", 0, "no phonemes"},
      {"oU:250 ɐ:10", 7, "unknown"},
      {"h:80 p:8é", 7, "bad duration"},
      {"h:60000.5 @:60", 2, "longer than a minute"},
      // found by fuzz_phones (tests/fuzz/regressions/phones): the huge
      // duration left the next phoneme no length in the running sum.
      {"h:89999999999999999999 @:60 l:70 oU:250", 2, "longer than a minute"},
  };
  for (const BadCase& c : cases) {
    Expected<std::vector<Segment>> r = parse_phones(c.text);
    ASSERT_FALSE(r) << c.text;
    EXPECT_EQ(r.error().at.column, static_cast<int>(c.offset) + 1) << c.text << ": " << r.error().message;
    EXPECT_NE(r.error().message.find(c.message_part), std::string::npos) << c.text << ": " << r.error().message;
    EXPECT_EQ(r.error().at.line, 1);  // the phones string is line 1
  }
}
