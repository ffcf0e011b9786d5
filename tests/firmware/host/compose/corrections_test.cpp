// The corrections to the paper's model (docs/engine.md), each as the case an animator would see:
// lips without pops (inside an utterance, at its edges, in long pauses and
// long vowels), lips that close under every emotion, emotions that show
// through speech, eyelids that recover after a blink, and the front-end's
// limits (exact times, default offsets, tick rates, the fastest speech).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine_harness.hpp"
#include "mien/engine/conflicts.hpp"
#include "mien/compose/rehearsal.hpp"
#include "mien/firmware/app_engine.hpp"
#include "mien/script/script.hpp"
#include "mien/script/seconds.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"

namespace mien {
namespace {

struct Played {
  script::Script script;
  std::vector<Frame> frames;
};

// Parses, resolves speech, rehearses and plays a script given as text.
Played play(const std::string& xml) {
  Played out;
  auto parsed = script::parse_script("test.xml", xml);
  EXPECT_TRUE(parsed.errors.empty()) << (parsed.errors.empty() ? "" : parsed.errors[0].message) << "\n" << xml;
  compose::SpeechResult speech;
  auto errors = compose::resolve_speech(parsed.script, {}, speech);
  if (errors.empty()) errors = compose::dry_run(parsed.script);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0].message) << "\n" << xml;
  testing::CollectSink sink;
  EXPECT_EQ(compose::play(parsed.script, sink).status, Status::ok);
  out.script = std::move(parsed.script);
  out.frames = std::move(sink.frames);
  return out;
}

double value(const Frame& f, Param p) { return f.value[index(p)] / 16384.0; }
double at(const Played& r, double t, Param p) {
  const auto k = static_cast<std::size_t>(std::lround(t * r.script.config.tick_hz));
  return k < r.frames.size() ? value(r.frames[k], p) : -1;
}

constexpr Param kLipParams[] = {Param::masseter, Param::orbicularis_oris_pressor, Param::orbicularis_oris_funneler,
                                Param::depressor_labii_l, Param::levator_labii_superioris_l};

// The largest change of a parameter from one tick to the next, per 10 ms.
double max_step(const Played& r, Param p) {
  double worst = 0;
  for (std::size_t k = 1; k < r.frames.size(); ++k)
    worst = std::max(worst, std::fabs(value(r.frames[k], p) - value(r.frames[k - 1], p)));
  return worst * r.script.config.tick_hz / 100.0;
}

// A real lip moves at most about 0.2 of its range in 10 ms.
constexpr double kMaxLipStep = 0.2;

void expect_no_pops(const Played& r, const std::string& what) {
  for (const Param p : kLipParams) EXPECT_LE(max_step(r, p), kMaxLipStep) << kParamInfo[index(p)].name << " in " << what;
}

TEST(LipContinuity, APauseOfASecondReturnsSmoothlyToRest) {
  const Played r = play(R"(<PHONEME time="1" phones="a:100 _:1500 a:100"/>)");
  expect_no_pops(r, "a pause");
  EXPECT_GE(at(r, 1.05, Param::masseter), 0.5);   // the first vowel opens the jaw
  EXPECT_LE(at(r, 1.85, Param::masseter), 0.01);  // at rest in the middle of the pause
  EXPECT_GE(at(r, 2.65, Param::masseter), 0.5);   // the second vowel
}

TEST(LipContinuity, ALongVowelHoldsItsShape) {
  const Played r = play(R"(<PHONEME time="1" phones="a:2000"/>)");
  expect_no_pops(r, "a long vowel");
  for (double t = 1.1; t <= 2.9; t += 0.01) ASSERT_GE(at(r, t, Param::masseter), 0.7) << "at " << t << " s";
}

