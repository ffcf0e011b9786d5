// Speech from rest admitted behind the head (EngineCore::segment_admissible,
// engine/src/late_speech.cpp): the same plan fed in time and fed with the
// head 1, 2, 5, 15 or 29 ticks past the speech's first tick gives the same
// frames, bit for bit, under both resolutions and at two tick rates, with
// other channels' movements (a smile, a surprise's jaw, a brow signal, a
// blink, a look) before, during and after it; where the condition fails
// (a smile on the face before it) the engine refuses the speech there;
// and (graded, never at rest) the view's runs see the levels it lowers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine_harness.hpp"

namespace mien {
namespace {

using testing::q;

struct Plan {
  EngineConfig config;
  std::vector<MovementSpec> movements;  // by start
  std::vector<LipSegment> speech;       // from rest, in time order
  Tick from = 0;                        // the speech's first tick
  Tick last = 0;                        // frames up to here
  std::vector<LipSegment> earlier;      // speech before it, fed in time at earlier_at
  Tick earlier_at = -1;
  SpeechCut cut{};                      // an interrupt's cut of it, fed when the head is at cut_at (-1: none)
  Tick cut_at = -1;
};

struct Fed {
  Status speech = Status::ok;  // the first refusal of a segment, if any
  std::vector<Frame> frames;
};

// The plan's movements fed as the head reaches their start; its speech
// when the head is at from + behind (0: at its first tick, in time).
Fed run(const Plan& plan, Tick behind) {
  auto engine = std::make_unique<Engine<>>();
  EXPECT_EQ(engine->configure(plan.config), Status::ok);
  Fed out;
  std::size_t next = 0;
  bool spoken = false;
  Frame f;
  while (engine->next_emit_tick() <= plan.last) {
    const Tick head = engine->next_head_tick();
    if (head == plan.earlier_at) {
      for (const LipSegment& s : plan.earlier) EXPECT_EQ(engine->add_segment(s), Status::ok);
    }
    if (head == plan.cut_at) {
      EXPECT_EQ(engine->cut_speech(plan.cut), Status::ok);
    }
    if (!spoken && head == plan.from + behind) {
      spoken = true;
      for (const LipSegment& s : plan.speech)
        if (const Status st = engine->add_segment(s); !ok(st) && ok(out.speech)) out.speech = st;
    }
    for (; next < plan.movements.size() && plan.movements[next].start <= head; ++next)
      EXPECT_EQ(engine->add_movement(plan.movements[next]), Status::ok) << "movement " << next;
    EXPECT_EQ(engine->step(), Status::ok);
    while (!engine->frames().empty()) {
      EXPECT_TRUE(engine->frames().pop(f));
      out.frames.push_back(f);
    }
  }
  return out;
}

// The late run's frames are the in-time run's, bit for bit (else the first
// tick they differ at, after `what`).
void expect_as_in_time(const Fed& late, const Fed& in_time, const std::string& what) {
  ASSERT_EQ(late.frames.size(), in_time.frames.size()) << what;
  std::size_t i = 0;
  while (i < late.frames.size() && late.frames[i].value == in_time.frames[i].value) ++i;
  EXPECT_EQ(i, late.frames.size()) << what << ": from tick " << (i < late.frames.size() ? late.frames[i].tick : -1);
}

const char* rule_name(Resolution r) { return r == Resolution::graded ? "graded" : "paper"; }

// A sentence's lips from tick `from` (+ 77/256 tick): rounded, closed,
// open and f/v sounds, which block or lower every lip conflict.
std::vector<LipSegment> sentence(Tick from, int hz) {
  const Viseme shapes[] = {Viseme::PP, Viseme::aa, Viseme::FF, Viseme::ou, Viseme::E,  Viseme::PP,
                           Viseme::oh, Viseme::SS, Viseme::ih, Viseme::DD, Viseme::aa, Viseme::sil};
  std::vector<LipSegment> out;
  std::int32_t t = from * 256 + 77;
  for (const Viseme v : shapes) {
    const std::int32_t length = (v == Viseme::sil ? 40 : 9) * 256 * hz / 100 + 31;
    out.push_back({t, t + length, v, false, 1});
    t += length;
  }
  return out;
}

// What else moves, in seconds from the speech's first tick.
enum class Other { none, smile_before, smile_during, smile_after, jaw_during, brow_before, brow_during, brow_after, blink_look };

const char* name(Other o) {
  const char* names[] = {"none", "smile before", "smile during", "smile after", "jaw during",
                         "brow before", "brow during", "brow after", "blink and look"};
  return names[static_cast<int>(o)];
}

Plan plan_of(int hz, Resolution resolution, Other other) {
  Plan p;
  p.config = EngineConfig::at_rate(static_cast<std::uint16_t>(hz));
  p.config.resolution = resolution;
  p.from = 3 * hz;
  p.speech = sentence(p.from, hz);
  p.last = p.from + 4 * hz;
  const double at = 3.0;  // the speech's first tick, s
  const auto add = [&](Channel c, double time, double duration, double onset, double offset,
                       std::initializer_list<std::pair<Param, double>> targets) {
    p.movements.push_back(testing::movement(c, at + time, duration, onset, offset, targets, hz));
  };
  const std::initializer_list<std::pair<Param, double>> smile = {
      {Param::zygomatic_major_l, 1.0}, {Param::zygomatic_major_r, 1.0}, {Param::zygomatic_minor_l, 0.6}};
  const std::initializer_list<std::pair<Param, double>> brow = {
      {Param::frontalis_medialis_l, 0.8}, {Param::frontalis_medialis_r, 0.8}, {Param::frontalis_lateralis_l, 0.6}};
  switch (other) {
    case Other::none: break;
    case Other::smile_before: add(Channel::emotion, -1.0, 3.0, 0.3, 0.4, smile); break;
    case Other::smile_during: add(Channel::emotion, 5.0 / hz, 2.0, 0.3, 0.4, smile); break;
    case Other::smile_after: add(Channel::emotion, 0.6, 1.5, 0.3, 0.4, smile); break;
    case Other::jaw_during: add(Channel::emotion, 0.12, 1.5, 0.2, 0.3, {{Param::masseter, 0.6}, {Param::frontalis_lateralis_r, 0.5}}); break;
    case Other::brow_before: add(Channel::conversational, -0.5, 0.4, 0.1, 0.1, brow); break;
    case Other::brow_during: add(Channel::conversational, 0.05, 0.5, 0.1, 0.15, brow); break;
    case Other::brow_after: add(Channel::conversational, 0.7, 0.5, 0.1, 0.15, brow); break;
    case Other::blink_look:
      add(Channel::conversational, -0.2, 0.25, 0.08, 0.15,
          {{Param::orbicularis_oculi_palpebralis_l, 1.0}, {Param::orbicularis_oculi_palpebralis_r, 1.0}});
      add(Channel::gaze, -0.1, 2.0, 0.05, 0.3, {{Param::eye_yaw, 0.4}});
      add(Channel::conversational, 0.1, 0.25, 0.08, 0.15,
          {{Param::orbicularis_oculi_palpebralis_l, 1.0}, {Param::orbicularis_oculi_palpebralis_r, 1.0}});
      break;
  }
  testing::sort_plan(p.movements);
  return p;
}

// Whether the engine takes the speech: in time with the head 1 past its
// start (its first tick is the one after it, 77/256 into the tick), behind
// the head down to the tick after the next emitted one (lookahead behind),
// and not where the condition fails: a smile on the face before it (the
// lips would have lowered it from a lookahead before their start, in
// frames emitted already), or (graded) a brow raise just before it, whose
// level on the nose wrinkler (which the rounded lips also lower) is coming
// back up in the ticks emitted already.
bool admissible(Other o, Resolution r, Tick behind, Tick lookahead) {
  if (behind <= 1) return true;
  if (o == Other::smile_before || (o == Other::brow_before && r == Resolution::graded)) return false;
  return behind <= lookahead;
}

TEST(LateSpeech, SameFramesAsInTime) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int compared = 0, refused = 0;
  for (const int hz : {100, 60}) {
    const Tick lookahead = EngineConfig::at_rate(static_cast<std::uint16_t>(hz)).dmin_offset[index(Param::zygomatic_major_l)];
    for (const Resolution resolution : {Resolution::graded, Resolution::paper}) {
      for (int o = 0; o <= static_cast<int>(Other::blink_look); ++o) {
        const Other other = static_cast<Other>(o);
        const Plan plan = plan_of(hz, resolution, other);
        const Fed in_time = run(plan, 0);
        ASSERT_EQ(in_time.speech, Status::ok) << name(other);
        for (const Tick behind : {Tick{1}, Tick{2}, Tick{5}, Tick{15}, lookahead - 1, lookahead, lookahead + 1}) {
          const std::string what = std::string(name(other)) + ", " + std::to_string(hz) + " Hz, " +
                                   rule_name(resolution) + ", head " +
                                   std::to_string(behind) + " past the speech";
          const Fed late = run(plan, behind);
          if (!admissible(other, resolution, behind, lookahead)) {
            EXPECT_EQ(late.speech, Status::late_movement) << what;
            ++refused;
            continue;
          }
          EXPECT_EQ(late.speech, Status::ok) << what;
          expect_as_in_time(late, in_time, what);
          ++compared;
        }
      }
    }
  }
  std::printf("late speech: %d runs the same as in time, %d refused\n", compared, refused);
}

// A say's own emotion (Session::say_clause): its speech behind the head,
// its display (a smile with the cheeks, the lips' reach) fed with it in the
// same feed, starting at the head, the first tick the engine admits it at
// (it conflicts: it needs the lookahead). The speech blocks and lowers it
// from its first tick, so its frames depend on the speech; they are those
// of the same items fed in time, the head 1 to L past the speech's first
// tick (L: the speech at the tick after the next emitted one, as a live
// say behind the head), both resolutions, 100 and 60 Hz.
TEST(LateSpeech, TheSaysEmotionAtTheHead) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int compared = 0;
  for (const int hz : {100, 60}) {
    const Tick lookahead = EngineConfig::at_rate(static_cast<std::uint16_t>(hz)).dmin_offset[index(Param::zygomatic_major_l)];
    for (const Resolution resolution : {Resolution::graded, Resolution::paper}) {
      for (const Tick behind : {Tick{1}, Tick{2}, Tick{5}, Tick{15}, lookahead - 1, lookahead}) {
        Plan plan = plan_of(hz, resolution, Other::none);
        MovementSpec display = testing::movement(Channel::emotion, 0, 1.5, 0.3, 0.3,
                                                 {{Param::zygomatic_major_l, 0.8}, {Param::zygomatic_major_r, 0.8},
                                                  {Param::orbicularis_oculi_orbitalis_l, 0.4}}, hz);
        display.start += plan.from + behind;
        display.end += plan.from + behind;
        plan.movements.push_back(display);
        const std::string what = std::to_string(hz) + " Hz, " + rule_name(resolution) +
                                 ", head " + std::to_string(behind) + " past the speech";
        const Fed in_time = run(plan, 0);
        const Fed late = run(plan, behind);
        ASSERT_EQ(in_time.speech, Status::ok) << what;
        EXPECT_EQ(late.speech, Status::ok) << what;
        expect_as_in_time(late, in_time, what);
        // The speech lowers the smile (the comparison sees the blocks): without it the smile is higher somewhere.
        Plan alone = plan;
        alone.speech.clear();
        const Fed smile = run(alone, 0);
        int lowered = 0, up = 0;
        for (std::size_t k = 0; k < smile.frames.size() && k < late.frames.size(); ++k) {
          const auto z = index(Param::zygomatic_major_l);
          lowered += late.frames[k].value[z] < smile.frames[k].value[z];
          up = std::max<int>(up, late.frames[k].value[z]);
        }
        EXPECT_GT(lowered, 0) << what;
        EXPECT_GT(up, q(0.2)) << what;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 24);
}

// Speech after speech, and after an interrupt's cut, behind the head
// (Session::speech_lead's windows): the frames of the same items fed in
// time at the window's edge, the head 2 to L − 1 past the speech's first
// tick (L − 1: at the tick after the next emitted one, as speech_lead
// places it); after a cut a window a lookahead tighter is refused there
// (graded), which is what the recovery in it is for. The window: the earlier speech's lips block nothing from A on
// (a lip radius after its last segment; after a cut, the tick after the
// interrupt's placement `at`: the engine drops the cut segments before it
// marks at + 1, keep_from being the lip window of at, + 1 tick), and the
// ceilings they lowered are back a recovery (Dmin+ · graded_release/4, the
// 0.25 s flicker window, 2) later, a lookahead before the first tick.
Tick recovery_of(const EngineConfig& c) {
  Tick onset = 0;
  for (const Tick d : c.dmin_onset) onset = std::max(onset, d);
  return (onset * c.graded_release + 3) / 4 + c.tick_hz / 4 + 2;
}

std::int32_t radius_q8(const EngineConfig& c) {
  auto engine = std::make_unique<Engine<>>();
  EXPECT_EQ(engine->configure(c), Status::ok);
  return static_cast<std::int32_t>(engine->lip_horizon() - lip_time(engine->next_head_tick()));
}

Plan after_speech(int hz, Resolution resolution, bool cut, Tick tighter) {
  Plan p = plan_of(hz, resolution, Other::none);
  const Tick lookahead = p.config.dmin_offset[index(Param::zygomatic_major_l)];
  const auto radius = static_cast<Tick>((radius_q8(p.config) + 255) / 256);
  p.earlier_at = hz / 2;
  p.earlier = sentence(p.earlier_at, hz);
  Tick quiet = static_cast<Tick>((p.earlier.back().end + 255) / 256) + radius;  // A, no cut
  if (cut) {
    const Tick at = p.earlier_at + hz / 2;  // mid-sentence
    p.cut_at = at;
    p.cut = {at - lookahead, std::max<Tick>(7, static_cast<Tick>(hz / 10)), at * 256 + radius_q8(p.config) + 256};
    quiet = at + 1;
    // The session cancels the segments from keep_from on (they never reach the engine).
    std::erase_if(p.earlier, [&](const LipSegment& s) { return s.start >= p.cut.keep_from; });
  }
  p.from = quiet + lookahead + recovery_of(p.config) - tighter;
  p.speech = sentence(p.from - 1, hz);  // its first tick: p.from (77/256 into the tick before)
  p.last = p.from + 4 * hz;
  return p;
}

// The plan's speech fed with the head 2 to L − 1 past its first tick (L −
// 1: at the tick after the next emitted one, as Session::speech_lead
// places it), each run's frames those of the speech fed in time (at 1): the
// runs compared.
int behind_as_in_time(const Plan& plan, const std::string& label) {
  const Tick lookahead = plan.config.dmin_offset[index(Param::zygomatic_major_l)];
  const Fed in_time = run(plan, 1);
  EXPECT_EQ(in_time.speech, Status::ok) << label;
  int compared = 0;
  for (const Tick behind : {Tick{2}, Tick{5}, Tick{15}, lookahead - 2, lookahead - 1}) {
    const std::string what = label + std::to_string(plan.config.tick_hz) + " Hz, " + rule_name(plan.config.resolution) +
                             ", head " + std::to_string(behind) + " past the speech";
    const Fed late = run(plan, behind);
    EXPECT_EQ(late.speech, Status::ok) << what;
    expect_as_in_time(late, in_time, what);
    ++compared;
  }
  return compared;
}

TEST(LateSpeech, AfterSpeechAndAfterACut) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int compared = 0, refused = 0;
  for (const int hz : {100, 60})
    for (const Resolution resolution : {Resolution::graded, Resolution::paper})
      for (const bool cut : {false, true}) {
        const Plan plan = after_speech(hz, resolution, cut, 0);
        const Tick lookahead = plan.config.dmin_offset[index(Param::zygomatic_major_l)];
        compared += behind_as_in_time(plan, cut ? "after a cut, " : "after speech, ");
        if (resolution == Resolution::graded && cut) {  // (after speech the lip radius leaves room: not tight)
          // A lookahead tighter, not as in time: refused before the tick
          // after the next emitted one, where it goes in as speech resuming
          // after the cut (engine.ResumeAfterCut.PastTheDrop*).
          const Plan tight = after_speech(hz, resolution, cut, lookahead);
          EXPECT_EQ(run(tight, lookahead - 2).speech, Status::late_movement) << "after a cut, " << hz << " Hz: a lookahead tighter";
          EXPECT_EQ(run(tight, lookahead - 1).speech, Status::ok) << "after a cut, " << hz << " Hz: resuming after it";
          ++refused;
        }
      }
  std::printf("after speech: %d runs the same as in time, %d refused\n", compared, refused);
}

// A movement near the lips before the speech (Session::speech_lead): a
// brow raise (its level lowers the nose wrinkler's ceiling, which rounded
// lips lower too) or a smile (the lips block it) that ends a lookahead and
// a recovery before the speech's first tick, the tighter of that and the
// engine's two lookaheads: the frames of the same items fed in time, the
// head 2 to L − 1 past it; two lookaheads tighter (ending within the
// recovery before it), the brow is refused (graded).
Plan after_movement(int hz, Resolution resolution, bool brow, Tick tighter) {
  Plan p = plan_of(hz, resolution, Other::none);
  const Tick lookahead = p.config.dmin_offset[index(Param::zygomatic_major_l)];
  p.speech = sentence(p.from - 1, hz);  // its first tick: p.from
  const Tick end = std::min(p.from - 2 * lookahead, p.from - lookahead - recovery_of(p.config)) + tighter;
  MovementSpec m = brow ? testing::movement(Channel::conversational, 0, 0.4, 0.1, 0.15,
                                            {{Param::frontalis_medialis_l, 0.8}, {Param::frontalis_medialis_r, 0.8},
                                             {Param::frontalis_lateralis_l, 0.6}}, hz)
                        : testing::movement(Channel::emotion, 0, 1.0, 0.3, 0.3,
                                            {{Param::zygomatic_major_l, 0.9}, {Param::zygomatic_major_r, 0.9}}, hz);
  m.start += end - m.end;
  m.end = end;
  p.movements.push_back(m);
  return p;
}

TEST(LateSpeech, AfterAMovementNearTheLips) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int compared = 0;
  for (const int hz : {100, 60})
    for (const Resolution resolution : {Resolution::graded, Resolution::paper})
      for (const bool brow : {true, false}) {
        const Plan plan = after_movement(hz, resolution, brow, 0);
        const Tick lookahead = plan.config.dmin_offset[index(Param::zygomatic_major_l)];
        compared += behind_as_in_time(plan, brow ? "a brow raise, " : "a smile, ");
        if (resolution == Resolution::graded && brow) {
          const Fed tight = run(after_movement(hz, resolution, brow, 2 * lookahead), lookahead - 1);
          EXPECT_EQ(tight.speech, Status::late_movement) << "a brow raise, " << hz << " Hz: two lookaheads tighter";
        }
      }
  EXPECT_EQ(compared, 40);
}

