// Lip sync must not have the plain Cohen–Massaro model's weakness
// (docs/paper-notes.md §4: neighbours with strong dominance keep bilabials
// from closing and labiodentals from touching). On a corpus of sentences
// spoken by espeak-ng en-us at its default rate, at the centre of every segment of a class:
//   p b m:   orbicularis_oris_pressor >= 0.5 and masseter <= 0.15 (closed)
//   f v:     orbicularis_oris_funneler >= 0.3 (labiodental, the paper's "v")
//   u: w U oU (second half): orbicularis_oris_funneler >= 0.4 (rounded)
//   a aa A: V, aI aU (first half): masseter >= 0.3 (open)
// Prints the rates; docs/speech.md reports them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "engine_harness.hpp"
#include "mien/compose/generate.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/speech_plan.hpp"

namespace mien {
namespace {

struct Rate {
  int pass = 0, total = 0;
  double worst = 0;  // the value closest to (or past) the bound
  bool have_worst = false;
  std::vector<std::string> misses;
};

std::vector<std::string> corpus() {
  std::ifstream in(MIEN_LIPSYNC_CORPUS);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

double at(const std::vector<Frame>& f, double t, int hz, Param p) {
  const auto k = static_cast<std::size_t>(std::lround(t * hz));
  return k < f.size() ? f[k].value[index(p)] / 16384.0 : -1;
}

TEST(LipSync, ClosureContactRoundingAndOpeningOnTheCorpus) {
  const auto sentences = corpus();
  ASSERT_GE(sentences.size(), 20u);
  std::map<std::string, Rate> rates;
  const std::set<std::string> bilabial = {"p", "b", "m"}, labiodental = {"f", "v"}, round = {"u:", "w", "U"},
                              open = {"a", "aa", "A:", "V"};
  for (const std::string& sentence : sentences) {
    std::string text = "<PHONEME time=\"0\" text=\"" + sentence + "\"/>";
    auto parsed = script::parse_script("corpus.xml", text);
    ASSERT_TRUE(parsed.errors.empty());
    compose::SpeechOptions options;
    options.mnemonics = true;
    compose::SpeechResult speech;
    const auto errors = compose::resolve_speech(parsed.script, options, speech);
    ASSERT_TRUE(errors.empty()) << errors[0].message;
    const script::Script& script = parsed.script;
    auto engine = std::make_unique<Engine<>>();
    ASSERT_EQ(engine->configure(script.config), Status::ok);
    testing::CollectSink sink;
    const auto plan = script.movement_plan();
    const auto r = testing::run_arrays(*engine, plan, script.segments, script.last_tick, sink);
    ASSERT_EQ(r.status, Status::ok);
    const int hz = script.config.tick_hz;
    for (const auto& s : speech.utterances.at(0).segments) {
      const double d = s.end_s - s.start_s;
      const double centre = s.start_s + d / 2;
      // margin: how far the value is inside its bound (negative: a miss)
      const auto check = [&](const char* cls, double t, bool ok, double a, double b, double margin) {
        Rate& rate = rates[cls];
        if (!rate.have_worst || margin < rate.worst) rate.worst = margin;
        rate.have_worst = true;
        ++rate.total;
        if (ok) ++rate.pass;
        else
          rate.misses.push_back("'" + s.phoneme + "' at " + std::to_string(t) + " s in \"" + sentence + "\": " +
                                std::to_string(a) + " " + std::to_string(b));
      };
      if (bilabial.count(s.phoneme)) {
        const double pr = at(sink.frames, centre, hz, Param::orbicularis_oris_pressor);
        const double ma = at(sink.frames, centre, hz, Param::masseter);
        check("p b m: pressor >= 0.5, masseter <= 0.15", centre, pr >= 0.5 && ma <= 0.15, pr, ma,
              std::min(pr - 0.5, 0.15 - ma));
      } else if (labiodental.count(s.phoneme)) {
        const double fu = at(sink.frames, centre, hz, Param::orbicularis_oris_funneler);
        check("f v: funneler >= 0.3", centre, fu >= 0.3, fu, 0, fu - 0.3);
      } else if (round.count(s.phoneme) || s.phoneme == "oU") {
        const double t = s.phoneme == "oU" ? s.start_s + 0.75 * d : centre;
        const double fu = at(sink.frames, t, hz, Param::orbicularis_oris_funneler);
        check("u: w U oU(2nd half): funneler >= 0.4", t, fu >= 0.4, fu, 0, fu - 0.4);
      } else if (open.count(s.phoneme) || s.phoneme == "aI" || s.phoneme == "aU") {
        const double t = s.phoneme == "aI" || s.phoneme == "aU" ? s.start_s + 0.25 * d : centre;
        const double ma = at(sink.frames, t, hz, Param::masseter);
        check("a aa A: V aI aU(1st half): masseter >= 0.3", t, ma >= 0.3, ma, 0, ma - 0.3);
      }
    }
  }
  for (const auto& [cls, rate] : rates) {
    std::cout << "lipsync " << cls << ": " << rate.pass << "/" << rate.total << " ("
              << (rate.total ? 100.0 * rate.pass / rate.total : 0) << " %), smallest margin " << rate.worst << "\n";
    for (std::size_t i = 0; i < rate.misses.size() && i < 5; ++i) std::cout << "    miss " << rate.misses[i] << "\n";
    EXPECT_GT(rate.total, 10) << cls;
    EXPECT_EQ(rate.pass, rate.total) << cls;
  }
  EXPECT_EQ(rates.size(), 4u);
}

}  // namespace
}  // namespace mien

namespace mien {
namespace {

// The paper's Figure 7: "the happiness display is then combined with the
// visual speech for 'I like it' as there are no conflicting parameters ...
// the pronunciation of phoneme 'v' in the word 'very' requires the
// activation of the lip funneler Orbicularis Oris ... the activation ...
// results in the deactivation of the Zygomatic Major and Minor. This
// deactivation, however, starts earlier ... After finishing the sentence,
// the Zygomatic Major and Minor gradually reach the full contraction."
// With the generators off (the paper's equations alone) and on (blinks,
// idle gaze and head drift do not break it).
class Figure7 : public ::testing::TestWithParam<bool> {};

TEST_P(Figure7, SmileCombinesWithILikeItAndYieldsToV) {
  auto parsed = script::load_script(MIEN_EXAMPLES "/paper-figure7.xml");
  ASSERT_TRUE(parsed.errors.empty());
  compose::SpeechOptions options;
  options.mnemonics = true;
  compose::SpeechResult speech;
  ASSERT_TRUE(compose::resolve_speech(parsed.script, options, speech).empty());
  parsed.script.random_blinks = parsed.script.idle_motion = parsed.script.auto_signals = GetParam();
  parsed.script.config.resolution = Resolution::paper;  // the paper's figure, the paper's rule
  compose::add_generated_movements(parsed.script);
  const script::Script& script = parsed.script;
  if (GetParam()) {
    std::size_t generated = 0;
    for (const auto& m : script.movements) generated += m.at.line == 0;
    EXPECT_GT(generated, 3u);
  }
  auto engine = std::make_unique<Engine<>>();
  ASSERT_EQ(engine->configure(script.config), Status::ok);
  testing::CollectSink sink;
  const auto plan = script.movement_plan();
  ASSERT_EQ(testing::run_arrays(*engine, plan, script.segments, script.last_tick, sink).status, Status::ok);
  const auto& segs = speech.utterances.at(0).segments;
  double like_start = -1, v_centre = -1;
  for (const auto& s : segs) {
    if (s.phoneme == "l" && like_start < 0 && s.start_s > 0.8) like_start = s.start_s;  // "like"
    if (s.phoneme == "v") v_centre = (s.start_s + s.end_s) / 2;
  }
  ASSERT_GT(like_start, 0);
  ASSERT_GT(v_centre, like_start);
  const double sentence_end = segs.back().start_s;  // the closing pause starts where speech ends
  double smile_during_like = 0;
  for (double t = like_start; t < v_centre - 0.3; t += 0.01) smile_during_like = std::max(smile_during_like, at(sink.frames, t, 100, Param::zygomatic_major_l));
  EXPECT_GE(smile_during_like, 0.5) << "the smile combines with 'I like it'";
  EXPECT_EQ(at(sink.frames, v_centre, 100, Param::zygomatic_major_l), 0) << "the funneler of 'v' inhibits it";
  EXPECT_GT(at(sink.frames, v_centre, 100, Param::orbicularis_oris_funneler), 0.3);
  EXPECT_LT(at(sink.frames, v_centre - 0.1, 100, Param::zygomatic_major_l), smile_during_like) << "released before the conflict";
  EXPECT_GE(at(sink.frames, sentence_end + 0.45, 100, Param::zygomatic_major_l), 0.9) << "full again after the sentence";
  for (const Param p : {Param::masseter, Param::orbicularis_oris_funneler, Param::orbicularis_oris_pressor})
    EXPECT_EQ(sink.frames.back().value[index(p)], 0) << "the mouth back at rest when speech ends";
}

INSTANTIATE_TEST_SUITE_P(Generators, Figure7, ::testing::Values(false, true),
                         [](const auto& generators) { return generators.param ? "GeneratorsOn" : "GeneratorsOff"; });

}  // namespace
}  // namespace mien
