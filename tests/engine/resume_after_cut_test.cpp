// Speech resuming behind the head after a cut (barge-in: an interrupt and
// a new say; EngineCore::after_cut_fit), right after it or, on a face with
// nothing else on the lips' reach, later: admitted only at the tick after
// the next emitted one, so the frames are the same wherever the head was
// when it came (it waits until then); from the end of the cut's fall on
// they are those of the new speech alone from rest; the lips and the other
// channels move no more a tick than when the new speech waits for the
// cut's keep_from; refused where the cut segments are not dropped yet,
// where the head marked ticks after the drop that the new speech does not
// reach back to and something it lowers moved there, and after other
// speech.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "engine_harness.hpp"

namespace mien {
namespace {

// A sentence's lips from `start` (Q8 ticks): closed, open, rounded and f/v
// sounds, which block or lower every lip conflict.
std::vector<LipSegment> sentence(std::int32_t start, int hz, int repeats) {
  const Viseme shapes[] = {Viseme::PP, Viseme::aa, Viseme::FF, Viseme::ou, Viseme::E, Viseme::oh, Viseme::SS, Viseme::ih};
  std::vector<LipSegment> out;
  std::int32_t t = start;
  for (int r = 0; r < repeats; ++r)
    for (const Viseme v : shapes) {
      const std::int32_t length = 9 * 256 * hz / 100 + 31;
      out.push_back({t, t + length, v, false, 1});
      t += length;
    }
  out.push_back({t, t + 40 * 256 * hz / 100, Viseme::sil, false, 1});
  return out;
}

struct Barge {
  int hz = 100;
  Resolution resolution = Resolution::graded;
  bool smile = false;  // an emotion's smile under both sentences
  double smile_s = 6.0;  // its duration from 0.5 s
  Tick at = 200;       // the interrupt's placement (the head when it comes)
  Tick placed = 205;   // the new say's: its first tick the one after the next emitted one there
  Tick lag = 0;        // ticks the head is short of `placed` when the new speech comes
  bool first = true;   // the first sentence (and its cut) at all
  bool kept = false;   // a segment of other speech after the cut, before the new one
  bool at_keep_from = false;  // the new speech at the cut's keep_from instead (as it waits today)
  bool again = true;          // the new speech at all
};

struct Fed {
  Status resumed = Status::ok;  // the first refusal of a new segment, if any
  Tick taken_at = -1;           // the head at which its first segment went in
  std::vector<Frame> frames;
};

EngineConfig config_of(const Barge& b) {
  EngineConfig c = EngineConfig::at_rate(static_cast<std::uint16_t>(b.hz));
  c.resolution = b.resolution;
  return c;
}

// The first sentence fed as the lip window reaches it (a live feed), cut at
// `at` as an interrupt cuts it (Session::cut_speech); the new sentence
// queued when the head is at placed − lag, and fed as a live feed feeds it
// (not while it waits, then what the lip window reaches).
Fed run(const Barge& b) {
  auto engine = std::make_unique<Engine<>>();
  EXPECT_EQ(engine->configure(config_of(b)), Status::ok);
  const Tick lookahead = engine->lookahead_ticks();
  const auto radius = static_cast<std::int32_t>(engine->lip_horizon() - lip_time(engine->next_head_tick()));
  const std::int32_t keep_from = b.at * 256 + radius + 256;
  std::vector<LipSegment> first = b.first ? sentence(100 * 256 + 77, b.hz, 4) : std::vector<LipSegment>{};
  const std::vector<LipSegment> again = sentence(b.at_keep_from ? keep_from : (b.placed - lookahead) * 256 + 77, b.hz, 2);
  std::vector<MovementSpec> movements;
  if (b.smile)
    movements.push_back(testing::movement(Channel::emotion, 0.5, b.smile_s, 0.3, 0.4,
                                          {{Param::zygomatic_major_l, 0.9}, {Param::zygomatic_major_r, 0.9}}, b.hz));
  Fed out;
  std::size_t next_first = 0, next_again = 0, next_movement = 0;
  const Tick last = b.placed + 3 * b.hz;
  Frame f;
  while (engine->next_emit_tick() <= last) {
    const Tick head = engine->next_head_tick();
    if (b.first && head == b.at) {
      SpeechCut cut;
      cut.from = b.at - lookahead;
      cut.fall = std::max<Tick>(7, b.hz / 10);
      cut.keep_from = keep_from;
      EXPECT_EQ(engine->cut_speech(cut), Status::ok);
      // What the session drops: the segments from keep_from on.
      std::erase_if(first, [&](const LipSegment& s) { return s.start >= keep_from; });
      if (b.kept) {
        const std::int32_t start = std::max(keep_from, first.back().end);
        first.push_back({start, start + 256 * 8, Viseme::aa, false, 1});
      }
    }
    for (; next_first < first.size() && first[next_first].start <= engine->lip_horizon(); ++next_first)
      EXPECT_EQ(engine->add_segment(first[next_first]), Status::ok);
    if (b.again && head >= b.placed - b.lag)
      for (; next_again < again.size() && again[next_again].start <= engine->lip_horizon() &&
             !engine->segment_waits(again[next_again]);
           ++next_again) {
        const Status st = engine->add_segment(again[next_again]);
        if (next_again == 0) out.taken_at = head;
        if (!ok(st) && ok(out.resumed)) out.resumed = st;
      }
    for (; next_movement < movements.size() && movements[next_movement].start <= head; ++next_movement)
      EXPECT_EQ(engine->add_movement(movements[next_movement]), Status::ok);
    EXPECT_EQ(engine->step(), Status::ok);
    while (!engine->frames().empty()) {
      EXPECT_TRUE(engine->frames().pop(f));
      out.frames.push_back(f);
    }
  }
  return out;
}

// The largest step from tick `from` on of a lip parameter (lips) or of any other.
int largest_step(const Fed& r, Tick from, bool lips) {
  std::uint64_t lip_params = 0;
  for (const std::uint64_t m : kLipParamMask) lip_params |= m;
  int most = 0;
  for (std::size_t k = static_cast<std::size_t>(std::max<Tick>(from, 1)); k < r.frames.size(); ++k)
    for (std::size_t p = 0; p < kParamCount; ++p)
      if (((lip_params >> p) & 1u) == (lips ? 1u : 0u))
        most = std::max(most, std::abs(r.frames[k].value[p] - r.frames[k - 1].value[p]));
  return most;
}

bool same_values(const Fed& a, const Fed& b) {
  return std::equal(a.frames.begin(), a.frames.end(), b.frames.begin(), b.frames.end(),
                    [](const Frame& x, const Frame& y) { return x.value == y.value; });
}

Tick lookahead_at(int hz) {
  Engine<> engine;
  EXPECT_EQ(engine.configure(EngineConfig::at_rate(static_cast<std::uint16_t>(hz))), Status::ok);
  return engine.lookahead_ticks();
}

std::string what_of(const Barge& b) {
  return std::to_string(b.hz) + " Hz, " + (b.resolution == Resolution::graded ? "graded" : "paper") +
         (b.smile ? ", a smile of " + std::to_string(b.smile_s) + " s" : "") + ", placed " + std::to_string(b.placed - b.at) + " after the interrupt, lag " +
         std::to_string(b.lag);
}

// b fed with the head on time, then with the new speech queued each lag
// ticks before it: every run takes it (at b.placed where it waits for the
// head) with the same frames. Counts the runs compared; returns the first.
Fed same_wherever_the_head_was(Barge b, std::initializer_list<Tick> lags, bool waits, int& runs) {
  const Fed on_time = run(b);
  EXPECT_EQ(on_time.resumed, Status::ok) << what_of(b);
  EXPECT_EQ(on_time.taken_at, b.placed) << what_of(b);
  for (const Tick lag : lags) {
    b.lag = lag;
    const Fed early = run(b);
    EXPECT_EQ(early.resumed, Status::ok) << what_of(b);
    if (waits) {
      EXPECT_EQ(early.taken_at, b.placed) << what_of(b) << ": it waits for the head";
    }
    EXPECT_TRUE(same_values(early, on_time)) << what_of(b);
    ++runs;
  }
  return on_time;
}

TEST(ResumeAfterCut, SameFramesWhereverTheHeadWas) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int runs = 0;
  for (const int hz : {100, 60})
    for (const Resolution resolution : {Resolution::graded, Resolution::paper})
      for (const bool smile : {false, true})
        for (const Tick after : {Tick{2}, Tick{5}, Tick{15}}) {
          Barge b;
          b.hz = hz;
          b.resolution = resolution;
          b.smile = smile;
          b.at = 2 * hz;
          b.placed = b.at + after;
          same_wherever_the_head_was(b, {Tick{1}, after - 1}, true, runs);  // it comes after the interrupt
        }
  EXPECT_EQ(runs, 48);
}

// Past the drop's head, on a face with nothing else on the lips' reach (or
// a smile that ended before the cut): the same, the new speech placed a
// lookahead and 5 ticks and two lookaheads and 10 after the interrupt, the
// head 1 tick and a lookahead less 2 short. (The paper's rule takes speech
// from the cut's keep_from on behind the head in time's frames,
// LateSpeech.AfterSpeechAndAfterACut: wherever the head was.)
TEST(ResumeAfterCut, PastTheDropSameFramesWhereverTheHeadWas) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int runs = 0;
  for (const int hz : {100, 60})
    for (const Resolution resolution : {Resolution::graded, Resolution::paper})
      for (const bool smile : {false, true}) {
        const Tick lookahead = lookahead_at(hz);
        for (const Tick after : {lookahead + 5, 2 * lookahead + 10}) {
          Barge b;
          b.hz = hz;
          b.resolution = resolution;
          b.smile = smile;
          b.smile_s = 1.0;  // to 1.5 s, before the interrupt at 2 s
          b.at = 2 * hz;
          b.placed = b.at + after;
          same_wherever_the_head_was(b, {Tick{1}, lookahead - 2}, resolution == Resolution::graded, runs);
        }
      }
  EXPECT_EQ(runs, 32);
}

