// The head drift (engine/src/generators/head.cpp): slow, small and
// continuous, yielding smoothly to scripted head movements, carrying nods.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "generators_harness.hpp"

namespace mien {
namespace {

using gentest::FakeContext;
using gentest::frames_of;
using gentest::generate;
using gentest::on;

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

// Idle head motion is continuous and slow: no frame-to-frame step above
// 0.02 of a head parameter at 100 Hz, and still (no head parameter moving
// by more than 1/16384 in a tick) in under 30 % of the frames.
TEST(Generators, HeadDriftIsContinuous) {
  FakeContext ctx;
  const Tick end = 60000;
  const auto head = on(generate(ctx, end, 11, false, true), Channel::head);
  const auto f = frames_of(head, end - 1);
  const auto [biggest, still_share] = gentest::head_motion(f);
  std::printf("head drift: largest step %.4f per tick, still in %.1f %% of frames\n", biggest, 100 * still_share);
  EXPECT_LE(biggest, 0.02);
  EXPECT_LT(still_share, 0.30);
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

// Nods the drift carries (PlanContext::next_nod, as the auto signals' nods
// of a narration: one every 1.5–4.5 s, 0.45–0.65 s long, down 0.05–0.2):
// each shows, the drift goes on beneath it (yaw or roll off rest at its
// lowest point), no head parameter steps by more than 0.02 in a tick at
// 100 Hz, and the head is still in under 30 % of the frames.
TEST(Generators, HeadDriftCarriesNods) {
  const Tick end = 60000;
  FakeContext ctx;
  Pcg32 rng(17, 3);
  for (Tick t = 120; t + 400 < end; t += 150 + static_cast<Tick>(rng.below(300))) {
    const Tick d = 45 + static_cast<Tick>(rng.below(21));
    HeadNod n;
    n.start = t;
    n.lowest = t + d * 325 / 1000;
    n.highest = t + d * 825 / 1000;
    n.end = t + d;
    n.down = static_cast<std::int16_t>(-(819 + static_cast<std::int32_t>(rng.below(2458))));
    n.up = static_cast<std::int16_t>(-n.down * 3 / 10);
    ctx.nods.push_back(n);
  }
  GeneratorConfig cfg;
  cfg.seed = 23;
  cfg.end = end;
  cfg.blinks = false;
  cfg.lookahead = 30;
  auto g = std::make_unique<Generators>();
  g->configure(cfg, ctx);
  std::vector<MovementSpec> head;
  for (MovementSpec m; g->next(m);)
    if (m.channel == Channel::head) head.push_back(m);
  const auto f = frames_of(head, end - 1);
  const auto v = [&](Tick t, Param p) { return f.at(static_cast<std::size_t>(t)).value[index(p)]; };
  std::size_t shown = 0, beneath = 0;
  for (const HeadNod& n : ctx.nods) {
    shown += v(n.start, Param::head_pitch) - v(n.lowest, Param::head_pitch) >= -n.down / 2;
    beneath += std::abs(v(n.lowest, Param::head_yaw)) > 82 || std::abs(v(n.lowest, Param::head_roll)) > 82;  // 0.005
  }
  const auto [biggest, still_share] = gentest::head_motion(f);
  std::printf("head drift carrying %zu nods (%u carried, %zu shown, %zu with the drift off rest beneath): largest step "
              "%.4f per tick, still in %.1f %% of frames; %zu head movements\n",
              ctx.nods.size(), g->nods_carried(), shown, beneath, biggest, 100 * still_share, head.size());
  EXPECT_EQ(g->nods_carried(), ctx.nods.size());
  EXPECT_EQ(shown, ctx.nods.size());
  EXPECT_GE(beneath * 10, ctx.nods.size() * 8);
  EXPECT_LE(biggest, 0.02);
  EXPECT_LT(still_share, 0.30);
  EXPECT_EQ(f.back().value[index(Param::head_pitch)], 0);
}

}  // namespace
}  // namespace mien
