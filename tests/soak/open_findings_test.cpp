// Soak findings (docs/reliability.md, "Soak"): each test reproduces one;
// one not fixed yet is disabled until it is (run it with
// --gtest_also_run_disabled_tests).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "invariants.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::soak {
namespace {

class CollectSink final : public hal::FrameSink {
 public:
  bool write(const Frame& f) override {
    frames.push_back(f);
    return true;
  }
  std::vector<Frame> frames;
};

// Seed 4, chunk 66 (found with --espeak; the utterance is phones=): an
// utterance at time 0 that opens with a bilabial. Its 0.1 s lead-in silence
// goes before time 0 and is cut there; the pressor rose 0.2065 in one tick
// until the lip channel's rest face took the missing lead-in's place (a run
// that opens with a sound counts its depth at half speed).
TEST(OpenFindings, UtteranceAtTimeZeroRampsFromRest) {
  auto parsed = script::parse_script("t.xml", R"(<CONFIG random_blinks="off" idle_motion="off" auto_signals="off"/>
<PHONEME time="0" phones="p:87 h:155 3::235 aI:248"/>)");
  ASSERT_TRUE(parsed.errors.empty());
  compose::SpeechResult speech;
  ASSERT_TRUE(compose::resolve_speech(parsed.script, {}, speech).empty());
  CollectSink sink;
  ASSERT_EQ(compose::play(parsed.script, sink).status, Status::ok);
  const std::size_t p = index(Param::orbicularis_oris_pressor);
  double worst = std::fabs(sink.frames.at(0).value[p] / 16384.0);  // from rest
  for (std::size_t k = 1; k < sink.frames.size(); ++k)
    worst = std::max(worst, std::fabs(sink.frames[k].value[p] - sink.frames[k - 1].value[p]) / 16384.0);
  EXPECT_LE(worst, kLipStepPerTick);
}

}  // namespace
}  // namespace mien::soak
