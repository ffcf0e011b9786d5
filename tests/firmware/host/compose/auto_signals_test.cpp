// Conversational signals from the words of an espeak-ng utterance
// (firmware/host/compose/src/auto_signals.cpp): brows at questions and
// exclamations and on some emphasised words, nods on stressed syllables, a
// blink in the pause after a sentence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mien/compose/session.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "scratch.hpp"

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
  const std::string path = test::scratch_path("auto_signals.xml");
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
}

TEST(AutoSignals, AnExclamationRaisesTheBrowsAndNods) {
  const Played r = run(std::string(kOff) + R"(<PHONEME time="0.5" text="That is wonderful!"/>)");
  const double w = word_start(r, "wonderful");
  EXPECT_GT(peak(r, Param::frontalis_medialis_l, w - 0.2, w + 1.0), 0.4);
  EXPECT_GT(peak(r, Param::head_pitch, w, w + 1.0), 0.05);
}

TEST(AutoSignals, SentenceEndsBlinkInThePause) {
  const Played r = run(std::string(kOff) + R"(<PHONEME time="0.5" text="Well, we could go. Or not."/>)");
  const double orr = word_start(r, "Or");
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
  EXPECT_GT(peak(r, Param::orbicularis_oculi_palpebralis_l, 0.4, 0.9), 0.9) << "the pause after 'oh' ends a sentence: a blink in it";
  EXPECT_GT(peak(r, Param::orbicularis_oculi_palpebralis_l, 2.0, 2.6), 0.9) << "and after the last word";
}

}  // namespace
}  // namespace mien::compose