// A release before the speech (an interrupt's: a movement with no target
// that the channel's curve falls into from a smile, lasting to long after
// the speech's start for the channel's order): counted to the end of its
// fall (EngineCore::reach_until), not to its end, so the speech goes behind
// the head once the fall ended the same window before it as a movement
// near the lips (the frames of the same items fed in time, the head 2 to
// L − 1 past it); with the fall ending a lookahead later it is refused.
Plan after_release(int hz, Resolution resolution, Tick later) {
  Plan p = plan_of(hz, resolution, Other::none);
  const Tick lookahead = p.config.dmin_offset[index(Param::zygomatic_major_l)];
  p.speech = sentence(p.from - 1, hz);  // its first tick: p.from
  const Tick fallen = std::min(p.from - 2 * lookahead, p.from - lookahead - recovery_of(p.config)) + later;
  MovementSpec smile = testing::movement(Channel::emotion, 0, 3.0, 0.3, 0.3,
                                         {{Param::zygomatic_major_l, 0.9}, {Param::zygomatic_major_r, 0.9}}, hz);
  MovementSpec release = smile;
  release.target.fill(0);
  release.onset = smile.offset;
  release.offset = 0;
  release.start = fallen - smile.offset - 1;  // at 0 from start + the smile's offset on (+ 1: reach_until)
  release.end = p.from + hz;                  // long after: the smile's end + 1 in a live release
  smile.start = release.start - hz;
  smile.end = release.end - 1;
  p.movements = {smile, release};
  return p;
}