// The lips fall from where the cut left them, by max with the new speech's
// (the frames of the cut alone and of the new speech alone from rest):
// from the end of the fall on, the new speech's alone.
TEST(ResumeAfterCut, TheFallAndTheNewSpeechByMax) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  for (const int hz : {100, 60})
    for (const Resolution resolution : {Resolution::graded, Resolution::paper})
      for (const Tick after : {Tick{2}, Tick{4}, lookahead_at(hz) + 5}) {  // its first tick 3 and 5 ticks into the fall, and past it
        Barge b;
        b.hz = hz;
        b.resolution = resolution;
        b.at = 2 * hz;
        b.placed = b.at + after;
        const Fed resumed = run(b);
        b.again = false;
        const Fed cut = run(b);
        b.again = true;
        b.first = false;
        const Fed alone = run(b);
        ASSERT_EQ(resumed.resumed, Status::ok) << what_of(b);
        ASSERT_EQ(resumed.frames.size(), alone.frames.size());
        ASSERT_EQ(resumed.frames.size(), cut.frames.size());
        const Tick from = b.at - lookahead_at(hz);
        int falling = 0;  // ticks where the fall is above the new speech
        for (std::size_t k = 0; k < resumed.frames.size(); ++k)
          for (std::size_t p = 0; p < kParamCount; ++p) {
            const q14 c = cut.frames[k].value[p], a = alone.frames[k].value[p];
            ASSERT_EQ(resumed.frames[k].value[p], static_cast<Tick>(k) < from ? c : std::max(c, a))
                << what_of(b) << ": tick " << k << ", parameter " << p;
            falling += static_cast<Tick>(k) >= from && c > a;
          }
        if (after < 5) {
          EXPECT_GT(falling, 0) << what_of(b) << ": the new speech starts inside the fall";
        }
      }
}

