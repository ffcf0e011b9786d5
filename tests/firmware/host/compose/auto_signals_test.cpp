// Conversational signals from the words of an espeak-ng utterance
// (firmware/host/compose/src/auto_signals.cpp): brows at questions and
// exclamations, nods at commas, exclamations and sentence ends, a blink in
// the pause after a sentence.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mien/compose/session.hpp"
#include "mien/hal/memory_frame_sink.hpp"

namespace mien::compose {

using compose::load_for_run;
using compose::play;
using firmware::kExitOk;
namespace {


struct Played {
  LoadedScript loaded;
  std::vector<Frame> frames;
};

Played run(const std::string& xml) {
  const std::string path = ::testing::TempDir() + "auto_signals.xml";
  std::ofstream(path) << xml;
  Played r;
  std::ostringstream err;
  EXPECT_EQ(load_for_run(path, {}, r.loaded, err), kExitOk) << err.str();
  hal::MemoryFrameSink sink;
  EXPECT_EQ(play(r.loaded.script, sink).status, Status::ok);
  r.frames = std::move(sink.frames);
  return r;
}

double peak(const Played& r, Param p, double from, double to) {
  double best = 0;
  for (const Frame& f : r.frames) {
    const double t = f.tick / 100.0;
    if (t >= from && t <= to) best = std::max(best, std::fabs(f.value[index(p)] / 16384.0));
  }
  return best;
}

// Where a word of the utterance starts (espeak-ng's word events).
double word_start(const Played& r, const std::string& word) {
  const ResolvedUtterance& u = r.loaded.speech.utterances.at(0);
  for (const auto& w : u.words)
    if (u.spec->source.substr(w.text_begin, w.text_length) == word) return w.start_s;
  ADD_FAILURE() << "no word " << word;
  return 0;
}

constexpr const char* kOff = R"(<CONFIG random_blinks="off" idle_motion="off"/>)";

TEST(AutoSignals, AQuestionRaisesTheBrowsTowardsItsEnd) {
  const Played r = run(std::string(kOff) + R"(<PHONEME time="0.5" text="I like it. Do you really think so?"/>)");
  const double so = word_start(r, "so");
  EXPECT_GT(peak(r, Param::frontalis_medialis_l, so - 0.3, so + 0.5), 0.3) << "brows up at 'so?'";
  EXPECT_LT(peak(r, Param::frontalis_medialis_l, 0, word_start(r, "really")), 0.01) << "not before the question's end";
}

TEST(AutoSignals, AnExclamationRaisesTheBrowsAndNods) {
  const Played r = run(std::string(kOff) + R"(<PHONEME time="0.5" text="That is wonderful!"/>)");
  const double w = word_start(r, "wonderful");
  EXPECT_GT(peak(r, Param::frontalis_medialis_l, w - 0.2, w + 1.0), 0.4);
  EXPECT_GT(peak(r, Param::head_pitch, w, w + 1.0), 0.05);
}

TEST(AutoSignals, CommasNodAndSentenceEndsNodAndBlink) {
  const Played r = run(std::string(kOff) + R"(<PHONEME time="0.5" text="Well, we could go. Or not."/>)");
  const double we = word_start(r, "we"), orr = word_start(r, "Or");
  EXPECT_GT(peak(r, Param::head_pitch, we - 0.4, we + 0.3), 0.02) << "a small nod at the comma";
  EXPECT_GT(peak(r, Param::orbicularis_oculi_palpebralis_l, orr - 0.6, orr + 0.1), 0.9) << "a blink after 'go.'";
}

TEST(AutoSignals, OffMeansNoSignalsAndScriptedOnesWin) {
  const Played off = run(R"(<CONFIG random_blinks="off" idle_motion="off" auto_signals="off"/><PHONEME time="0.5" text="Really? Yes!"/>)");
  EXPECT_EQ(peak(off, Param::frontalis_medialis_l, 0, 10), 0);
  EXPECT_EQ(peak(off, Param::head_pitch, 0, 10), 0);
  // A scripted brow frown over the question: the automatic raise stays out of its way.
  const Played scripted = run(std::string(kOff) + R"(<PHONEME time="0.5" text="Really?"/>
<CONVSIGNAL time="0" duration="2" type="brow_frown"/>)");
  EXPECT_EQ(peak(scripted, Param::frontalis_medialis_l, 0, 10), 0);
  EXPECT_GT(peak(scripted, Param::corrugator_supercilii_l, 0, 2), 0.3);
}

}  // namespace
}  // namespace mien::compose

namespace mien::compose {
namespace {

TEST(AutoSignals, ATextGridsWordTierGivesTheSameSignals) {
  // signals.TextGrid: "oh" (0.1-0.4 s), a 0.5 s pause, "really?" (0.9-1.5), "yes" (1.6-2.0).
  const std::string grid = MIEN_COMPOSE_TEST_DATA "/signals.TextGrid";
  const Played r = run(std::string(kOff) + "<PHONEME time=\"0\" textgrid=\"" + grid + "\"/>");
  ASSERT_EQ(r.loaded.speech.utterances.at(0).textgrid_words.size(), 3u);
  EXPECT_GT(peak(r, Param::frontalis_medialis_l, 1.2, 1.9), 0.3) << "brows up at 'really?'";
  EXPECT_LT(peak(r, Param::frontalis_medialis_l, 0, 0.6), 0.01);
  EXPECT_GT(peak(r, Param::head_pitch, 0.2, 0.9), 0.02) << "the pause after 'oh' ends a sentence: a nod";
  EXPECT_GT(peak(r, Param::orbicularis_oculi_palpebralis_l, 0.4, 0.9), 0.9) << "and a blink in it";
  EXPECT_GT(peak(r, Param::orbicularis_oculi_palpebralis_l, 2.0, 2.6), 0.9) << "and after the last word";
}

}  // namespace
}  // namespace mien::compose