TEST(LipContinuity, UtterancesRampInFromRestAndOutToRest) {
  const Played r = play(R"(<PHONEME time="1" phones="_:20 m:80 a:200"/>)");
  expect_no_pops(r, "short edge silences");
  EXPECT_GE(at(r, 1.06, Param::orbicularis_oris_pressor), 0.5) << "the m still closes the lips";
  for (const Param p : kLipParams) {
    EXPECT_EQ(at(r, 0.7, p), 0) << "rest before";
    EXPECT_EQ(value(r.frames.back(), p), 0) << "rest after";
  }
  const Played zero = play(R"(<PHONEME time="0" phones="_:20 m:80 a:200"/>)");
  expect_no_pops(zero, "an utterance at time 0");
  for (const Param p : kLipParams) EXPECT_LE(value(zero.frames.front(), p), 0.05) << "tick 0 is the rest face";
}

TEST(LipContinuity, SynthesisedSpeechHasNoPops) {
  const Played r = play(R"(<PHONEME time="0.5" text="Bring me five pounds of fresh plump plums. Would you prefer beef or fish for supper? Well... maybe. Oh!"/>)");
  expect_no_pops(r, "espeak-ng speech");
  for (const Param p : kLipParams) EXPECT_EQ(value(r.frames.back(), p), 0) << "the mouth ends at rest";
}

TEST(LipContinuity, ATextGridWithLongPausesHasNoPops) {
  const Played r = play("<PHONEME time=\"0\" textgrid=\"" MIEN_LIPSYNC_DATA "/long_pauses.TextGrid\"/>");
  expect_no_pops(r, "long_pauses.TextGrid");
  EXPECT_GE(at(r, 0.56, Param::orbicularis_oris_pressor), 0.5);  // M at 0.52-0.6
  EXPECT_LE(at(r, 1.35, Param::masseter), 0.01);                 // 1.2 s of sil
  for (double t = 2.05; t <= 2.75; t += 0.01) ASSERT_GE(at(r, t, Param::masseter), 0.7) << t;  // 0.9 s AA1
  EXPECT_LE(at(r, 3.35, Param::masseter), 0.01);                 // 1 s of empty interval
  EXPECT_GE(at(r, 4.15, Param::orbicularis_oris_pressor), 0.5);  // P at 4.1-4.2
}

constexpr const char* kEmotions[] = {"Happiness", "Sadness", "Surprise", "Fear", "Anger", "Disgust"};

TEST(LipsUnderEmotions, BilabialsCloseLabiodentalsTouchAndVowelsRoundUnderEveryEmotion) {
  for (const char* emotion : kEmotions) {
    for (const double intensity : {0.3, 0.7, 1.0}) {
      const std::string display = "<EMOTIONDISPLAY time=\"0\" duration=\"2\" " + std::string(emotion) + "=\"" +
                                  std::to_string(intensity) + "\"/>";
      const std::string what = std::string(emotion) + " " + std::to_string(intensity);
      // The reported case: a:150 m:100 a:150 from 0.5 s (m centred at 0.70 s).
      const Played m = play(R"(<PHONEME time="0.5" phones="a:150 m:100 a:150"/>)" + display);
      EXPECT_GE(at(m, 0.70, Param::orbicularis_oris_pressor), 0.5) << what;
      EXPECT_LE(at(m, 0.70, Param::masseter), 0.15) << what;
      const Played f = play(R"(<PHONEME time="0.5" phones="a:150 f:100 a:150"/>)" + display);
      EXPECT_GE(at(f, 0.70, Param::orbicularis_oris_funneler), 0.3) << what;
      EXPECT_LE(at(f, 0.70, Param::masseter), 0.2) << what << ": the lower lip reaches the teeth";
      const Played u = play(R"(<PHONEME time="0.5" phones="a:150 u::150 a:150"/>)" + display);
      EXPECT_GE(at(u, 0.725, Param::orbicularis_oris_funneler), 0.4) << what;
    }
  }
}

// The share of the speaking time during which an emotion's muscle is at
// half its display level or more, against the share that is not within
// Dmin of a sound needing a lip parameter that conflicts with the muscle.
struct Share {
  double shown, expected;
};

