// The idle gaze (engine/src/generators/gaze.cpp): the main sequence of
// saccades, blinks with large shifts, the vestibulo-ocular reflex, gaze on
// the partner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "generators_harness.hpp"

namespace mien {
namespace {

using gentest::FakeContext;
using gentest::frames_of;
using gentest::generate;
using gentest::on;

// World gaze (degrees): the eyes' angle plus the head's, as the simulator draws them.
double world_yaw(const Frame& e, const Frame& h) {
  return (e.value[index(Param::eye_yaw)] * kEyeYawDegreesPerUnit + h.value[index(Param::head_yaw)] * kHeadYawDegreesPerUnit) /
         static_cast<double>(kOne);
}
double world_pitch(const Frame& e, const Frame& h) {
  return (e.value[index(Param::eye_pitch)] * kEyePitchDegreesPerUnit +
          h.value[index(Param::head_pitch)] * kHeadPitchDegreesPerUnit) /
         static_cast<double>(kOne);
}

TEST(Generators, SaccadesFollowTheMainSequenceBetweenFixationsWithinRange) {
  FakeContext ctx;
  const auto gaze = on(generate(ctx, 360000, 5, false, true), Channel::gaze);
  ASSERT_GT(gaze.size(), 1000u);  // an hour: no frozen stare
  double prev_yaw = 0, prev_pitch = 0;
  int large = 0;
  for (std::size_t i = 0; i < gaze.size(); ++i) {
    const MovementSpec& m = gaze[i];
    const double yaw = m.target[index(Param::eye_yaw)] / 16384.0, pitch = m.target[index(Param::eye_pitch)] / 16384.0;
    ASSERT_LE(std::fabs(yaw), 15.0 / 40 + 1e-4);
    ASSERT_LE(std::fabs(pitch), 10.0 / 30 + 1e-4);
    const double amplitude = std::hypot((yaw - prev_yaw) * 40, (pitch - prev_pitch) * 30);  // degrees
    large += amplitude > 10;
    if (i + 1 < gaze.size()) {
      EXPECT_GE(gaze[i + 1].start - m.start, 15) << "a fixation between saccades";
      EXPECT_GT(m.end, gaze[i + 1].start);  // a chain: the next one takes over
      EXPECT_LT(m.end, gaze[i + 1].end);
    }
    prev_yaw = yaw;
    prev_pitch = pitch;
  }
  EXPECT_GT(large, 50);
}

TEST(Generators, LargeGazeShiftsOftenBringABlink) {
  FakeContext ctx;
  const auto all = generate(ctx, 360000, 9);
  const auto gaze = on(all, Channel::gaze), blinks = on(all, Channel::manipulator);
  int large = 0, with_blink = 0;
  double prev_yaw = 0, prev_pitch = 0;
  for (const auto& m : gaze) {
    const double yaw = m.target[index(Param::eye_yaw)] / 16384.0, pitch = m.target[index(Param::eye_pitch)] / 16384.0;
    if (std::hypot((yaw - prev_yaw) * 40, (pitch - prev_pitch) * 30) >= 12) {
      ++large;
      with_blink += std::any_of(blinks.begin(), blinks.end(), [&](const MovementSpec& b) { return b.start == m.start; });
    }
    prev_yaw = yaw;
    prev_pitch = pitch;
  }
  ASSERT_GT(large, 50);
  EXPECT_GT(with_blink, large / 3);
}

// Main sequence (Carpenter 1988): 21 ms + 2.2 ms per degree; measured on
// the frames at 1000 Hz, from a saccade's start until the eye is within
// 2 % of its amplitude (0.05° at least) of the target.
TEST(Generators, SaccadesLastTheMainSequenceOnTheFrames) {
  FakeContext ctx;
  const Tick end = 600000;  // 10 minutes at 1000 Hz
  const auto gaze = on(generate(ctx, end, 5, false, true, 1000), Channel::gaze);
  const auto f = frames_of(gaze, end - 1, 1000);
  ASSERT_GT(gaze.size(), 200u);
  std::vector<double> ratio;
  double peak = 0;
  for (std::size_t i = 1; i + 1 < gaze.size(); ++i) {
    const MovementSpec& m = gaze[i];
    const double y0 = f[static_cast<std::size_t>(m.start)].value[index(Param::eye_yaw)] * 40.0 / kOne;
    const double p0 = f[static_cast<std::size_t>(m.start)].value[index(Param::eye_pitch)] * 30.0 / kOne;
    const double y1 = m.target[index(Param::eye_yaw)] * 40.0 / kOne, p1 = m.target[index(Param::eye_pitch)] * 30.0 / kOne;
    const double amplitude = std::hypot(y1 - y0, p1 - p0);
    if (amplitude < 0.5) continue;  // the zero movement closing a chain, a jitter
    const double tol = std::max(0.05, 0.02 * amplitude);
    Tick t = m.start;
    for (; t < gaze[i + 1].start; ++t) {
      const double y = f[static_cast<std::size_t>(t)].value[index(Param::eye_yaw)] * 40.0 / kOne, p = f[static_cast<std::size_t>(t)].value[index(Param::eye_pitch)] * 30.0 / kOne;
      if (std::hypot(y - y1, p - p1) <= tol) break;
      if (t > m.start) {
        const double py = f[static_cast<std::size_t>(t - 1)].value[index(Param::eye_yaw)] * 40.0 / kOne, pp = f[static_cast<std::size_t>(t - 1)].value[index(Param::eye_pitch)] * 30.0 / kOne;
        peak = std::max(peak, std::hypot(y - py, p - pp) * 1000);
      }
    }
    ratio.push_back((t - m.start) / (21 + 2.2 * amplitude));
  }
  std::sort(ratio.begin(), ratio.end());
  std::printf("%zu saccades: duration / main sequence min %.2f median %.2f max %.2f; peak velocity %.0f deg/s\n",
              ratio.size(), ratio.front(), ratio[ratio.size() / 2], ratio.back(), peak);
  ASSERT_GT(ratio.size(), 100u);
  EXPECT_GE(ratio.front(), 0.75);
  EXPECT_LE(ratio.back(), 1.25);
  EXPECT_LT(peak, 600);
}

// Vestibulo-ocular reflex: with the head drifting and nodding (100 scripted
// nods), the eyes counter-rotate so the gaze stays on its target between
// saccades. Measured as the retinal slip: how fast the world gaze moves
// between saccades, against the same without the reflex; three ways: none,
// the generator's pursuit steps (EngineConfig::vor off, the eyes planned
// against the head's frames), and the engine's reflex every tick (vor on).
struct Slip {
  double slip = 0;        // °/s of world gaze over half-second windows free of saccades
  double world_tick = 0;  // the largest world gaze change in one tick outside saccades, °
  double eye_tick = 0;    // the largest eye step in one tick outside saccades, °
  double head_speed = 0;  // °/s of head over the same windows
};
// saccade_plan: movements that are all saccades (the reflex's: they start
// when the pursuit steps' saccades start, the same draws).
Slip slip_of(const std::vector<Frame>& eyes, const std::vector<Frame>& h, const std::vector<MovementSpec>& saccade_plan) {
  // Over every half second free of saccades (the eyes turning faster than
  // 30°/s in the head): how far the world gaze moved, per second (one Q14
  // step a tick is 0.24°/s of quantisation: hence windows, not ticks).
  const std::size_t w = 50;
  Slip s;
  std::vector<std::size_t> saccades(eyes.size() + 1, 0);  // prefix count of saccade ticks
  for (std::size_t k = 1; k < eyes.size(); ++k) {
    const double ey = (eyes[k].value[index(Param::eye_yaw)] - eyes[k - 1].value[index(Param::eye_yaw)]) * 40.0 / kOne;
    const double ep = (eyes[k].value[index(Param::eye_pitch)] - eyes[k - 1].value[index(Param::eye_pitch)]) * 30.0 / kOne;
    const bool saccade = std::hypot(ey, ep) * 100 > 30;
    saccades[k + 1] = saccades[k] + saccade;
  }
  // Per tick: outside the saccades' first 120 ms (the main sequence's
  // longest, 25°, is 76 ms; a small one turns slower than 30°/s).
  std::vector<bool> landing(eyes.size(), false);
  for (const MovementSpec& m : saccade_plan)
    for (Tick t = m.start; t <= m.start + 12 && t < static_cast<Tick>(eyes.size()); ++t) landing[static_cast<std::size_t>(t)] = true;
  for (std::size_t k = 1; k < eyes.size(); ++k) {
    if (landing[k]) continue;
    const double ey = (eyes[k].value[index(Param::eye_yaw)] - eyes[k - 1].value[index(Param::eye_yaw)]) * 40.0 / kOne;
    const double ep = (eyes[k].value[index(Param::eye_pitch)] - eyes[k - 1].value[index(Param::eye_pitch)]) * 30.0 / kOne;
    s.eye_tick = std::max(s.eye_tick, std::hypot(ey, ep));
    s.world_tick = std::max(s.world_tick, std::hypot(world_yaw(eyes[k], h[k]) - world_yaw(eyes[k - 1], h[k - 1]),
                                                     world_pitch(eyes[k], h[k]) - world_pitch(eyes[k - 1], h[k - 1])));
  }
  double world = 0, moved = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k + w < eyes.size(); ++k) {
    if (saccades[k + w + 1] != saccades[k + 1]) continue;
    world += std::hypot(world_yaw(eyes[k + w], h[k + w]) - world_yaw(eyes[k], h[k]),
                        world_pitch(eyes[k + w], h[k + w]) - world_pitch(eyes[k], h[k])) * 2;
    moved += std::hypot(h[k + w].value[index(Param::head_yaw)] - h[k].value[index(Param::head_yaw)],
                        h[k + w].value[index(Param::head_pitch)] - h[k].value[index(Param::head_pitch)]) * 80.0 / kOne;
    ++n;
  }
  s.head_speed = moved / static_cast<double>(n);
  s.slip = world / static_cast<double>(n);
  return s;
}

TEST(Generators, EyesCounterRotateAsTheHeadMoves) {
  const Tick end = 60000;
  FakeContext ctx;
  for (int i = 0; i < 100; ++i) {  // a nod every 6 s: down 0.06 (2.4°) over 0.2 s, back over 0.3 s
    MovementSpec m{};
    m.channel = Channel::head;
    m.start = 300 + 600 * i;
    m.end = m.start + 50;
    m.onset = 20;
    m.offset = 30;
    m.target[index(Param::head_pitch)] = testing::q(-0.06);
    ctx.scripted.push_back(m);
  }
  auto head = on(generate(ctx, end, 21, false, true), Channel::head);
  head.insert(head.end(), ctx.scripted.begin(), ctx.scripted.end());
  std::sort(head.begin(), head.end(), [](const auto& a, const auto& b) { return a.start < b.start; });
  const auto h = frames_of(head, end - 1);
  // The engine's reflex: world targets, the head subtracted every tick.
  const auto world = on(generate(ctx, end, 21, false, true, 100, true), Channel::gaze);
  std::vector<MovementSpec> plan = head;
  plan.insert(plan.end(), world.begin(), world.end());
  EngineConfig cfg = EngineConfig::at_rate(100);
  cfg.vor = true;
  const auto run = testing::run_engine<firmware::AppEngine>(cfg, plan, end - 1);
  ASSERT_EQ(run.result.status, Status::ok);
  ASSERT_EQ(run.frames.size(), static_cast<std::size_t>(end));
  const Slip vor = slip_of(run.frames, run.frames, world);
  const Slip without = slip_of(frames_of(on(generate(ctx, end, 21, false, true), Channel::gaze), end - 1), h, world);
  // The pursuit steps: the generator plans the eyes against the head's frames.
  ctx.head = h;
  const auto gaze = on(generate(ctx, end, 21, false, true), Channel::gaze);
  const Slip steps = slip_of(frames_of(gaze, end - 1), h, world);
  for (std::size_t k = 0; k < run.frames.size(); ++k)  // the head as it was without the eyes beside it
    ASSERT_EQ(run.frames[k].value[index(Param::head_pitch)], h[k].value[index(Param::head_pitch)]) << k;
  std::printf("retinal slip between saccades (the head moving %.3f deg/s): %.3f deg/s without the reflex, %.3f with pursuit "
              "steps, %.3f with the engine's reflex; largest world gaze change in a tick %.4f / %.4f / %.4f deg, largest "
              "eye step in a tick %.4f / %.4f / %.4f deg; %zu gaze movements with steps, %zu with the engine's reflex\n",
              without.head_speed, without.slip, steps.slip, vor.slip, without.world_tick, steps.world_tick, vor.world_tick,
              without.eye_tick, steps.eye_tick, vor.eye_tick, gaze.size(), world.size());
  EXPECT_GT(without.slip, 0.5 * without.head_speed) << "the test's head moves the gaze without the reflex";
  EXPECT_LT(steps.slip, 0.125 * without.slip) << "pursuit steps of 110 ms or more (at most three in a lookahead)";
  // Every tick compensated: only the Q14 rounding of eye and head is left.
  EXPECT_LT(vor.slip, 0.04) << "the engine's counter-rotation every tick";
  EXPECT_LT(vor.world_tick, 0.01) << "no tick where the gaze slides with the head";
  EXPECT_LT(vor.eye_tick, without.world_tick + 0.01) << "the eyes step no further in a tick than the head";
  EXPECT_LT(world.size(), gaze.size() / 3) << "no pursuit steps: saccades only";
  // Every generated movement still fits the engine (five per channel at once, in order).
  for (std::size_t i = 1; i < gaze.size(); ++i) EXPECT_GT(gaze[i].end, gaze[i - 1].end);
}

// The engine's reflex on its own: eyes = world − head in each one's degrees
// (head pitch 40° a unit, eye pitch 30°), clamped to the eyes' range; off,
// the eyes are as the channels combine them (the paper's rule).
TEST(Generators, TheEnginesReflexTurnsTheEyesBackWithinRange) {
  MovementSpec head{}, gaze{};
  head.channel = Channel::head;
  head.start = 0;
  head.end = 200;
  head.onset = head.offset = 50;
  head.target[index(Param::head_yaw)] = testing::q(0.9);
  head.target[index(Param::head_pitch)] = testing::q(-0.3);
  gaze.channel = Channel::gaze;
  gaze.start = 0;
  gaze.end = 200;
  gaze.onset = gaze.offset = 10;
  gaze.target[index(Param::eye_yaw)] = testing::q(-0.5);
  gaze.target[index(Param::eye_pitch)] = testing::q(0.2);
  for (const bool vor : {false, true}) {
    EngineConfig cfg = EngineConfig::at_rate(100);
    cfg.vor = vor;
    const auto run = testing::run_engine<firmware::AppEngine>(cfg, {head, gaze}, 199);
    ASSERT_EQ(run.result.status, Status::ok);
    const Frame& f = run.frames[100];  // both at their targets
    ASSERT_EQ(f.value[index(Param::head_yaw)], testing::q(0.9));
    EXPECT_EQ(f.value[index(Param::eye_yaw)], vor ? -kOne : testing::q(-0.5)) << "−0.5 − 0.9, clamped";
    EXPECT_EQ(f.value[index(Param::eye_pitch)],
              vor ? testing::q(0.2) + testing::q(0.3) * 4 / 3 : testing::q(0.2)) << "0.2 + 0.3 · 40/30";
  }
}

// Gaze on the partner's face (world gaze within 3.5° of straight ahead):
// about 75 % of the time listening, 40 % speaking (Argyle & Cook 1976).
TEST(Generators, GazeRestsOnThePartnerMostlyWhileListening) {
  const Tick end = 60000;
  for (const bool talking : {false, true}) {
    FakeContext ctx;
    if (talking) ctx.speech.push_back({0, end});
    const auto f = frames_of(on(generate(ctx, end, 31, false, true), Channel::gaze), end - 1);
    std::size_t on_partner = 0;
    for (const Frame& x : f)
      on_partner += std::hypot(x.value[index(Param::eye_yaw)] * 40.0 / kOne, x.value[index(Param::eye_pitch)] * 30.0 / kOne) <= 3.5;
    const double share = static_cast<double>(on_partner) / static_cast<double>(f.size());
    std::printf("gaze on the partner %.1f %% of the time %s\n", 100 * share, talking ? "speaking" : "listening");
    EXPECT_NEAR(share, talking ? 0.40 : 0.75, 0.08);
  }
}

}  // namespace
}  // namespace mien