// Graded, past the drop with a smile kept under both sentences (it comes
// back after the cut): the new speech's lips behind the head, its blocks
// from the head on. The same frames wherever the head was; the smile as
// with the cut alone in every tick emitted before the new speech came
// (before E, the next emitted tick then), then lower than that from E on,
// by the head at the latest (it yields over the lookahead to the head,
// while the lips already move from E + 1), and while it speaks.
TEST(ResumeAfterCut, WithASmileTheLipsLead) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int runs = 0;
  for (const int hz : {100, 60}) {
    const Tick lookahead = lookahead_at(hz);
    for (const Tick after : {lookahead + 5, 2 * lookahead + 10}) {
      Barge b;
      b.hz = hz;
      b.smile = true;
      b.at = 2 * hz;
      b.placed = b.at + after;
      const Fed on_time = same_wherever_the_head_was(b, {Tick{1}, lookahead - 2}, true, runs);
      ASSERT_EQ(on_time.resumed, Status::ok) << what_of(b);
      b.again = false;
      const Fed cut = run(b);
      ASSERT_EQ(cut.frames.size(), on_time.frames.size());
      const std::size_t smile = index(Param::zygomatic_major_l);
      const Tick from = b.placed - lookahead + 1;  // its first tick (the head at placed, E = from − 1)
      int first_lower = -1;
      for (std::size_t k = 0; k < cut.frames.size() && first_lower < 0; ++k) {
        if (static_cast<Tick>(k) < from - 1) {
          ASSERT_EQ(on_time.frames[k].value[smile], cut.frames[k].value[smile]) << what_of(b) << ": tick " << k;
        } else if (on_time.frames[k].value[smile] < cut.frames[k].value[smile]) {
          first_lower = static_cast<int>(k);
        }
      }
      EXPECT_GE(first_lower, from - 1) << what_of(b);
      // (where the ceilings the cut speech lowered are still coming back,
      // the ramp meets them later)
      EXPECT_LE(first_lower, b.placed) << what_of(b) << ": it yields from E on, by the head";
      int most = 0;  // how far it yields while the new sentence speaks (its lips from `from`)
      for (Tick k = b.placed; k < from + hz; ++k)
        most = std::max(most, cut.frames[static_cast<std::size_t>(k)].value[smile] - on_time.frames[static_cast<std::size_t>(k)].value[smile]);
      std::printf("%s: the smile lowered by up to %d (Q14) under the new speech\n", what_of(b).c_str(), most);
      EXPECT_GT(most, int{testing::q(0.1)}) << what_of(b);
    }
  }
  EXPECT_EQ(runs, 8);
}