Share emotion_share(const char* emotion, Param muscle) {
  const std::string sentence = "The weather is lovely today, and I think we should go out for a walk.";
  const std::string display = "<EMOTIONDISPLAY time=\"0\" duration=\"6\" " + std::string(emotion) + "=\"1\"/>";
  const Played alone = play(display);
  const Played r = play("<PHONEME time=\"0.5\" text=\"" + sentence + "\"/>" + display);
  double level = 0;
  for (const Frame& f : alone.frames) level = std::max(level, value(f, muscle));
  std::uint64_t conflicts[kParamCount];
  EXPECT_TRUE(expand_conflicts(kDefaultConflicts, conflicts));
  const EngineConfig& cfg = r.script.config;
  // Tick intervals around the sounds that need a conflicting lip parameter.
  std::vector<std::pair<Tick, Tick>> near;
  Tick first = -1, last = -1;
  for (const LipSegment& s : r.script.segments) {
    const VisemeShape& shape = kDefaultVisemes.viseme[static_cast<std::size_t>(s.viseme)];
    const Tick start = s.start / 256, end = (s.end + 255) / 256;
    if (s.viseme != Viseme::sil) {
      if (first < 0) first = start;
      last = end;
    }
    for (std::size_t g = 0; g < kLipParamCount; ++g)
      if ((kLipParamMask[g] & conflicts[index(muscle)]) != 0 && shape.param[g].target >= 1638)
        near.push_back({start - cfg.dmin_offset[index(muscle)], end + cfg.dmin_onset[index(muscle)]});
  }
  int shown = 0, free = 0, total = 0;
  for (Tick k = first; k < last; ++k) {
    ++total;
    shown += value(r.frames.at(static_cast<std::size_t>(k)), muscle) >= level / 2;
    free += std::none_of(near.begin(), near.end(), [&](const auto& iv) { return iv.first <= k && k < iv.second; });
  }
  return {static_cast<double>(shown) / total, static_cast<double>(free) / total};
}

TEST(EmotionsThroughSpeech, EachEmotionShowsWhereNoSoundNeedsTheConflictingMuscle) {
  const struct {
    const char* emotion;
    Param muscle;
  } cases[] = {{"Happiness", Param::zygomatic_major_l}, {"Sadness", Param::triangularis_l},
               {"Disgust", Param::levator_labii_nasi_l}, {"Disgust", Param::triangularis_l},
               {"Fear", Param::risorius_l},           {"Surprise", Param::masseter},
               {"Anger", Param::orbicularis_oris_pressor}};
  for (const auto& c : cases) {
    const Share s = emotion_share(c.emotion, c.muscle);
    std::printf("%s %s: shown %.1f %% of the speaking time, free of conflicting sounds %.1f %%\n", c.emotion,
                kParamInfo[index(c.muscle)].name, 100 * s.shown, 100 * s.expected);
    EXPECT_GE(s.shown, s.expected - 0.02) << c.emotion << " " << kParamInfo[index(c.muscle)].name;
  }
}

TEST(Eyelids, ASurprisedFaceRecoversQuicklyFromABlink) {
  const Played r = play(R"(<EMOTIONDISPLAY time="0" duration="4" Surprise="1"/>
<MOVEMENT channel="manipulator" time="2" duration="0.25" onset="0.08" offset="0.15" orbicularis_oculi_palpebralis="1"/>)");
  double level = 0;
  for (const Frame& f : r.frames) level = std::max(level, value(f, Param::levator_palpebrae_superioris_l));
  int below = 0;
  for (std::size_t k = 50; k < 350; ++k) below += value(r.frames[k], Param::levator_palpebrae_superioris_l) < 0.9 * level;
  EXPECT_LE(below, 45) << "ticks with the lid raiser below 90 % around a 0.25 s blink";
  EXPECT_GT(below, 20) << "the blink does block it";
}

