// build_segments on phoneme events written down as espeak-ng delivers them
// (IPA mode, exact samples at 22050 Hz): no espeak-ng is called, so these
// run anywhere and pin each rule of the events -> segments step.
#include <gtest/gtest.h>

#include <vector>

#include "mien/speech/espeak_events.hpp"

namespace mien::speech {
namespace {

constexpr int kRate = 22050;

Synthesis recorded(std::size_t sample_count) {
  Synthesis s;
  s.sample_rate = kRate;
  s.sample_count = sample_count;
  return s;
}

double at(std::size_t sample) { return static_cast<double>(sample) / kRate; }

SynthOptions edges(double lead_in_s, double min_tail_s) {
  SynthOptions o;
  o.lead_in_s = lead_in_s;
  o.min_tail_s = min_tail_s;
  return o;
}

// "hi, m": an opening pause, h (shaped by its neighbour), a diphthong, a
// language-switch marker, a short phoneme with no IPA, m, a closing pause.
const std::vector<PhonemeEvent> kHiM = {{0, ""},       {2205, "h"}, {3308, "aɪ"}, {6615, "(en)"},
                                        {6800, ""},    {7000, "m"}, {9000, ""}};

TEST(EspeakEvents, PadsTheLeadInAndAbsorbsTheMarker) {
  Synthesis out = recorded(11025);
  out.words.push_back({2205.0, 0, 2});  // start_s: a sample index until build_segments
  const SilencePadding pad = build_segments(kHiM, {}, edges(0.2, 0.05), out);
  EXPECT_EQ(pad.lead, 2205u);  // the opening pause was 0.1 s, 0.2 s asked
  EXPECT_EQ(pad.tail, 0u);     // the closing pause (2025 samples) is longer than 0.05 s
  EXPECT_EQ(out.sample_count, 11025u + 2205u);
  ASSERT_EQ(out.words.size(), 1u);
  EXPECT_DOUBLE_EQ(out.words[0].start_s, at(4410));

  ASSERT_EQ(out.segments.size(), 6u);  // the marker is gone
  const auto& s = out.segments;
  EXPECT_EQ(s[0].ipa, "_");
  EXPECT_EQ(s[0].viseme, Viseme::sil);
  EXPECT_DOUBLE_EQ(s[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(s[0].end_s, at(4410));
  EXPECT_EQ(s[1].ipa, "h");
  EXPECT_DOUBLE_EQ(s[1].end_s, at(3308 + 2205));
  EXPECT_EQ(s[2].ipa, "aɪ");
  EXPECT_TRUE(s[2].second_half.has_value());  // a diphthong: two halves
  EXPECT_EQ(s[3].ipa, "");                    // 200 samples with no IPA: not a pause
  EXPECT_DOUBLE_EQ(s[3].start_s, at(6615 + 2205));  // the marker's time is its
  EXPECT_EQ(s[4].ipa, "m");
  EXPECT_EQ(s[4].viseme, Viseme::PP);
  EXPECT_EQ(s[5].ipa, "_");
  EXPECT_DOUBLE_EQ(s[5].end_s, at(11025 + 2205));
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_DOUBLE_EQ(s[i].start_s, s[i - 1].end_s) << i;
  for (const Segment& x : s) EXPECT_TRUE(x.phoneme.empty() || x.phoneme == "_");  // no mnemonics asked
}

TEST(EspeakEvents, LengthensTheClosingPauseAndLabelsMnemonics) {
  Synthesis out = recorded(11025);
  const std::vector<std::string> mnemonics = {"_", "h", "aI", "(en)", ";", "m", "_:"};
  const SilencePadding pad = build_segments(kHiM, mnemonics, edges(0.0, 0.2), out);
  EXPECT_EQ(pad.lead, 0u);
  EXPECT_EQ(pad.tail, 4410u - 2025u);
  ASSERT_EQ(out.segments.size(), 6u);
  EXPECT_EQ(out.segments[1].phoneme, "h");
  EXPECT_EQ(out.segments[2].phoneme, "aI");
  EXPECT_EQ(out.segments[4].phoneme, "m");
  EXPECT_EQ(out.segments[5].phoneme, "_");
  EXPECT_DOUBLE_EQ(out.segments[5].end_s, at(11025 + 4410 - 2025));
}

TEST(EspeakEvents, ASoundAtSampleZeroStillOpensWithSilence) {
  Synthesis out = recorded(4000);
  const SilencePadding pad = build_segments({{0, "a"}, {3000, ""}}, {}, edges(0.0, 0.0), out);
  EXPECT_EQ(pad.lead, 1u);
  EXPECT_EQ(pad.tail, 0u);
  ASSERT_EQ(out.segments.size(), 3u);
  EXPECT_EQ(out.segments[0].ipa, "_");
  EXPECT_DOUBLE_EQ(out.segments[0].end_s, at(1));
  EXPECT_EQ(out.segments[1].ipa, "a");
}

TEST(EspeakEvents, ALongPhonemeWithNoIpaInsideIsAPauseAndPausesMerge) {
  Synthesis out = recorded(20000);
  // Two phonemes with no IPA between two sounds, each at least 60 ms: pauses,
  // merged into one.
  const SilencePadding pad =
      build_segments({{0, ""}, {1000, "a"}, {3000, ""}, {5205, ""}, {6600, "m"}, {9000, ""}}, {}, edges(0.0, 0.0), out);
  EXPECT_EQ(pad.lead, 0u);
  ASSERT_EQ(out.segments.size(), 5u);
  EXPECT_EQ(out.segments[2].ipa, "_");
  EXPECT_DOUBLE_EQ(out.segments[2].start_s, at(3000));
  EXPECT_DOUBLE_EQ(out.segments[2].end_s, at(6600));
}

TEST(EspeakEvents, NoEventsIsOnePause) {
  Synthesis out = recorded(1000);
  const SilencePadding pad = build_segments({}, {}, edges(0.0, 0.0), out);
  EXPECT_EQ(pad.lead, 0u);
  EXPECT_EQ(pad.tail, 0u);
  ASSERT_EQ(out.segments.size(), 1u);
  EXPECT_EQ(out.segments[0].viseme, Viseme::sil);
  EXPECT_DOUBLE_EQ(out.segments[0].end_s, at(1000));
}

}  // namespace
}  // namespace mien::speech
