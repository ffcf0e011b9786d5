// The channel generators (engine/include/mien/engine/generators.hpp) over
// long seeded runs: blink statistics listening and speaking, the main
// sequence of saccades, head drift, yielding to scripted movements,
// determinism; and that the engine accepts everything they emit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

#include "engine_harness.hpp"
#include "mien/engine/generators.hpp"

namespace mien {
namespace {

// A plan context: speaking over given tick ranges, scripted movements per channel.
class FakeContext final : public PlanContext {
 public:
  std::vector<std::pair<Tick, Tick>> speech;
  std::vector<MovementSpec> scripted;  // sorted by start
  bool speaking(Tick t) const override {
    return std::any_of(speech.begin(), speech.end(), [&](const auto& s) { return s.first <= t && t < s.second; });
  }
  bool next_scripted(Channel c, Tick t, Tick& start, Tick& end) const override {
    for (const auto& m : scripted)
      if (m.channel == c && m.end > t) {
        start = m.start;
        end = m.end;
        return true;
      }
    return false;
  }
};

std::vector<MovementSpec> generate(const FakeContext& ctx, Tick end, std::uint64_t seed, bool blinks = true,
                                   bool idle = true) {
  GeneratorConfig cfg;
  cfg.blinks = blinks;
  cfg.idle_motion = idle;
  cfg.seed = seed;
  cfg.tick_hz = 100;
  cfg.end = end;
  auto g = std::make_unique<Generators>();
  g->configure(cfg, ctx);
  std::vector<MovementSpec> out;
  for (MovementSpec m; g->next(m);) out.push_back(m);
  return out;
}

std::vector<MovementSpec> on(const std::vector<MovementSpec>& v, Channel c) {
  std::vector<MovementSpec> out;
  std::copy_if(v.begin(), v.end(), std::back_inserter(out), [&](const MovementSpec& m) { return m.channel == c; });
  return out;
}

struct BlinkStats {
  double per_minute, mean_interval, median_interval;
  Tick shortest_gap;  // from one blink's end to the next one's start
};

BlinkStats blink_stats(const std::vector<MovementSpec>& blinks, Tick span) {
  std::vector<double> intervals;
  Tick gap = 1 << 30;
  for (std::size_t i = 1; i < blinks.size(); ++i) {
    intervals.push_back((blinks[i].start - blinks[i - 1].start) / 100.0);
    gap = std::min(gap, blinks[i].start - blinks[i - 1].end);
  }
  std::vector<double> sorted = intervals;
  std::sort(sorted.begin(), sorted.end());
  return {static_cast<double>(blinks.size()) * 6000.0 / span,
          std::accumulate(intervals.begin(), intervals.end(), 0.0) / static_cast<double>(intervals.size()),
          sorted[sorted.size() / 2], gap};
}

TEST(Generators, BlinkRatesFollowTheLiteratureAndRiseWhileSpeaking) {
  const Tick hour = 360000;
  FakeContext listening, speaking;
  speaking.speech = {{0, hour}};
  const auto quiet = on(generate(listening, hour, 7, true, false), Channel::manipulator);
  const auto talk = on(generate(speaking, hour, 7, true, false), Channel::manipulator);
  const BlinkStats q = blink_stats(quiet, hour), t = blink_stats(talk, hour);
  std::printf("blinks listening %.1f/min (mean interval %.2f s, median %.2f s), speaking %.1f/min (%.2f, %.2f)\n",
              q.per_minute, q.mean_interval, q.median_interval, t.per_minute, t.mean_interval, t.median_interval);
  // Bentivoglio et al. 1997: 17/min at rest, 26/min in conversation.
  EXPECT_GT(q.per_minute, 13);
  EXPECT_LT(q.per_minute, 21);
  EXPECT_GT(t.per_minute, 21);
  EXPECT_LT(t.per_minute, 31);
  EXPECT_GT(t.per_minute, q.per_minute * 1.2);
  // Log-normal: right-skewed, the mean above the median.
  EXPECT_GT(q.mean_interval, q.median_interval * 1.05);
  EXPECT_GT(t.mean_interval, t.median_interval * 1.05);
  // The refractory period and no overlap.
  EXPECT_GE(q.shortest_gap, 30);
  EXPECT_GE(t.shortest_gap, 30);
  for (const auto& b : quiet) {
    EXPECT_EQ(b.onset, 10);   // closes in 0.1 s
    EXPECT_EQ(b.offset, 20);  // opens over 0.2 s
    EXPECT_EQ(b.target[index(Param::orbicularis_oculi_palpebralis_l)], kOne);
    EXPECT_EQ(b.target[index(Param::orbicularis_oculi_palpebralis_r)], kOne);
  }
}

TEST(Generators, SameSeedSameMovementsOtherSeedOthers) {
  FakeContext ctx;
  const auto a = generate(ctx, 60000, 42), b = generate(ctx, 60000, 42), c = generate(ctx, 60000, 43);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].start, b[i].start);
    EXPECT_EQ(a[i].target, b[i].target);
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < std::min(a.size(), c.size()); ++i) same += a[i].start == c[i].start;
  EXPECT_LT(same, a.size() / 4);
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
    const double want_ms = 21 + 2.2 * amplitude;  // Carpenter 1988
    EXPECT_NEAR(m.onset * 10.0, want_ms, 10.5) << "saccade " << i << " of " << amplitude << " degrees";
    large += amplitude > 10;
    if (i + 1 < gaze.size()) {
      const Tick fixation = gaze[i + 1].start - m.start - m.onset;
      EXPECT_GE(fixation, 15) << "a fixation between saccades";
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

TEST(Generators, IdleMotionAndBlinksYieldToScriptedMovements) {
  FakeContext ctx;
  ctx.scripted.push_back(testing::movement(Channel::gaze, 10, 5, 0.3, 0.3, {{Param::eye_yaw, 0.8}}));
  ctx.scripted.push_back(testing::movement(Channel::head, 20, 4, 0.5, 0.5, {{Param::head_pitch, 0.5}}));
  ctx.scripted.push_back(testing::movement(Channel::manipulator, 30, 0.3, 0.1, 0.2, {{Param::orbicularis_oculi_palpebralis_l, 1}, {Param::orbicularis_oculi_palpebralis_r, 1}}));
  std::sort(ctx.scripted.begin(), ctx.scripted.end(), [](const auto& a, const auto& b) { return a.start < b.start; });
  const auto all = generate(ctx, 6000, 3);
  for (const auto& m : all) {
    for (const auto& s : ctx.scripted) {
      if (m.channel == s.channel) {
        EXPECT_TRUE(m.end <= s.start || m.start >= s.end) << "generated on " << index(m.channel) << " at " << m.start;
      }
    }
  }
  for (const auto& m : on(all, Channel::manipulator))
    EXPECT_TRUE(m.end + 30 <= 3000 || m.start >= 3030 + 30) << "a random blink within the refractory period of a scripted one";
  // And the engine takes the merged plan.
  std::vector<MovementSpec> plan = all;
  plan.insert(plan.end(), ctx.scripted.begin(), ctx.scripted.end());
  const auto run = testing::run_engine(EngineConfig::at_rate(100), plan, 6000);
  ASSERT_EQ(run.result.status, Status::ok);
  // The scripted gaze shows: the idle eyes gave way to it.
  EXPECT_NEAR(run.frames.at(1250).value[index(Param::eye_yaw)] / 16384.0, 0.8, 1e-3);
  EXPECT_NEAR(run.frames.at(2200).value[index(Param::head_pitch)] / 16384.0, 0.5, 1e-3);
}

TEST(Generators, HeadDriftIsSlowAndSmall) {
  FakeContext ctx;
  const auto head = on(generate(ctx, 60000, 11, false, true), Channel::head);
  ASSERT_GT(head.size(), 100u);
  for (const auto& m : head) {
    EXPECT_LE(std::abs(m.target[index(Param::head_pitch)]), 819);
    EXPECT_LE(std::abs(m.target[index(Param::head_yaw)]), 1311);
    EXPECT_LE(std::abs(m.target[index(Param::head_roll)]), 492);
    EXPECT_GE(m.onset, 120);  // reached over 1.2 s or more
  }
  const auto run = testing::run_engine(EngineConfig::at_rate(100), head, 60000);
  ASSERT_EQ(run.result.status, Status::ok);
  double biggest_step = 0;
  for (std::size_t k = 1; k < run.frames.size(); ++k)
    biggest_step = std::max(biggest_step, std::abs(run.frames[k].value[index(Param::head_yaw)] -
                                                   run.frames[k - 1].value[index(Param::head_yaw)]) / 16384.0);
  EXPECT_LT(biggest_step, 0.01) << "per tick";
}

}  // namespace
}  // namespace mien