TEST(FrontEndLimits, DecimalSecondsBecomeTicksExactly) {
  EXPECT_EQ(script::parse_seconds("1.005"), 1'005'000'000);
  EXPECT_EQ(script::parse_seconds(" 0.905 "), 905'000'000);
  EXPECT_EQ(script::parse_seconds("1e-3"), 1'000'000);
  EXPECT_EQ(script::parse_seconds("-2.5"), -2'500'000'000);
  EXPECT_EQ(script::parse_seconds(".5"), 500'000'000);
  EXPECT_EQ(script::parse_seconds("0.0000000005"), 1);  // half a nanosecond rounds away from zero
  EXPECT_FALSE(script::parse_seconds("1.2.3"));
  EXPECT_FALSE(script::parse_seconds("nan"));
  EXPECT_FALSE(script::parse_seconds("1e30"));
  EXPECT_EQ(script::ns_to_ticks(1'005'000'000, 100), 101);
  EXPECT_EQ(script::ns_to_ticks(1'004'999'999, 100), 100);
  const auto parsed = script::parse_script("t.xml", R"(<MOVEMENT channel="emotion" time="0.1" duration="0.905" masseter="0.5"/>
<MOVEMENT channel="emotion" time="1.005" duration="1" masseter="0.2"/>)");
  ASSERT_TRUE(parsed.errors.empty());
  ASSERT_EQ(parsed.script.movements.size(), 2u);
  EXPECT_EQ(parsed.script.movements[0].spec.end, parsed.script.movements[1].spec.start) << "no spurious overlap";
}

TEST(FrontEndLimits, TheDefaultOffsetFitsAGivenOnset) {
  const auto parsed = script::parse_script("t.xml", R"(<MOVEMENT channel="emotion" time="0" duration="0.6" onset="0.5" masseter="0.5"/>)");
  ASSERT_TRUE(parsed.errors.empty()) << parsed.errors[0].message;
  EXPECT_EQ(parsed.script.movements.at(0).spec.onset, 50);
  EXPECT_EQ(parsed.script.movements.at(0).spec.offset, 10);  // min(0.3, 0.6/3, 0.6 - 0.5)
}

TEST(FrontEndLimits, EveryAcceptedTickRateWorksWithTheDefaults) {
  for (const int hz : {10, 25, 50, 60, 100, 240, 500, 1000}) {
    const Played r = play("<CONFIG tick_hz=\"" + std::to_string(hz) + R"("/>
<PHONEME time="0.2" phones="h:80 @:60 l:70 oU:250 m:90 a:200"/>
<EMOTIONDISPLAY time="0" duration="1.5" Happiness="0.8"/>
<MOVEMENT channel="manipulator" time="0.5" duration="0.2" orbicularis_oculi_palpebralis="1"/>)");
    EXPECT_GE(r.frames.size(), static_cast<std::size_t>(hz));
    double smile = 0;
    for (const Frame& f : r.frames) smile = std::max(smile, value(f, Param::zygomatic_major_l));
    EXPECT_GT(smile, 0.7) << hz << " Hz";
    for (const EngineConfig& c = r.script.config; const Tick d : c.dmin_offset) EXPECT_GE(d, 1) << hz << " Hz";
  }
}

TEST(FrontEndLimits, TheFastestSpeechRateFitsTheSegmentStore) {
  // espeak-ng's fastest rate, a long paragraph, and the longest lookahead
  // the application's engine allows at 100 Hz for the lips.
  const Played r = play(R"(<CONFIG dmin_offset="1"/>
<PHONEME time="0" rate="450" text="Peter Piper picked a peck of pickled peppers, a peck of pickled peppers Peter Piper picked; if Peter Piper picked a peck of pickled peppers, where is the peck of pickled peppers Peter Piper picked? She sells seashells by the seashore, and the shells she sells are surely seashells."/>)");
  EXPECT_GT(r.script.segments.size(), 150u);
  EXPECT_FALSE(r.frames.empty());
}

}  // namespace
}  // namespace mien
