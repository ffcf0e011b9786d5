// The channel generators (engine/include/mien/engine/generators.hpp) over
// long seeded runs: blink statistics listening and speaking, the main
// sequence of saccades, head drift, yielding to scripted movements,
// determinism; and that the engine accepts everything they emit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

#include "engine_harness.hpp"
#include "mien/engine/generators.hpp"
#include "mien/firmware/app_engine.hpp"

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
  std::vector<Frame> head;  // the head's frames, for the eyes' counter-rotation (empty: not known)
  bool head_at(Tick t, std::int16_t* out) const override {
    if (head.empty()) return false;
    const Frame& f = head[static_cast<std::size_t>(std::min<Tick>(t, static_cast<Tick>(head.size()) - 1))];
    out[0] = f.value[index(Param::head_pitch)];
    out[1] = f.value[index(Param::head_yaw)];
    out[2] = f.value[index(Param::head_roll)];
    return true;
  }
};

std::vector<MovementSpec> generate(const FakeContext& ctx, Tick end, std::uint64_t seed, bool blinks = true,
                                   bool idle = true, std::uint16_t hz = 100) {
  GeneratorConfig cfg;
  cfg.blinks = blinks;
  cfg.idle_motion = idle;
  cfg.seed = seed;
  cfg.tick_hz = hz;
  cfg.end = end;
  cfg.lookahead = hz * 3 / 10;  // the default Dmin− (300 ms)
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
        EXPECT_TRUE(m.end <= s.start || m.start >= s.end)
            << "generated on " << index(m.channel) << " at " << m.start << ".." << m.end << " onset " << m.onset;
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
  }
  const auto run = testing::run_engine(EngineConfig::at_rate(100), head, 60000);
  ASSERT_EQ(run.result.status, Status::ok);
  double biggest_step = 0;
  for (std::size_t k = 1; k < run.frames.size(); ++k)
    biggest_step = std::max(biggest_step, std::abs(run.frames[k].value[index(Param::head_yaw)] -
                                                   run.frames[k - 1].value[index(Param::head_yaw)]) / 16384.0);
  EXPECT_LT(biggest_step, 0.01) << "per tick";
}

// The channel's curve for a plan of one channel's movements.
std::vector<Frame> frames_of(const std::vector<MovementSpec>& plan, Tick last, std::uint16_t hz = 100) {
  const auto run = testing::run_engine<firmware::AppEngine>(EngineConfig::at_rate(hz), plan, last);  // Dmin at 1000 Hz
  EXPECT_EQ(run.result.status, Status::ok);
  if (run.frames.size() != static_cast<std::size_t>(last) + 1) ADD_FAILURE() << "frames missing";
  return run.frames;
}

// Ticks from `from` until parameter p is within `tolerance` (Q14) of `target`.
Tick reached_after(const std::vector<Frame>& f, Tick from, Param p, std::int32_t target, std::int32_t tolerance = 2) {
  for (Tick t = from; t < static_cast<Tick>(f.size()); ++t)
    if (std::abs(f[static_cast<std::size_t>(t)].value[index(p)] - target) <= tolerance) return t - from;
  return -1;
}