namespace mien::compose {
namespace {

// Emphasis (Cavé et al.; reference-data.md): over a narration the brows rise
// on 1 in 4–8 of the words espeak-ng stresses, starting before the word,
// at amplitudes that vary; nods peak on or just after a stressed syllable,
// also of varied amplitude; the sentence-end blinks do not all come at the
// same delay.
TEST(AutoSignals, EmphasisBringsBrowsAndNodsOfVariedSize) {
  const std::string text =
      "The quick brown fox jumps over the lazy dog while the farmer watches from the porch. Every morning, before the "
      "sun rises above the hills, he walks to the barn and feeds the animals. The cows wait patiently, the pigs make a "
      "terrible noise, and the old horse simply stands there, looking at him with wise brown eyes. After breakfast he "
      "repairs the fences, checks the water pumps, and sometimes drives into town to buy supplies. In the evening, when "
      "the work is done, he sits on the porch again and watches the fox, which has become something like a friend.";
  const Played r = run(std::string(kOff) + "<PHONEME time=\"0.5\" text=\"" + text + "\"/>");
  const ResolvedUtterance& u = r.loaded.speech.utterances.at(0);
  // The stressed syllables: where each word with a primary stress sounds its stressed vowel.
  std::vector<std::pair<double, double>> emphasised;  // word start, stressed vowel (s)
  std::size_t unknown = 0;
  struct Sounded {
    double start, end, first_sound, stressed;
    int stress;
  };
  std::vector<Sounded> all;
  for (std::size_t i = 0; i < u.words.size(); ++i) {
    const speech::Word& w = u.words[i];
    if (w.text_length == 0) continue;  // the end's empty word event
    unknown += w.stress < 0;
    const double next = i + 1 < u.words.size() ? u.words[i + 1].start_s : 1e9;
    std::vector<std::pair<double, double>> sounds;
    for (const speech::Segment& seg : u.segments)
      if (!seg.is_pause() && seg.start_s >= w.start_s - 1e-9 && seg.start_s < next - 1e-9) sounds.push_back({seg.start_s, seg.end_s});
    ASSERT_FALSE(sounds.empty()) << u.spec->source.substr(w.text_begin, w.text_length) << " at " << w.start_s;
    double stressed = w.start_s;  // as auto_signals.cpp: the stressed vowel, else its share of the word
    if (sounds.size() == w.phoneme_count) stressed = sounds[w.stressed_phoneme].first;
    else if (w.phoneme_count > 0)
      stressed = w.start_s + (sounds.back().second - w.start_s) * static_cast<double>(w.stressed_phoneme) / static_cast<double>(w.phoneme_count);
    all.push_back({w.start_s, sounds.back().second, sounds.front().first, stressed, w.stress});
  }
  // Emphasised: a primary stress, or (stress unknown) 1.2 times the median word's length.
  std::vector<double> lengths;
  for (const Sounded& w : all) lengths.push_back(w.end - w.start);
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2), lengths.end());
  const double median = lengths[lengths.size() / 2];
  for (const Sounded& w : all) {
    if (w.stress == 2) emphasised.push_back({w.start, w.stressed});
    if (w.stress < 0 && w.end - w.start >= 1.2 * median) emphasised.push_back({w.start, w.start + (w.end - w.start) / 3});
  }
  // Every word of the text has its own start and stress from espeak-ng,
  // also where espeak-ng joins a function word to the one before ("from
  // the"): none falls back to durations.
  std::printf("%zu of %zu words with their stress from espeak-ng\n", all.size() - unknown, all.size());
  EXPECT_EQ(unknown, 0u);
  EXPECT_EQ(all.size(), 101u) << "the paragraph's words";
  ASSERT_GT(emphasised.size(), 40u);
  std::vector<double> brow_levels, nod_levels;
  std::size_t brows_before = 0, nods_on_stress = 0;
  for (const auto& sm : r.loaded.script.movements) {
    const MovementSpec& m = sm.spec;
    const double start = m.start / 100.0, apex = (m.start + m.onset) / 100.0;
    if (m.channel == Channel::conversational && m.target[index(Param::frontalis_medialis_l)] > 0) {
      brow_levels.push_back(m.target[index(Param::frontalis_medialis_l)]);
      // Before a stressed word's start, by at most 0.4 s.
      brows_before += std::any_of(emphasised.begin(), emphasised.end(),
                                  [&](const auto& e) { return start <= e.first && e.first - start <= 0.4; });
    }
    if (m.channel == Channel::head && m.target[index(Param::head_pitch)] < 0) {
      nod_levels.push_back(m.target[index(Param::head_pitch)]);
      // The nod's lowest point on or up to 0.2 s after a stressed vowel's start.
      nods_on_stress += std::any_of(emphasised.begin(), emphasised.end(),
                                    [&](const auto& e) { return apex >= e.second - 0.02 && apex - e.second <= 0.2; });
    }
  }
  const double ratio = static_cast<double>(brow_levels.size()) / static_cast<double>(emphasised.size());
  std::set<double> blink_delays;
  for (const auto& sm : r.loaded.script.movements)
    if (sm.spec.channel == Channel::manipulator) blink_delays.insert(sm.spec.start);
  std::printf("%zu emphasised words: %zu brow raises (1 in %.1f), %zu before their word; %zu nods, %zu on a stressed "
              "syllable; %zu distinct brow levels, %zu nod levels; %zu blinks\n",
              emphasised.size(), brow_levels.size(), 1 / ratio, brows_before, nod_levels.size(), nods_on_stress,
              std::set<double>(brow_levels.begin(), brow_levels.end()).size(),
              std::set<double>(nod_levels.begin(), nod_levels.end()).size(), blink_delays.size());
  EXPECT_GE(ratio, 1.0 / 8);
  EXPECT_LE(ratio, 1.0 / 4);
  EXPECT_EQ(brows_before, brow_levels.size());
  EXPECT_EQ(nods_on_stress, nod_levels.size());
  EXPECT_GE(nod_levels.size(), 5u);
  EXPECT_EQ(std::set<double>(brow_levels.begin(), brow_levels.end()).size(), brow_levels.size()) << "no fixed amplitude";
  EXPECT_EQ(std::set<double>(nod_levels.begin(), nod_levels.end()).size(), nod_levels.size()) << "no fixed amplitude";
}

}  // namespace
}  // namespace mien::compose

namespace mien::compose {
namespace {

// `--verbose` (set_verbose): the script's notes, e.g. generated movements
// dropped, one `FILE: note: ...` line each; without it, none.
TEST(Notes, PrintedOnlyWhenVerbose) {
  script::Script s;
  s.notes.push_back("3 generated movements dropped: no room beside the script's own on its channel");
  std::ostringstream err;
  print_notes("a.xml", s, err);
  EXPECT_EQ(err.str(), "a.xml: note: 3 generated movements dropped: no room beside the script's own on its channel\n");
  const std::string path = test::scratch_path("notes.xml");
  std::ofstream(path) << R"(<PHONEME time="0" text="Hello."/>)";
  // Quiet by default: a load prints no note, whatever the script's notes.
  LoadedScript loaded;
  std::ostringstream quiet;
  ASSERT_EQ(load_for_run(path, {}, loaded, quiet), kExitOk);
  EXPECT_EQ(quiet.str().find(": note: "), std::string::npos);
  set_verbose(false);
}

}  // namespace
}  // namespace mien::compose
