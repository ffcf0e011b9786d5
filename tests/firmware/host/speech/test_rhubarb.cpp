// Rhubarb Lip Sync's mouth cues (TSV and JSON) as segments.
#include <gtest/gtest.h>

#include <string>

#include "mien/speech/rhubarb.hpp"

using namespace mien::speech;
using mien::Viseme;  // the engine's viseme set (mien/engine/viseme.hpp)
using mien::Expected;
using V = Viseme;

namespace {
const std::string kData = MIEN_SPEECH_TEST_DATA;
}

TEST(Rhubarb, ShapesMapToVisemes) {
  const std::pair<const char*, V> cases[] = {{"A", V::PP}, {"B", V::SS}, {"C", V::E},  {"D", V::aa}, {"E", V::oh},
                                             {"F", V::ou}, {"G", V::FF}, {"H", V::nn}, {"X", V::sil}};
  for (const auto& [shape, v] : cases) EXPECT_EQ(rhubarb_viseme(shape), v) << shape;
  EXPECT_FALSE(rhubarb_viseme("I"));
  EXPECT_FALSE(rhubarb_viseme("a"));
  EXPECT_FALSE(rhubarb_viseme("AB"));
}

TEST(Rhubarb, JsonAndTsvGiveTheSameSegments) {
  Expected<std::vector<Segment>> j = read_rhubarb(kData + "/bob_me_wow.json");
  Expected<std::vector<Segment>> t = read_rhubarb(kData + "/bob_me_wow.tsv");
  ASSERT_TRUE(j) << j.error().message << " at " << j.error().at.line << ":" << j.error().at.column;
  ASSERT_TRUE(t) << t.error().message << " at " << t.error().at.line << ":" << t.error().at.column;
  ASSERT_EQ(j->size(), 13u);
  ASSERT_EQ(t->size(), j->size());
  const V visemes[] = {V::sil, V::PP, V::aa, V::PP, V::sil, V::PP, V::E, V::SS, V::sil, V::ou, V::aa, V::ou, V::sil};
  for (std::size_t i = 0; i < j->size(); ++i) {
    EXPECT_EQ((*j)[i].viseme, visemes[i]) << i;
    EXPECT_EQ((*t)[i].viseme, visemes[i]) << i;
    EXPECT_DOUBLE_EQ((*j)[i].start_s, (*t)[i].start_s) << i;
    EXPECT_DOUBLE_EQ((*j)[i].end_s, (*t)[i].end_s) << i;
  }
  EXPECT_EQ((*j)[1].phoneme, "A");
  EXPECT_EQ((*j)[0].phoneme, "_");
  EXPECT_DOUBLE_EQ(j->back().end_s, 2.1);  // the TSV's last line is the end
}

TEST(Rhubarb, PausesMergeAndGapsAreSilence) {
  Expected<std::vector<Segment>> r = parse_rhubarb(
      R"({"mouthCues": [{"start": 0, "end": 0.1, "value": "X"}, {"start": 0.1, "end": 0.2, "value": "X"},
          {"start": 0.3, "end": 0.4, "value": "A"}]})",
      RhubarbFormat::json);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0].viseme, V::sil);
  EXPECT_DOUBLE_EQ((*r)[0].end_s, 0.3);
  EXPECT_EQ((*r)[1].viseme, V::PP);
}

struct BadCue {
  const char* name;
  std::string text;
  RhubarbFormat format;
  std::size_t line, column;
  const char* message;
};

TEST(Rhubarb, ErrorsGiveLineAndColumn) {
  using F = RhubarbFormat;
  const BadCue cases[] = {
      {"unknown shape json", "{\"mouthCues\": [\n  {\"start\": 0, \"end\": 0.1, \"value\": \"Q\"}\n]}", F::json, 2, 37,
       "unknown Rhubarb mouth shape \"Q\""},
      {"unknown shape tsv", "0.00\tX\n0.10\tQ\n0.20\tX\n", F::tsv, 2, 6, "unknown Rhubarb mouth shape \"Q\""},
      {"bad time tsv", "0.00\tX\n0.1o\tA\n0.20\tX\n", F::tsv, 2, 1, "malformed time"},
      {"no tab", "0.00 X\n", F::tsv, 1, 1, "SECONDS<TAB>SHAPE"},
      {"backwards tsv", "0.00\tX\n0.30\tA\n0.20\tX\n", F::tsv, 3, 1, "before the previous"},
      {"one line", "0.00\tX\n", F::tsv, 1, 1, "no mouth cues"},
      {"truncated json", "{\"mouthCues\": [\n  {\"start\": 0, \"end\": 0.1, \"value\": \"A\"}", F::json, 2, 41,
       "expected ',' or ']'"},
      {"no cues", "{\"metadata\": {}}", F::json, 1, 1, "no \"mouthCues\""},
      {"missing end", "{\"mouthCues\": [{\"start\": 0, \"value\": \"A\"}]}", F::json, 1, 16, "no \"end\""},
      {"string time", "{\"mouthCues\": [{\"start\": \"0\", \"end\": 1, \"value\": \"A\"}]}", F::json, 1, 26,
       "\"start\" must be seconds"},
      {"overlap", "{\"mouthCues\": [{\"start\": 0, \"end\": 1, \"value\": \"A\"},\n {\"start\": 0.5, \"end\": 2, \"value\": \"D\"}]}",
       F::json, 2, 2, "before the previous one ends"},
      {"ends before start", "{\"mouthCues\": [{\"start\": 1, \"end\": 0.5, \"value\": \"A\"}]}", F::json, 1, 16,
       "ends before it starts"},
      {"trailing", "{\"mouthCues\": []} x", F::json, 1, 19, "unexpected text"},
      {"empty cues", "{\"mouthCues\": []}", F::json, 1, 15, "no mouth cues"},
  };
  for (const BadCue& b : cases) {
    Expected<std::vector<Segment>> r = parse_rhubarb(b.text, b.format);
    ASSERT_FALSE(r) << b.name;
    EXPECT_EQ(r.error().at.line, static_cast<int>(b.line)) << b.name << ": " << r.error().message;
    EXPECT_EQ(r.error().at.column, static_cast<int>(b.column)) << b.name << ": " << r.error().message;
    EXPECT_NE(r.error().message.find(b.message), std::string::npos) << b.name << ": " << r.error().message;
  }
  Expected<std::vector<Segment>> missing = read_rhubarb(kData + "/no-such-cues.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().at.line, 0);
}
