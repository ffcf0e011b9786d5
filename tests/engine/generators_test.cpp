// The channel generators together (engine/include/mien/engine/generators.hpp):
// determinism, yielding to scripted movements, the chains' transitions, and
// scripts that end with a face at rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "generators_harness.hpp"

namespace mien {
namespace {

using gentest::FakeContext;
using gentest::frames_of;
using gentest::generate;
using gentest::on;

using gentest::reached_after;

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

}  // namespace
}  // namespace mien
