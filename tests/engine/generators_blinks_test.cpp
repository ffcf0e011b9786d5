// The blink generator (engine/src/generators/blinks.cpp) over long seeded
// runs: rates listening and speaking, one budget with scripted blinks, a
// busy manipulator channel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>

#include "generators_harness.hpp"

namespace mien {
namespace {

using gentest::FakeContext;
using gentest::frames_of;
using gentest::generate;
using gentest::on;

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

// The random blinks and the script's own (sentence-end blinks from
// auto_signals) share one budget: the rates stay the literature's and no
// interval value piles up at a floor.
TEST(Generators, BlinksShareOneBudgetWithScriptedBlinks) {
  const Tick hour = 360000;
  for (const bool talking : {true, false}) {
    FakeContext ctx;
    if (talking) ctx.speech = {{0, hour}};
    Pcg32 rng(99, 1);
    for (Tick t = 300; t + 40 < hour; t += 250 + static_cast<Tick>(rng.below(400)))  // a sentence every 2.5–6.5 s
      ctx.scripted.push_back(testing::movement(Channel::manipulator, t / 100.0, 0.35, 0.12, 0.23,
                                               {{Param::orbicularis_oculi_palpebralis_l, 1}, {Param::orbicularis_oculi_palpebralis_r, 1}}));
    auto blinks = on(generate(ctx, hour, 7, true, false), Channel::manipulator);
    const std::size_t random = blinks.size();
    blinks.insert(blinks.end(), ctx.scripted.begin(), ctx.scripted.end());
    testing::sort_plan(blinks);
    std::map<Tick, int> counts;
    for (std::size_t i = 1; i < blinks.size(); ++i) {
      ASSERT_GT(blinks[i].start, blinks[i - 1].end) << "blinks overlap";
      ++counts[blinks[i].start - blinks[i - 1].start];
    }
    int most = 0;
    for (const auto& [interval, n] : counts) most = std::max(most, n);
    const double per_minute = static_cast<double>(blinks.size()) * 6000.0 / hour,
                 top = static_cast<double>(most) / static_cast<double>(blinks.size() - 1);
    std::printf("%s: %.1f blinks/min (%zu random, %zu scripted); the commonest interval %.1f %% of them\n",
                talking ? "speaking" : "listening", per_minute, random, ctx.scripted.size(), 100 * top);
    EXPECT_GE(per_minute, talking ? 20 : 15);
    EXPECT_LE(per_minute, talking ? 28 : 20);
    EXPECT_LE(top, 0.05);
  }
}

// A manipulator channel busy end to end with chained scripted movements:
// the generated ones fit around them or are left out, never nested.
TEST(Generators, BusyChannelStaysValid) {
  FakeContext ctx;
  for (int i = 0; i < 400; ++i)  // 0.6 s each, the next from 0.5 s: chained, none nested
    ctx.scripted.push_back(testing::movement(Channel::manipulator, i * 0.5, 0.6, 0.2, 0.2, {{Param::orbicularis_oculi_palpebralis_l, 0.3}}));
  ctx.scripted.push_back(testing::movement(Channel::head, 30, 60, 0.5, 0.5, {{Param::head_pitch, 0.2}}));
  ctx.scripted.push_back(testing::movement(Channel::gaze, 40, 0.4, 0.1, 0.1, {{Param::eye_yaw, 0.2}}));
  auto plan = generate(ctx, 30000, 8);
  const std::size_t blinks = on(plan, Channel::manipulator).size();
  plan.insert(plan.end(), ctx.scripted.begin(), ctx.scripted.end());
  testing::sort_plan(plan);
  const auto run = testing::run_engine(EngineConfig::at_rate(100), plan, 30000);
  EXPECT_EQ(run.result.status, Status::ok) << [&] {
    const MovementSpec& m = plan.at(run.result.failed_index);
    return std::to_string(index(m.channel)) + " " + std::to_string(m.start) + ".." + std::to_string(m.end);
  }();
  for (const auto& b : on(plan, Channel::manipulator)) {
    if (b.target[index(Param::orbicularis_oculi_palpebralis_r)] != 0) {
      EXPECT_GE(b.start, 20000) << "a random blink inside the busy span";
    }
  }
  (void)blinks;
}

}  // namespace
}  // namespace mien