TEST(LateSpeech, AfterARelease) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  int compared = 0;
  for (const int hz : {100, 60})
    for (const Resolution resolution : {Resolution::graded, Resolution::paper}) {
      compared += behind_as_in_time(after_release(hz, resolution, 0), "after a release, ");
      const Tick lookahead = EngineConfig::at_rate(static_cast<std::uint16_t>(hz)).dmin_offset[index(Param::zygomatic_major_l)];
      const Fed tight = run(after_release(hz, resolution, lookahead + 2), lookahead - 1);
      EXPECT_EQ(tight.speech, Status::late_movement) << "a release, " << hz << " Hz: its fall a lookahead later";
    }
  EXPECT_EQ(compared, 20);
}

// The lips of the speech behind the head do move (the test above compares
// something), and the ticks before its start keep the rest.
TEST(LateSpeech, LipsMoveFromTheirStart) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  const Plan plan = plan_of(100, Resolution::graded, Other::none);
  const Fed late = run(plan, 29);
  ASSERT_EQ(late.speech, Status::ok);
  int before = 0, after = 0;
  for (const Frame& f : late.frames) {
    int& worst = f.tick < plan.from ? before : after;
    worst = std::max<int>(worst, f.value[index(Param::orbicularis_oris_pressor)]);
  }
  EXPECT_EQ(before, 0);
  EXPECT_GT(after, q(0.3));
}

