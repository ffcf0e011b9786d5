// The engine's contract: errors as values, capacities, streaming, the ring.
#include <gtest/gtest.h>

#include <memory>

#include "engine_harness.hpp"

namespace mien {
namespace {

using testing::movement;
using P = Param;
using C = Channel;

std::unique_ptr<Engine<>> configured(const EngineConfig& c = EngineConfig::at_rate(100)) {
  auto e = std::make_unique<Engine<>>();
  EXPECT_EQ(e->configure(c), Status::ok);
  return e;
}

TEST(EngineApi, RejectsBadConfigurations) {
  Engine<> e;
  EngineConfig c = EngineConfig::at_rate(100);
  c.tick_hz = 0;
  EXPECT_EQ(e.configure(c), Status::invalid_config);
  // The tick rates are limits.hpp's, both ends included (Dmin− 1 tick, so
  // 1000 Hz fits Engine<>'s lookahead).
  const auto at = [](int hz) {
    EngineConfig r = EngineConfig::at_rate(static_cast<std::uint16_t>(hz));
    r.dmin_offset.fill(1);
    return r;
  };
  for (const int hz : {int{kMinTickHz}, int{kMaxTickHz}}) EXPECT_EQ(e.configure(at(hz)), Status::ok) << hz;
  for (const int hz : {kMinTickHz - 1, kMaxTickHz + 1}) EXPECT_EQ(e.configure(at(hz)), Status::invalid_config) << hz;
  c = EngineConfig::at_rate(100);
  c.priority[1] = c.priority[0];  // repeated channel
  EXPECT_EQ(e.configure(c), Status::invalid_config);
  c = EngineConfig::at_rate(100);
  c.threshold = 0;
  EXPECT_EQ(e.configure(c), Status::invalid_config);
  c = EngineConfig::at_rate(100);
  c.dmin_offset[3] = static_cast<Tick>(kDefaultLookaheadCapacity);  // needs capacity + 1 entries
  EXPECT_EQ(e.configure(c), Status::invalid_config);
  c.dmin_offset[3] = static_cast<Tick>(kDefaultLookaheadCapacity - 1);
  EXPECT_EQ(e.configure(c), Status::ok);
  EXPECT_EQ(e.lookahead_ticks(), static_cast<Tick>(kDefaultLookaheadCapacity - 1));
  Engine<> fresh;
  EXPECT_EQ(fresh.step(), Status::not_configured);
}

TEST(EngineApi, RejectsBadMovements) {
  auto e = configured();
  EXPECT_EQ(e->add_movement(movement(C::emotion, 1, 0, 0, 0, {})), Status::invalid_movement);  // empty
  EXPECT_EQ(e->add_movement(movement(C::emotion, 1, 1, 0.6, 0.6, {})), Status::invalid_movement);  // Do+Dr > D
  EXPECT_EQ(e->add_movement(movement(C::emotion, 1, 1, 0, 0, {{P::masseter, -0.1}})), Status::invalid_movement);
  EXPECT_EQ(e->add_movement(movement(C::head, 1, 1, 0, 0, {{P::head_yaw, -1.0}})), Status::ok);
  MovementSpec big = movement(C::gaze, 1, 1, 0, 0, {});
  big.target[index(P::eye_yaw)] = kOne + 1;
  EXPECT_EQ(e->add_movement(big), Status::invalid_movement);
}

TEST(EngineApi, EnforcesSequentialMovementsPerChannel) {
  auto e = configured();
  ASSERT_EQ(e->add_movement(movement(C::emotion, 1, 4, 1, 1, {{P::masseter, 0.5}})), Status::ok);
  EXPECT_EQ(e->add_movement(movement(C::emotion, 0.5, 6, 1, 1, {})), Status::out_of_order);
  EXPECT_EQ(e->add_movement(movement(C::emotion, 1, 6, 1, 1, {})), Status::nested_movement);  // same start
  EXPECT_EQ(e->add_movement(movement(C::emotion, 2, 2, 0.5, 0.5, {})), Status::nested_movement);  // ends inside
  EXPECT_EQ(e->add_movement(movement(C::emotion, 2, 4, 0.5, 0.5, {})), Status::ok);
  EXPECT_EQ(e->add_movement(movement(C::speech, 0, 1, 0, 0, {})), Status::ok);  // other channels are free
}

TEST(EngineApi, LateMovementsAreRejected) {
  auto e = configured();
  Frame f;
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(e->step(), Status::ok);
    while (!e->frames().empty()) ASSERT_TRUE(e->frames().pop(f));
  }
  EXPECT_EQ(e->next_head_tick(), 50);
  // A conflicting muscle needs the lookahead: at or after the head only.
  EXPECT_EQ(e->add_movement(movement(C::emotion, 0.49, 1, 0, 0, {{P::zygomatic_major_l, 0.5}})), Status::late_movement);
  EXPECT_EQ(e->add_movement(movement(C::emotion, 0.50, 1, 0, 0, {{P::zygomatic_major_l, 0.5}})), Status::ok);
  // One that blocks nothing (eye angles) may start behind the head, down to
  // the next emitted tick (20 = 50 − the 30-tick lookahead), not before.
  EXPECT_EQ(e->add_movement(movement(C::gaze, 0.19, 1, 0, 0, {{P::eye_yaw, 0.3}})), Status::late_movement);
  EXPECT_EQ(e->add_movement(movement(C::gaze, 0.20, 1, 0, 0, {{P::eye_yaw, 0.3}})), Status::ok);
}

// A movement admitted behind the head plays as if it had come in time: the
// ticks the head has evaluated (their rows kept for emission where there are
// 128-bit lanes) are evaluated again for its channel.
TEST(EngineApi, ALateMovementPlaysAsIfInTime) {
  const auto run = [](bool late) {
    auto e = configured();
    EXPECT_EQ(e->add_movement(movement(C::gaze, 0.1, 0.3, 0.1, 0.1, {{P::eye_yaw, -0.4}})), Status::ok);
    const MovementSpec look = movement(C::gaze, 0.25, 0.5, 0.1, 0.1, {{P::eye_yaw, 0.6}, {P::eye_pitch, 0.2}});
    if (!late) {
      EXPECT_EQ(e->add_movement(look), Status::ok);
    }
    std::vector<Frame> frames;
    Frame f;
    for (int i = 0; i < 120; ++i) {
      if (late && i == 40) {  // head 40, next emitted tick 10
        EXPECT_EQ(e->add_movement(look), Status::ok);
      }
      EXPECT_EQ(e->step(), Status::ok);
      while (e->frames().pop(f)) frames.push_back(f);
    }
    return frames;
  };
  const std::vector<Frame> in_time = run(false), late = run(true);
  ASSERT_EQ(in_time.size(), late.size());
  bool moved = false;
  for (std::size_t i = 0; i < in_time.size(); ++i) {
    EXPECT_EQ(in_time[i].value, late[i].value) << "tick " << in_time[i].tick;
    moved = moved || in_time[i].value[index(P::eye_yaw)] > kOne / 2;
  }
  EXPECT_TRUE(moved);  // the look is in the frames
}

TEST(EngineApi, CapacityIsReportedNotDropped) {
  auto e = configured();
  // Six movements starting within the lookahead window in one channel.
  for (std::size_t i = 0; i < kDefaultSlotsPerChannel; ++i)
    ASSERT_EQ(e->add_movement(movement(C::emotion, 0.01 * static_cast<double>(i + 1), 1 + 0.01 * static_cast<double>(i), 0, 0, {})), Status::ok);
  EXPECT_EQ(e->add_movement(movement(C::emotion, 0.2, 2, 0, 0, {})), Status::capacity_exceeded);
}

TEST(EngineApi, RingFullStallsTheEngine) {
  auto e = configured();
  const Tick primed = e->lookahead_ticks();
  int steps = 0;
  while (e->step() == Status::ok) ++steps;
  EXPECT_EQ(steps, primed + static_cast<int>(kDefaultRingFrames));
  EXPECT_EQ(e->step(), Status::ring_full);
  EXPECT_EQ(e->frames().size(), kDefaultRingFrames);
  Frame f;
  ASSERT_TRUE(e->frames().pop(f));
  EXPECT_EQ(f.tick, 0);
  EXPECT_EQ(e->step(), Status::ok);  // room again
}

TEST(EngineApi, HoursOfMovementsPlayInFixedMemory) {
  // One hour at 100 Hz with a movement every 1.5 s in four channels
  // (~9600 movements), fed as the head approaches them.
  std::vector<MovementSpec> plan;
  const C channels[] = {C::emotion, C::conversational, C::gaze, C::head};
  for (int i = 0; i < 2400; ++i)
    for (const C c : channels)
      plan.push_back(movement(c, 1.5 * i, 2.0, 0.4, 0.4,
                              {{c == C::gaze ? P::eye_yaw : c == C::head ? P::head_yaw : P::frontalis_medialis_l,
                                (i % 2 ? 0.6 : 0.3)}}));
  auto e = configured();
  testing::sort_plan(plan);
  std::size_t held_max = 0;
  std::size_t next = 0;
  Tick emitted = 0;
  Frame f;
  const Tick last = testing::last_tick_of(plan);
  while (e->next_emit_tick() <= last) {
    while (next < plan.size() && plan[next].start <= e->next_head_tick()) ASSERT_EQ(e->add_movement(plan[next++]), Status::ok);
    ASSERT_EQ(e->step(), Status::ok);
    for (const C c : channels) held_max = std::max(held_max, e->movements_held(c));
    while (!e->frames().empty()) {
      ASSERT_TRUE(e->frames().pop(f));
      ASSERT_EQ(f.tick, emitted++);
    }
  }
  EXPECT_EQ(next, plan.size());
  EXPECT_LE(held_max, 3u);
  EXPECT_EQ(emitted, last + 1);
}

TEST(EngineApi, RehearsalFailsWhereTheRunFails) {
  std::vector<MovementSpec> plan;
  for (int i = 0; i < 40; ++i) plan.push_back(movement(C::emotion, 0.5 * i, 1.0, 0.1, 0.1, {{P::masseter, 0.5}}));
  for (int i = 0; i < 6; ++i) plan.push_back(movement(C::gaze, 10 + 0.02 * i, 1 + 0.02 * i, 0, 0, {{P::eye_yaw, 0.2}}));
  testing::sort_plan(plan);
  const Tick last = testing::last_tick_of(plan);
  auto a = configured();
  testing::CollectSink sink;
  const auto run = testing::run_arrays(*a, plan, {}, last, sink);
  auto b = configured();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto rehearsal = firmware::rehearse(*b, source, last);
  EXPECT_EQ(run.status, Status::capacity_exceeded);
  EXPECT_EQ(rehearsal.status, run.status);
  EXPECT_EQ(rehearsal.failed_index, run.failed_index);
  EXPECT_EQ(b->step(), Status::not_configured);  // curves' state is stale after a rehearsal
  ASSERT_EQ(b->configure(EngineConfig::at_rate(100)), Status::ok);
  EXPECT_EQ(b->step(), Status::ok);
}

TEST(EngineApi, SameSeedSameSequence) {
  EngineConfig c = EngineConfig::at_rate(100);
  c.seed = 1234;
  auto a = configured(c);
  auto b = configured(c);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a->rng().next(), b->rng().next());
}

