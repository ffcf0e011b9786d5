// Graded conflict resolution (docs/engine.md "Across channels"), through the
// markup-to-frames path: emotions show through speech, the lips still close,
// touch and round, nothing flickers because of a conflict, and Figure 7's
// smile yields once for "very much". Each case also runs with the paper's
// rule (asked for explicitly), which the figures printed here are measured against.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../../../support/play_markup.hpp"
#include "mien/engine/lips.hpp"

namespace mien {
namespace {

// The graded rule's level for a conflicting activation a (full at 1):
// max(1 − a², min(0.55, 3.5 · (1 − a))).
double graded_level(double a) { return std::max(1 - a * a, std::min(0.55, 3.5 * (1 - a))); }

constexpr const char* kQuiet = R"(<CONFIG random_blinks="off" idle_motion="off" auto_signals="off" resolution=")";
constexpr const char* kSentence = "I am so happy to see you again today, it really is wonderful.";

double value(const Frame& f, Param p) { return f.value[index(p)] / 16384.0; }

testing::Take play(const std::string& resolution, const std::string& body) {
  return testing::play_markup("graded.xml", std::string(kQuiet) + resolution + "\"/>" + body);
}

// The first and last tick of speech (non-silent segments).
std::pair<Tick, Tick> speaking(const testing::Take& t) {
  Tick first = -1, last = -1;
  for (const LipSegment& s : t.script.segments) {
    if (s.viseme == Viseme::sil) continue;
    if (first < 0) first = s.start / 256;
    last = (s.end + 255) / 256;
  }
  return {first, last};
}

// The share of the speaking time during which muscle p is at half its level
// without speech (the display's apex) or more.
double shown_share(const std::string& resolution, const char* emotion, Param p) {
  const std::string display =
      std::string("<EMOTIONDISPLAY time=\"0\" duration=\"5.0\" ") + emotion + "=\"1.0\"/>";
  const testing::Take alone = play(resolution, display);
  const testing::Take t = play(resolution, display + "<PHONEME time=\"0.5\" text=\"" + kSentence + "\"/>");
  double apex = 0;
  for (const Frame& f : alone.frames) apex = std::max(apex, value(f, p));
  EXPECT_GT(apex, 0.1) << emotion;
  const auto [first, last] = speaking(t);
  int shown = 0;
  for (Tick k = first; k < last; ++k) shown += value(t.frames.at(static_cast<std::size_t>(k)), p) >= apex / 2;
  return static_cast<double>(shown) / static_cast<double>(last - first);
}

struct Case {
  const char* emotion;
  Param muscle;
};
constexpr Case kShownCases[] = {{"Happiness", Param::zygomatic_major_l},
                                {"Sadness", Param::triangularis_l},
                                {"Disgust", Param::levator_labii_superioris_l},
                                {"Disgust", Param::levator_labii_nasi_l}};

TEST(Graded, EmotionsShowThroughSpeechMostOfTheTime) {
  for (const Case& c : kShownCases) {
    const double graded = shown_share("graded", c.emotion, c.muscle);
    const double paper = shown_share("paper", c.emotion, c.muscle);
    std::printf("[ metric ] %s %s at half its apex or more: graded %.1f %%, paper %.1f %% of the speaking time\n",
                c.emotion, kParamInfo[index(c.muscle)].name, 100 * graded, 100 * paper);
    // Target 0.60 for each (with a level of 1 − (a/full)² the smile reached
    // only 0.497: it yields for five rounded or bilabial sounds and, against
    // flicker, stays down between those a quarter second apart; docs/engine.md).
    EXPECT_GE(graded, 0.60) << c.emotion << " " << kParamInfo[index(c.muscle)].name;
    EXPECT_GT(graded, paper + 0.2) << c.emotion << " " << kParamInfo[index(c.muscle)].name;
  }
}

// A rise and a fall (or a fall and a rise) of at least `by` within `window`
// ticks: the first such middle tick, or -1.
Tick first_flicker(const std::vector<double>& v, double by, std::size_t window) {
  const std::size_t n = v.size();
  for (std::size_t j = 1; j + 1 < n; ++j) {
    for (std::size_t i = j >= window ? j - window + 1 : 0; i < j; ++i) {
      const double rise = v[j] - v[i];
      if (std::abs(rise) < by) continue;
      for (std::size_t l = j + 1; l < std::min(n, i + window + 1); ++l) {
        const double back = v[j] - v[l];
        if ((rise > 0 && back >= by) || (rise < 0 && back <= -by)) return static_cast<Tick>(j);
      }
    }
  }
  return -1;
}

// During the display's apex the emotion's muscles that speech does not
// drive move only because of conflicts: none may flicker with the graded
// rule (the paper's count is printed beside it).
int flickering_muscles(const testing::Take& t) {
  std::uint64_t lips = 0;
  for (const std::uint64_t m : kLipParamMask) lips |= m;
  const Tick hz = t.script.config.tick_hz;
  int n = 0;
  for (std::size_t p = 0; p < kMuscleParamCount; ++p) {
    if (((lips >> p) & 1u) != 0) continue;
    std::vector<double> v;
    for (Tick k = hz / 2; k < 45 * hz / 10; ++k) v.push_back(t.frames.at(static_cast<std::size_t>(k)).value[p] / 16384.0);
    n += first_flicker(v, 0.1, static_cast<std::size_t>(hz / 4)) >= 0;
  }
  return n;
}

TEST(Graded, NoMuscleFlickersBecauseOfConflicts) {
  for (const char* emotion : {"Happiness", "Sadness", "Disgust", "Surprise", "Fear", "Anger"}) {
    const std::string body = std::string("<EMOTIONDISPLAY time=\"0\" duration=\"5.0\" ") + emotion +
                             "=\"1.0\"/><PHONEME time=\"0.5\" text=\"" + kSentence + "\"/>";
    const int graded = flickering_muscles(play("graded", body));
    const int paper = flickering_muscles(play("paper", body));
    std::printf("[ metric ] %s: muscles flickering (0.1 up and down within 0.25 s): graded %d, paper %d\n", emotion,
                graded, paper);
    EXPECT_EQ(graded, 0) << emotion;
  }
}

// Figure 7 with the graded rule: the smile yields before the "v", as far as
// its funneler needs, stays down through "very much" and is back after the
// sentence.
TEST(Graded, Figure7SmileYieldsBeforeVeryAndComesBackAfterTheSentence) {
  auto parsed = script::load_script(MIEN_EXAMPLES "/paper-figure7.xml");
  ASSERT_TRUE(parsed.errors.empty());
  parsed.script.config.resolution = Resolution::graded;  // the example asks for none: paper is the default
  compose::SpeechOptions options;
  options.mnemonics = true;  // phoneme names, to find the "v"
  testing::Take t;
  ASSERT_TRUE(compose::resolve_speech(parsed.script, options, t.speech).empty());
  t.script = std::move(parsed.script);
  hal::MemoryFrameSink sink;
  ASSERT_EQ(compose::play(t.script, sink).status, Status::ok);
  t.frames = std::move(sink.frames);
  const auto& segs = t.speech.utterances.at(0).segments;
  double like_start = -1, v_start = -1, v_centre = -1;
  for (const auto& s : segs) {
    if (s.phoneme == "l" && like_start < 0 && s.start_s > 0.8) like_start = s.start_s;  // "like"
    if (s.phoneme == "v") v_start = s.start_s, v_centre = (s.start_s + s.end_s) / 2;
  }
  ASSERT_GT(like_start, 0);
  ASSERT_GT(v_start, like_start);
  const double sentence_end = segs.back().start_s;
  const auto smile = [&](double s) { return value(t.frames.at(static_cast<std::size_t>(s * 100 + 0.5)), Param::zygomatic_major_l); };
  double before = 0;
  for (double s = like_start; s < v_centre - 0.3; s += 0.01) before = std::max(before, smile(s));
  EXPECT_GE(before, 0.5) << "the smile combines with 'I like it'";
  EXPECT_LT(smile(v_start), before - 0.1) << "it yields before the 'v'";
  const double funneler = value(t.frames.at(static_cast<std::size_t>(v_centre * 100 + 0.5)), Param::orbicularis_oris_funneler);
  EXPECT_GT(funneler, 0.3) << "the 'v' touches";
  EXPECT_LE(smile(v_centre), graded_level(funneler) + 0.02) << "the funneler of 'v' holds it back as far as it needs";
  // From the v to the sentence's end: how far the smile comes back between
  // the sounds of "very much" before it falls again: one dip, no return.
  double low = 1, back = 0;
  for (double s = v_start; s < sentence_end; s += 0.01) {
    low = std::min(low, smile(s));
    double later = 1;
    for (double u = s; u < sentence_end; u += 0.01) later = std::min(later, smile(u));
    back = std::max(back, std::min(smile(s) - low, smile(s) - later));
  }
  std::printf("[ metric ] Figure 7, graded: the smile comes back by %.2f between the sounds of 'very much'\n", back);
  EXPECT_LE(back, 0.02) << "the smile yields once for 'very much'";
  EXPECT_GE(smile(sentence_end + 0.45), 0.9) << "back after the sentence";
}

}  // namespace
}  // namespace mien