// No step larger than when the new speech waits for the cut's keep_from
// (its first sound a lookahead and a lip radius later), nor than 0.2 a
// tick on the lips at 100 Hz.
TEST(ResumeAfterCut, NoLargerStepThanWaiting) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  const Tick lookahead = lookahead_at(100);
  for (const Resolution resolution : {Resolution::graded, Resolution::paper})
    for (const bool smile : {false, true})
      // 2: the new speech inside the cut's fall; past the drop (by the
      // paper's rule the smile then one that ended before the interrupt;
      // graded, kept: the lips lead its blocks).
      for (const Tick after : {Tick{2}, Tick{5}, lookahead + 5, 2 * lookahead + 10}) {
      Barge b;
      b.resolution = resolution;
      b.smile = smile;
      if (after > lookahead && resolution == Resolution::paper) b.smile_s = 1.0;
      b.placed = b.at + after;
      const Fed resumed = run(b);
      ASSERT_EQ(resumed.resumed, Status::ok) << what_of(b);
      Barge waiting = b;
      waiting.at_keep_from = true;
      const Fed later = run(waiting);
      ASSERT_EQ(later.resumed, Status::ok) << what_of(waiting);
      for (const bool lips : {true, false}) {
        const Tick cut = b.at - lookahead_at(b.hz);  // the cut, and what follows it
        const int step = largest_step(resumed, cut, lips), before = largest_step(later, cut, lips);
        std::printf("%s: largest step of %s %d, waiting %d (Q14)\n", what_of(b).c_str(), lips ? "the lips" : "the rest",
                    step, before);
        EXPECT_LE(step, lips ? std::max(before, int{testing::q(0.2)}) : before) << what_of(b);
      }
    }
}

TEST(ResumeAfterCut, RefusedWhereItWouldNotBeTheSame) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  Barge b;
  const Tick lookahead = lookahead_at(b.hz);
  // The cut segments not dropped yet (the head at the interrupt's + 1 drops them).
  b.placed = b.at + 1;
  EXPECT_EQ(run(b).resumed, Status::late_movement);
  // Its first tick after the head that dropped them, by the paper's rule
  // with a smile the ticks between (marked without it) show coming back, or
  // one that ends at the next emitted tick E, not at 0 before it: the new
  // speech would block them there, over less than the lookahead it needs
  // (graded its lips lead its blocks instead: WithASmileTheLipsLead).
  b.resolution = Resolution::paper;
  b.placed = b.at + lookahead + 1;
  b.smile = true;
  EXPECT_EQ(run(b).resumed, Status::late_movement);
  b.placed = b.at + 2 * lookahead;
  b.smile_s = static_cast<double>(b.placed - lookahead - 50) / b.hz;  // its end at E (from 0.5 s)
  EXPECT_EQ(run(b).resumed, Status::late_movement);
  b.smile_s -= 1.0 / b.hz;  // at E − 1: at 0 from there on
  EXPECT_EQ(run(b).resumed, Status::ok);
  b.smile = false;
  b.placed = b.at + lookahead + 1;
  EXPECT_EQ(run(b).resumed, Status::ok);
  b.resolution = Resolution::graded;
  // Other speech after the cut (kept): in order after it only.
  b.placed = b.at + 5;
  b.kept = true;
  EXPECT_EQ(run(b).resumed, Status::late_movement);
  // The last tick it may be: its first tick at the drop's head.
  b.kept = false;
  b.placed = b.at + lookahead;
  EXPECT_EQ(run(b).resumed, Status::ok);
}

}  // namespace
}  // namespace mien