// A conflict table of one's own that pairs parameters outside the default
// table's in 16..31 (the outer brow raiser with the eye closing): graded,
// a blink holds a raised brow back and lets it come back after, as it does
// a smile under the lips (advance_graded_ceiling takes those 8 parameters
// in a row then, not only the default's conflicting ones).
TEST(EngineApi, OwnConflictsOutsideTheDefaultsHoldBack) {
  const MusclePair pairs[] = {{10, 17}};
  EngineConfig config = EngineConfig::at_rate(100);
  config.resolution = Resolution::graded;
  config.conflicts = ConflictTable{pairs, 1};
  const auto run = testing::run_engine(config, {movement(C::emotion, 0.0, 3.0, 0.2, 0.2, {{P::frontalis_lateralis_l, 0.8}}),
                                                movement(C::conversational, 1.0, 0.6, 0.1, 0.1, {{P::orbicularis_oculi_palpebralis_l, 1.0}})});
  ASSERT_EQ(run.result.status, Status::ok);
  const auto brow = [&](Tick t) { return run.frames.at(static_cast<std::size_t>(t)).value[index(P::frontalis_lateralis_l)]; };
  EXPECT_EQ(brow(80), testing::q(0.8));
  EXPECT_LT(brow(130), testing::q(0.1));  // the lid closed: blocked
  EXPECT_EQ(brow(260), testing::q(0.8));
}

}  // namespace
}  // namespace mien
