// Marks (firmware/host/live/marks.hpp): Polly speech marks and Rhubarb cues
// to a timeline, their errors' places, and the client's clock against the
// session's ticks with a fake clock.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mien/live/marks.hpp"

namespace mien::live {
namespace {

Expected<MarkTimeline> marks_of(const std::string& request) {
  Expected<speech::JsonNode> line = speech::read_json(request);
  if (!line) return line.error();
  const speech::JsonNode* format = line->member("format");
  return read_marks(*line->member("marks"), format != nullptr ? format->text : "");
}

TEST(Marks, PollyVisemesAndWords) {
  const auto t = marks_of(R"({"marks":[{"time":0,"type":"sentence","value":"Hi, Bob?"},)"
                          R"({"time":6,"type":"word","value":"Hi"},{"time":6,"type":"viseme","value":"k"},)"
                          R"({"time":80,"type":"viseme","value":"a"},{"time":300,"type":"word","value":"Bob"},)"
                          R"({"time":300,"type":"viseme","value":"p"},{"time":380,"type":"viseme","value":"O"},)"
                          R"({"time":500,"type":"viseme","value":"p"},{"time":560,"type":"viseme","value":"sil"}]})");
  ASSERT_TRUE(t.ok()) << t.error().message;
  // A pause to the first viseme, then each until the next, then a pause for the lips to close.
  const std::vector<Viseme> want = {Viseme::sil, Viseme::kk, Viseme::aa, Viseme::PP, Viseme::oh, Viseme::PP, Viseme::sil};
  ASSERT_EQ(t->segments.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(t->segments[i].viseme, want[i]) << i;
  EXPECT_DOUBLE_EQ(t->segments[2].start_s, 0.08);
  EXPECT_DOUBLE_EQ(t->segments[2].end_s, 0.3);
  EXPECT_NEAR(t->end_s(), 0.86, 1e-9);
  ASSERT_EQ(t->words.size(), 2u);
  EXPECT_EQ(t->words[1].text, "Bob");
  EXPECT_EQ(t->words[1].punctuation, '?');  // the sentence mark's, on its last word
  EXPECT_DOUBLE_EQ(t->words[0].end_s, 0.3);
}

TEST(Marks, PollyNdjsonTextAndRhubarbCues) {
  const auto polly = marks_of(R"({"marks":"{\"time\":0,\"type\":\"viseme\",\"value\":\"p\"}\n{\"time\":90,\"type\":\"viseme\",\"value\":\"sil\"}\n"})");
  ASSERT_TRUE(polly.ok()) << polly.error().message;
  EXPECT_EQ(polly->segments.front().viseme, Viseme::PP);
  const auto rhubarb = marks_of(R"({"marks":{"mouthCues":[{"start":0.1,"end":0.3,"value":"D"},{"start":0.3,"end":0.5,"value":"X"}]}})");
  ASSERT_TRUE(rhubarb.ok()) << rhubarb.error().message;
  ASSERT_EQ(rhubarb->segments.size(), 3u);  // a pause before the first cue
  EXPECT_EQ(rhubarb->segments[1].viseme, Viseme::aa);
  EXPECT_TRUE(rhubarb->words.empty());
}

TEST(Marks, ErrorsAtTheMarkInTheRequestOrItsText) {
  struct Bad {
    const char* request;
    int line, column;
    const char* says;
  };
  const Bad cases[] = {
      {R"({"marks":[{"time":90,"type":"viseme","value":"p"},{"time":40,"type":"viseme","value":"a"}]})", 1, 59,
       "before the previous one's (90 ms)"},
      {R"({"marks":[{"time":0,"type":"viseme","value":"Q"}]})", 1, 45, "unknown Polly viseme \"Q\""},
      {R"({"marks":[{"time":0,"type":"visem","value":"p"}]})", 1, 28, "did you mean 'viseme'"},
      {R"({"marks":[{"type":"viseme","value":"p"}]})", 1, 11, "no \"time\""},
      {R"({"marks":[{"time":"0","type":"viseme","value":"p"}]})", 1, 19, "a number >= 0 without quotes"},
      {R"({"marks":"{\"time\":0,\"type\":\"viseme\",\"value\":\"p\"}\n{\"time\":5,\"type\":\"viseme\" \"value\":\"a\"}"})", 2, 27,
       "expected ',' or '}'"},
      {R"({"marks":{"mouthCues":[{"start":0,"end":0.2,"value":"Z"}]}})", 1, 53, "unknown Rhubarb mouth shape"},
      {R"({"marks":[]})", 1, 10, "no speech marks"},
      {R"({"marks":[{"time":0,"type":"viseme","value":"p"}],"format":"poly"})", 1, 10, "did you mean 'polly'"},
  };
  for (const Bad& b : cases) {
    const auto t = marks_of(b.request);
    ASSERT_FALSE(t.ok()) << b.request;
    EXPECT_EQ(t.error().at.line, b.line) << b.request << ": " << t.error().message;
    EXPECT_EQ(t.error().at.column, b.column) << b.request << ": " << t.error().message;
    EXPECT_NE(t.error().message.find(b.says), std::string::npos) << t.error().message;
  }
}

TEST(Marks, DropBeforeKeepsTheRestInSync) {
  auto t = marks_of(R"({"marks":[{"time":0,"type":"word","value":"a"},{"time":0,"type":"viseme","value":"a"},)"
                    R"({"time":200,"type":"word","value":"b"},{"time":200,"type":"viseme","value":"p"},)"
                    R"({"time":400,"type":"viseme","value":"sil"}]})");
  ASSERT_TRUE(t.ok());
  drop_before(*t, 0.1);
  EXPECT_DOUBLE_EQ(t->segments.front().start_s, 0.1);  // cut, not moved
  EXPECT_DOUBLE_EQ(t->segments[1].start_s, 0.2);
  ASSERT_EQ(t->words.size(), 1u);
  EXPECT_EQ(t->words[0].index, 1u);
}

// A fake world: the output shows tick k at wall time k / hz; the client's
// clock reads the wall time plus its own epoch; a request arriving at wall
// time w finds the session's now at the tick shown plus the output delay.
struct FakeWorld {
  double client_epoch = 51234.5;  // s: the client's clock at the session's tick 0
  Tick delay = 36;
  std::uint16_t hz = 100;
  double client_clock(double wall) const { return wall + client_epoch; }
  Tick now_at(double wall) const { return static_cast<Tick>(std::floor(wall * hz)) + delay; }
  ClockMapping measured(double sent, double latency) const {
    return ClockMapping{now_at(sent + latency) - delay, client_clock(sent), hz};
  }
};

TEST(Marks, ClientClockMapsToTheTickShown) {
  const FakeWorld world;
  // Sent at wall 2.003 s, the audio to start 0.8 s later on the client's clock: tick 280 shows then.
  const ClockMapping m = world.measured(2.003, 0);
  EXPECT_EQ(m.tick_of(world.client_clock(2.803)), 280);
  // The mapping is the offset: any later time of the same client maps the same way.
  EXPECT_EQ(m.tick_of(world.client_clock(10.0)), 1000);
  // A network latency makes the lips late by as much (counted as 0).
  EXPECT_EQ(world.measured(2.0, 0.055).tick_of(world.client_clock(2.8)), 285);
}

TEST(Marks, PlacementEarlyOnTimeAndLate) {
  const std::uint16_t hz = 100;
  // Early (the audio starts after the earliest tick): in sync, nothing lost.
  MarksPlacement p = place_marks(300, 250 * 256, hz);
  EXPECT_EQ(p.base, 300);
  EXPECT_EQ(p.late_s, 0);
  // On time.
  p = place_marks(250, 250 * 256, hz);
  EXPECT_EQ(p.late_s, 0);
  // Late: still at the audio's start (in sync), the first 0.42 s not shown.
  p = place_marks(208, 250 * 256, hz);
  EXPECT_EQ(p.base, 208);
  EXPECT_NEAR(p.late_s, 0.42, 1e-12);
}

}  // namespace
}  // namespace mien::live