// Graded, with a steady ceiling elsewhere on the face (the lids: eyes half
// closed by a conversational signal over a gaze's lid raise), the engine
// is never at rest, so the lowest ceiling in view comes from the runs of L
// ticks (view_by_runs) built before the speech came. Speech admitted behind
// the head lowers ceilings those runs cover (rounded lips, then closed ones
// lower the smile's zygomatics), and a smile starting under them must rise
// as it does with the speech in time: the runs are built again.
TEST(LateSpeech, ViewRunsSeeTheSpeechBehind) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  const int hz = 60;
  Plan p;
  p.config = EngineConfig::at_rate(hz);
  p.config.resolution = Resolution::graded;
  p.from = 182;
  p.last = p.from + 2 * hz;
  p.speech = {{46821, 50754, Viseme::oh, false, 1}, {50754, 51319, Viseme::PP, true, 1}};
  p.movements = {
      testing::movement(Channel::gaze, 0.5, 8.0, 0.2, 0.3, {{Param::levator_palpebrae_superioris_l, 0.9}}, hz),
      testing::movement(Channel::conversational, 1.0, 6.0, 0.2, 0.3, {{Param::orbicularis_oculi_palpebralis_l, 0.7}}, hz),
      testing::movement(Channel::emotion, 190.0 / hz, 1.5, 0.19, 0.4,
                        {{Param::zygomatic_major_l, 1.0}, {Param::zygomatic_major_r, 1.0}, {Param::zygomatic_minor_l, 0.6}}, hz)};
  testing::sort_plan(p.movements);
  const Fed in_time = run(p, 0);
  ASSERT_EQ(in_time.speech, Status::ok);
  const Tick lookahead = p.config.dmin_offset[index(Param::zygomatic_major_l)];
  int compared = 0;
  for (Tick behind = 1; behind <= lookahead; ++behind) {
    const Fed late = run(p, behind);
    if (late.speech != Status::ok) continue;
    expect_as_in_time(late, in_time, "head " + std::to_string(behind) + " past the speech");
    ++compared;
  }
  EXPECT_GE(compared, 10);
}

// Not down to the next emitted tick itself, nor while a speech cut is under way.
TEST(LateSpeech, RefusedAtTheEmittedTick) {
  if (!detail::kSimdLanes) GTEST_SKIP() << "speech behind the head needs 128-bit lanes";
  auto engine = std::make_unique<Engine<>>();
  ASSERT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  Frame f;
  while (engine->next_head_tick() < 200) {
    ASSERT_EQ(engine->step(), Status::ok);
    while (!engine->frames().empty()) ASSERT_TRUE(engine->frames().pop(f));
  }
  const Tick emit = engine->next_emit_tick();
  EXPECT_FALSE(engine->segment_admissible({emit * 256, emit * 256 + 2000, Viseme::aa, false, 1}));
  EXPECT_TRUE(engine->segment_admissible({(emit + 1) * 256, (emit + 1) * 256 + 2000, Viseme::aa, false, 1}));
}

}  // namespace
}  // namespace mien