// Paper §5.2 shortens a concatenated rise to ξ = Do·log2(1 + PV − h): a
// chain plans onsets and offsets so the transition lasts what it asks.
TEST(Generators, ChainTransitionsLastAsAsked) {
  const std::uint8_t yaw = static_cast<std::uint8_t>(Param::head_yaw);
  detail::Chain chain;
  chain.reset(Channel::head, &yaw, 1, 1 << 20);
  const std::int16_t a = testing::q(0.05), b = testing::q(0.10), c = testing::q(0.02), d = testing::q(-0.03);
  std::vector<MovementSpec> plan;
  const auto take = [&] {
    for (MovementSpec m; chain.pop(m);) plan.push_back(m);
  };
  ASSERT_TRUE(chain.push(100, 150, &a, kMaxMovementEndTick));  // from rest
  ASSERT_TRUE(chain.push(400, 150, &b, kMaxMovementEndTick));  // a rise of 0.05
  take();
  ASSERT_TRUE(chain.push(700, 120, &c, kMaxMovementEndTick));  // a fall of 0.08
  take();
  ASSERT_TRUE(chain.push(1000, 90, &d, kMaxMovementEndTick));  // a fall through 0
  take();
  chain.close(1300, 100, kMaxMovementEndTick);
  take();
  ASSERT_EQ(plan.size(), 5u);
  const auto f = frames_of(plan, 1500);
  const Tick rise0 = reached_after(f, 100, Param::head_yaw, a), rise = reached_after(f, 400, Param::head_yaw, b);
  const Tick fall = reached_after(f, 700, Param::head_yaw, c), cross = reached_after(f, 1000, Param::head_yaw, d);
  const Tick rest = reached_after(f, 1300, Param::head_yaw, 0, 1);
  std::printf("transitions asked 150 150 120 90 100 ticks, took %d %d %d %d %d\n", rise0, rise, fall, cross, rest);
  EXPECT_NEAR(rise0, 150, 3);
  EXPECT_NEAR(rise, 150, 4);  // the paper's formula with Do = 150: 11 ticks
  EXPECT_NEAR(fall, 120, 4);
  EXPECT_NEAR(cross, 90, 4);
  EXPECT_NEAR(rest, 100, 4);
  EXPECT_EQ(f.back().value[index(Param::head_yaw)], 0);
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

// Idle head motion is continuous and slow: no frame-to-frame step above
// 0.02 of a head parameter at 100 Hz, and still (no head parameter moving
// by more than 1/16384 in a tick) in under 30 % of the frames.
TEST(Generators, HeadDriftIsContinuous) {
  FakeContext ctx;
  const Tick end = 60000;
  const auto head = on(generate(ctx, end, 11, false, true), Channel::head);
  const auto f = frames_of(head, end - 1);
  double biggest = 0;
  std::size_t still = 0;
  for (std::size_t k = 1; k < f.size(); ++k) {
    int moving = 0;
    for (Param p : {Param::head_pitch, Param::head_yaw, Param::head_roll}) {
      const int d = std::abs(f[k].value[index(p)] - f[k - 1].value[index(p)]);
      biggest = std::max(biggest, d / 16384.0);
      moving = std::max(moving, d);
    }
    still += moving <= 1;
  }
  const double still_share = static_cast<double>(still) / static_cast<double>(f.size() - 1);
  std::printf("head drift: largest step %.4f per tick, still in %.1f %% of frames\n", biggest, 100 * still_share);
  EXPECT_LE(biggest, 0.02);
  EXPECT_LT(still_share, 0.30);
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

// The last frame is a face at rest: eyes open, gaze and head centred.
TEST(Generators, ScriptsEndAtRest) {
  FakeContext ctx;
  ctx.speech = {{0, 330}};
  int off = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Tick end = 330 + static_cast<Tick>(seed * 7);
    const auto f = frames_of(generate(ctx, end, seed), end - 1);
    const Frame& last = f.back();
    int worst = 0;
    for (std::size_t p = 0; p < kParamCount; ++p) worst = std::max(worst, std::abs(static_cast<int>(last.value[p])));
    if (worst > 164) {  // 0.01
      ++off;
      for (std::size_t p = 0; p < kParamCount; ++p)
        if (std::abs(static_cast<int>(last.value[p])) > 164) ADD_FAILURE() << "seed " << seed << " param " << p << " " << last.value[p];
    }
  }
  EXPECT_EQ(off, 0) << "of 60 seeds, last frames not at rest";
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

// Head drift giving way to scripted head movements (a nod every 1.5-4.5 s,
// as narration's auto_signals make): no tick moves the head by more than
// 0.02 at 100 Hz, across the hand-overs.
TEST(Generators, HeadDriftYieldsSmoothly) {
  FakeContext ctx;
  Pcg32 rng(5, 2);
  for (Tick t = 200; t + 100 < 30000; t += 150 + static_cast<Tick>(rng.below(300)))
    ctx.scripted.push_back(testing::movement(Channel::head, t / 100.0, 0.5, 0.25, 0.25, {{Param::head_pitch, -0.06}}));
  auto plan = on(generate(ctx, 30000, 12, false, true), Channel::head);
  const std::size_t drift = plan.size();
  plan.insert(plan.end(), ctx.scripted.begin(), ctx.scripted.end());
  testing::sort_plan(plan);
  const auto f = frames_of(plan, 29999);
  double biggest = 0;
  for (std::size_t k = 1; k < f.size(); ++k)
    for (Param p : {Param::head_pitch, Param::head_yaw, Param::head_roll})
      biggest = std::max(biggest, std::abs(f[k].value[index(p)] - f[k - 1].value[index(p)]) / 16384.0);
  std::printf("head drift among %zu scripted nods: %zu drift movements, largest step %.4f per tick\n", ctx.scripted.size(),
              drift, biggest);
  EXPECT_GT(drift, 20u);
  EXPECT_LE(biggest, 0.02);
}

}  // namespace
}  // namespace mien

namespace mien {
namespace {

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

// Vestibulo-ocular reflex: with the head drifting and nodding (100 scripted
// nods), the eyes counter-rotate so the gaze stays on its target between
// saccades. Measured as the retinal slip: how fast the world gaze moves
// between saccades, against the same without the reflex.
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
  // Over every half second free of saccades (the eyes turning faster than
  // 30°/s in the head): how far the world gaze moved, per second (one Q14
  // step a tick is 0.24°/s of quantisation: hence windows, not ticks).
  const auto slip = [&](const std::vector<Frame>& eyes, double& head_speed) {
    const std::size_t w = 50;
    std::vector<std::size_t> saccades(eyes.size() + 1, 0);  // prefix count of saccade ticks
    for (std::size_t k = 1; k < eyes.size(); ++k) {
      const double ey = (eyes[k].value[index(Param::eye_yaw)] - eyes[k - 1].value[index(Param::eye_yaw)]) * 40.0 / kOne;
      const double ep = (eyes[k].value[index(Param::eye_pitch)] - eyes[k - 1].value[index(Param::eye_pitch)]) * 30.0 / kOne;
      saccades[k + 1] = saccades[k] + (std::hypot(ey, ep) * 100 > 30);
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
    head_speed = moved / static_cast<double>(n);
    return world / static_cast<double>(n);
  };
  double head_speed = 0, head_speed_vor = 0;
  const double without = slip(frames_of(on(generate(ctx, end, 21, false, true), Channel::gaze), end - 1), head_speed);
  ctx.head = h;
  const auto gaze = on(generate(ctx, end, 21, false, true), Channel::gaze);
  const auto e = frames_of(gaze, end - 1);
  const double with = slip(e, head_speed_vor);
  std::printf("retinal slip between saccades: %.3f deg/s without the reflex, %.3f with (the head moving %.3f deg/s); %zu gaze movements\n",
              without, with, head_speed, gaze.size());
  EXPECT_GT(without, 0.5 * head_speed) << "the test's head moves the gaze without the reflex";
  EXPECT_LT(with, 0.25 * without);
  // Every generated movement still fits the engine (five per channel at once, in order).
  for (std::size_t i = 1; i < gaze.size(); ++i) EXPECT_GT(gaze[i].end, gaze[i - 1].end);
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
