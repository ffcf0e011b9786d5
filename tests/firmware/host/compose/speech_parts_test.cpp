// The steps of resolve_speech, each alone: the timeline (order, overlap, the
// lip clock), script time, the Q8 lip segments (diphthongs, cuts at 0), the
// tick at rest and the audio track. No espeak-ng: hand-made utterances.
#include <gtest/gtest.h>

#include <vector>

#include "mien/compose/detail/speech_parts.hpp"

namespace mien::compose::detail {
namespace {

speech::Segment seg(double start, double end, Viseme v) {
  speech::Segment s;
  s.start_s = start;
  s.end_s = end;
  s.viseme = v;
  return s;
}

script::UtteranceSpec spec_at(int line, double time) {
  script::UtteranceSpec u;
  u.at = {line, 1};
  u.time = time;
  return u;
}

PendingUtterance pending_of(const script::UtteranceSpec& u, std::vector<speech::Segment> segments) {
  PendingUtterance p;
  p.spec = &u;
  p.offset = u.time;
  p.segments = std::move(segments);
  return p;
}

TEST(SpeechTimeline, SortsByStartAndAcceptsUtterancesThatFollowEachOther) {
  const auto first = spec_at(1, 1.0), second = spec_at(2, 0.0);
  std::vector<PendingUtterance> pending{pending_of(first, {seg(0, 0.5, Viseme::aa)}),
                                        pending_of(second, {seg(0, 1.0, Viseme::PP)})};
  EXPECT_TRUE(place_on_timeline(pending, 100).empty());
  EXPECT_EQ(pending[0].spec, &second);
  EXPECT_EQ(pending[1].spec, &first);
}

TEST(SpeechTimeline, AnOverlapIsReportedAtTheLaterUtterance) {
  const auto a = spec_at(1, 0.0), b = spec_at(2, 0.5);
  std::vector<PendingUtterance> pending{pending_of(a, {seg(0, 1.0, Viseme::aa)}),
                                        pending_of(b, {seg(0, 0.5, Viseme::PP)})};
  const auto errors = place_on_timeline(pending, 100);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].at.line, 2);
  EXPECT_NE(errors[0].message.find("overlaps the one at line 1"), std::string::npos) << errors[0].message;
}

TEST(SpeechTimeline, SpeechPastTheLipClockIsRefused) {
  const auto a = spec_at(3, 0.0);
  const double end_s = static_cast<double>(kMaxLipTick) / 100 + 1;
  std::vector<PendingUtterance> pending{pending_of(a, {seg(0, end_s, Viseme::aa)})};
  const auto errors = place_on_timeline(pending, 100);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("the lip channel's clock"), std::string::npos) << errors[0].message;
}

TEST(SpeechScriptTime, OffsetsEveryTimeAndCutsTheLeadInAtZero) {
  const auto u = spec_at(1, 0.05);
  PendingUtterance p = pending_of(u, {seg(0, 0.1, Viseme::sil), seg(0.1, 0.3, Viseme::aa)});
  p.offset = -0.1;  // a 0.1 s lead-in before time 0
  const ResolvedUtterance r = to_script_time(p);
  ASSERT_EQ(r.segments.size(), 1u);  // the lead-in is cut to nothing
  EXPECT_DOUBLE_EQ(r.segments[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(r.segments[0].end_s, 0.2);
}

TEST(SpeechLipSegments, Q8TicksWithDiphthongsHalvedAndSliversLeftOut) {
  speech::Segment diphthong = seg(0.10, 0.20, Viseme::aa);
  diphthong.second_half = Viseme::ih;
  diphthong.reduced = true;
  std::vector<LipSegment> out;
  append_lip_segments({diphthong, seg(0.20, 0.200001, Viseme::PP), seg(0.20, 0.25, Viseme::FF)}, 7, 100, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].start, 10 * 256);
  EXPECT_EQ(out[0].end, 15 * 256);
  EXPECT_EQ(out[0].viseme, Viseme::aa);
  EXPECT_TRUE(out[0].reduced);
  EXPECT_EQ(out[1].start, 15 * 256);
  EXPECT_EQ(out[1].end, 20 * 256);
  EXPECT_EQ(out[1].viseme, Viseme::ih);
  EXPECT_EQ(out[2].start, 20 * 256);  // the 1 µs PP is under 1/256 tick: left out
  EXPECT_EQ(out[2].viseme, Viseme::FF);
  for (const LipSegment& s : out) EXPECT_EQ(s.utterance, 7);
}

TEST(SpeechLipSegments, AtRestOneRadiusAfterTheEnd) {
  const Result<std::int32_t> radius = lip_radius(kDefaultVisemes, 100);
  ASSERT_TRUE(radius.ok());
  EXPECT_EQ(lips_at_rest_tick(1000 * 256, kDefaultVisemes, 100), static_cast<Tick>(1000 + (*radius + 255) / 256));
  VisemeTable broken = kDefaultVisemes;
  broken.rest_rate = 0;
  EXPECT_EQ(lips_at_rest_tick(1000 * 256 + 1, broken, 100), 1001);
}

TEST(SpeechAudio, EachUtteranceAtItsTimeOnOneTrack) {
  const auto a = spec_at(1, 0.5), b = spec_at(2, 0.0);
  PendingUtterance pa = pending_of(a, {});
  pa.samples = {100, 200};
  pa.sample_rate = 1000;
  PendingUtterance pb = pending_of(b, {});
  pb.samples = {1, 2, 3, 4};
  pb.sample_rate = 2000;  // resampled to the first rate found: 1000 Hz
  const SpeechTrack t = assemble_track({pa, pb}, 99, 100);  // ticks 0..99 at 100 Hz: 1 s
  EXPECT_EQ(t.sample_rate, 1000);
  ASSERT_EQ(t.samples.size(), 1000u);
  EXPECT_EQ(t.samples[0], 1);
  EXPECT_EQ(t.samples[1], 3);
  EXPECT_EQ(t.samples[500], 100);
  EXPECT_EQ(t.samples[501], 200);
  EXPECT_EQ(t.samples[502], 0);
  EXPECT_EQ(assemble_track({}, 9, 100).sample_rate, 22050);
}

}  // namespace
}  // namespace mien::compose::detail
