// Golden tests: the fixed-point engine against the float reference of the
// paper's equations (tests/engine/reference), within 1/1000 at every tick and
// parameter, on scenarios like the paper's Figures 4, 5 and 6 and the cases
// paper-notes §3 and §5 spell out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "engine_harness.hpp"
#include "mien/engine/rng.hpp"
#include "paper_reference.hpp"

namespace mien {
namespace {

using testing::movement;
using P = Param;
using C = Channel;

constexpr double kTolerance = 1.0 / 1000;

struct Comparison {
  double max_error = 0;
  Tick at_tick = 0;
  std::size_t at_param = 0;
};

Comparison compare(const EngineConfig& config, const std::vector<MovementSpec>& plan_in) {
  std::vector<MovementSpec> plan = plan_in;
  testing::sort_plan(plan);
  const Tick last = testing::last_tick_of(plan) + 5;
  const auto run = testing::run_engine(config, plan, last);
  EXPECT_EQ(run.result.status, Status::ok);
  EXPECT_EQ(run.frames.size(), static_cast<std::size_t>(last) + 1);
  const auto ref = reference::run(config, plan, last);
  Comparison c;
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    EXPECT_EQ(run.frames[k].tick, static_cast<Tick>(k));
    for (std::size_t p = 0; p < kParamCount; ++p) {
      const double e = std::fabs(run.frames[k].value[p] / 16384.0 - ref.value[k][p]);
      if (e > c.max_error) c = {e, static_cast<Tick>(k), p};
    }
  }
  return c;
}

#define EXPECT_MATCHES_REFERENCE(config, plan)                                                              \
  do {                                                                                                      \
    const Comparison cmp = compare(config, plan);                                                           \
    EXPECT_LE(cmp.max_error, kTolerance) << "worst at tick " << cmp.at_tick << ", " << kParamInfo[cmp.at_param].name; \
  } while (0)

// The paper's rule, asked for explicitly: the reference is the paper's model.
EngineConfig paper_at_rate(std::uint16_t hz) {
  EngineConfig c = EngineConfig::at_rate(hz);
  c.resolution = Resolution::paper;
  return c;
}
const EngineConfig kConfig = paper_at_rate(100);

TEST(Golden, Figure4SingleMovement) {
  // 7 s movement, 2 s onset, 3 s offset.
  const std::vector<MovementSpec> plan = {movement(C::emotion, 1, 7, 2, 3, {{P::zygomatic_major_l, 0.9}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
  const auto run = testing::run_engine(kConfig, plan);
  // φ+ at half the onset: 0.9 · (√2 − 1); apex 0.9; φ− at half the offset.
  EXPECT_NEAR(run.frames[200].value[0] / 16384.0, 0.9 * (std::sqrt(2.0) - 1), 1e-4);
  EXPECT_NEAR(run.frames[400].value[0] / 16384.0, 0.9, 1e-4);
  EXPECT_NEAR(run.frames[650].value[0] / 16384.0, 0.9 * (std::sqrt(2.0) - 1), 1e-4);
  EXPECT_EQ(run.frames[800].value[0], 0);
}

TEST(Golden, Figure5FallToLowerTarget) {
  // The second movement asks for less while the first is at its apex.
  const std::vector<MovementSpec> plan = {movement(C::emotion, 1, 5, 1, 2, {{P::masseter, 0.8}}),
                                          movement(C::emotion, 3, 7, 1.5, 2, {{P::masseter, 0.5}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
  const auto run = testing::run_engine(kConfig, plan);
  // ξ = Dr1·log2(1 + 0.3) = 0.757 s after 3 s: at 0.5 from then on.
  EXPECT_GT(run.frames[370].value[index(P::masseter)] / 16384.0, 0.5 + 1e-3);
  EXPECT_NEAR(run.frames[380].value[index(P::masseter)] / 16384.0, 0.5, 1e-3);
}

TEST(Golden, RiseToHigherTarget) {
  const std::vector<MovementSpec> plan = {movement(C::emotion, 0, 4, 1, 1, {{P::masseter, 0.3}}),
                                          movement(C::emotion, 2, 5, 1, 1, {{P::masseter, 0.9}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
}

TEST(Golden, RiseDuringOnsetOfFirst) {
  // The second starts while the first is still rising.
  const std::vector<MovementSpec> plan = {movement(C::emotion, 0, 4, 2, 1, {{P::masseter, 1.0}}),
                                          movement(C::emotion, 1, 4, 1, 1, {{P::masseter, 0.9}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
}

TEST(Golden, ChainOfThree) {
  const std::vector<MovementSpec> plan = {
      movement(C::conversational, 0, 3, 0.5, 1, {{P::frontalis_medialis_l, 0.6}, {P::masseter, 0.2}}),
      movement(C::conversational, 2, 3, 0.8, 1.2, {{P::frontalis_medialis_l, 0.2}, {P::masseter, 0.7}}),
      movement(C::conversational, 3.5, 3, 0.4, 1, {{P::frontalis_medialis_l, 0.9}, {P::frontalis_lateralis_r, 0.5}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
}

TEST(Golden, ChainWhoseThirdStartsDuringTheSecondsTransition) {
  const std::vector<MovementSpec> plan = {movement(C::emotion, 0, 3, 0.5, 2, {{P::mentalis_r, 1.0}}),
                                          movement(C::emotion, 1.5, 2, 0.5, 0.5, {{P::mentalis_r, 0.1}}),
                                          movement(C::emotion, 1.8, 3, 0.6, 1, {{P::mentalis_r, 0.6}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
}

TEST(Golden, IncompleteFallReleasesFromWhereItIs) {
  // Dr1 = 4 s is long; movement 2 is short, so at Te2 − Dr2 the fall toward
  // 0.1 has not arrived and the release starts from the value reached.
  const std::vector<MovementSpec> plan = {movement(C::emotion, 0, 6, 0.5, 4, {{P::masseter, 1.0}}),
                                          movement(C::emotion, 1, 5.5, 0.2, 0.3, {{P::masseter, 0.1}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
  const auto run = testing::run_engine(kConfig, plan);
  EXPECT_GT(run.frames[150].value[index(P::masseter)] / 16384.0, 0.5);
}

TEST(Golden, StepOnsetsAndOffsets) {
  const std::vector<MovementSpec> plan = {movement(C::emotion, 0.5, 1, 0, 0, {{P::masseter, 0.7}}),
                                          movement(C::emotion, 1, 1, 0, 0.5, {{P::masseter, 0.2}}),
                                          movement(C::emotion, 1.5, 1, 0, 0, {{P::masseter, 0.9}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
}

TEST(Golden, Figure6PriorityOverride) {
  // Speech's funneler (higher priority) inhibits the emotion channel's smile;
  // the smile is released Dmin− before the conflict and comes back over Dmin+.
  const std::vector<MovementSpec> plan = {
      movement(C::emotion, 0, 12, 1, 1, {{P::zygomatic_major_l, 0.8}, {P::zygomatic_major_r, 0.8}}),
      movement(C::speech, 3, 3, 1, 1, {{P::orbicularis_oris_funneler, 1.0}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
  const auto run = testing::run_engine(kConfig, plan);
  const auto zl = index(P::zygomatic_major_l);
  // Activated from 3 s + a tick: the smile is 0 there, already falling 0.3 s before.
  EXPECT_EQ(run.frames[305].value[zl], 0);
  EXPECT_LT(run.frames[295].value[zl] / 16384.0, 0.4);
  EXPECT_NEAR(run.frames[260].value[zl] / 16384.0, 0.8, 1e-3);
  EXPECT_NEAR(run.frames[700].value[zl] / 16384.0, 0.8, 1e-3);
}

TEST(Golden, EmotionAboveSpeechWhenConfigured) {
  // "too happy to utter the speech naturally": the smile wins.
  EngineConfig config = kConfig;
  config.priority = {C::emotion, C::speech, C::manipulator, C::conversational, C::gaze, C::head};
  const std::vector<MovementSpec> plan = {
      movement(C::emotion, 0, 12, 1, 1, {{P::zygomatic_major_l, 0.8}}),
      movement(C::speech, 3, 3, 1, 1, {{P::orbicularis_oris_funneler, 1.0}})};
  EXPECT_MATCHES_REFERENCE(config, plan);
  const auto run = testing::run_engine(config, plan);
  EXPECT_EQ(run.frames[450].value[index(P::orbicularis_oris_funneler)], 0);
  EXPECT_NEAR(run.frames[450].value[index(P::zygomatic_major_l)] / 16384.0, 0.8, 1e-3);
}

TEST(Golden, LeftRightConflictsHoldOnTheSameSide) {
  // Conversational triangularis_l blocks the emotion channel's left
  // zygomatic major only; the central pressor blocks both sides.
  EngineConfig config = kConfig;
  config.priority = {C::conversational, C::speech, C::manipulator, C::emotion, C::gaze, C::head};
  const std::vector<MovementSpec> plan = {
      movement(C::emotion, 0, 10, 0.5, 0.5, {{P::zygomatic_major_l, 0.7}, {P::zygomatic_major_r, 0.7}}),
      movement(C::conversational, 2, 2, 0.3, 0.3, {{P::triangularis_l, 0.6}}),
      movement(C::speech, 6, 1.5, 0.3, 0.3, {{P::orbicularis_oris_pressor, 0.9}})};
  EXPECT_MATCHES_REFERENCE(config, plan);
  const auto run = testing::run_engine(config, plan);
  EXPECT_EQ(run.frames[300].value[index(P::zygomatic_major_l)], 0);
  EXPECT_NEAR(run.frames[300].value[index(P::zygomatic_major_r)] / 16384.0, 0.7, 1e-3);
  EXPECT_EQ(run.frames[700].value[index(P::zygomatic_major_l)], 0);
  EXPECT_EQ(run.frames[700].value[index(P::zygomatic_major_r)], 0);
}

// Signed parameters: the largest positive plus the most negative channel
// value (continuous where channels disagree in sign; the soak's first
// finding, docs/reliability.md "Soak").
TEST(Golden, SignedParametersAddTheirPositiveAndNegativeSides) {
  const std::vector<MovementSpec> plan = {
      movement(C::head, 0, 6, 1, 1, {{P::head_yaw, -0.8}, {P::head_pitch, 0.2}}),
      movement(C::head, 3, 4, 1, 1, {{P::head_yaw, 0.9}, {P::head_pitch, -0.3}}),  // a rise of 1.7
      movement(C::gaze, 0, 8, 0.5, 0.5, {{P::eye_yaw, 0.4}, {P::head_yaw, 0.3}}),
      movement(C::conversational, 1, 2, 0.2, 0.2, {{P::head_pitch, -0.25}})};
  EXPECT_MATCHES_REFERENCE(kConfig, plan);
  const auto run = testing::run_engine(kConfig, plan);
  EXPECT_NEAR(run.frames[200].value[index(P::head_yaw)] / 16384.0, -0.8 + 0.3, 1e-3);  // head −0.8, gaze +0.3
  EXPECT_NEAR(run.frames[200].value[index(P::eye_yaw)] / 16384.0, 0.4, 1e-3);        // one channel: its value
}

TEST(Golden, PerParameterDminOverridesAndZeroDmin) {
  EngineConfig config = kConfig;
  config.dmin_offset[index(P::zygomatic_major_l)] = 50;
  config.dmin_onset[index(P::zygomatic_major_l)] = 0;
  config.dmin_offset[index(P::zygomatic_major_r)] = 0;
  const std::vector<MovementSpec> plan = {
      movement(C::emotion, 0, 10, 1, 1, {{P::zygomatic_major_l, 0.8}, {P::zygomatic_major_r, 0.8}}),
      movement(C::speech, 3, 2, 0.5, 0.5, {{P::orbicularis_oris_funneler, 0.7}})};
  EXPECT_MATCHES_REFERENCE(config, plan);
}

TEST(Golden, TickRates) {
  for (const int hz : {25, 60, 200}) {
    EngineConfig config = paper_at_rate(static_cast<std::uint16_t>(hz));
    const std::vector<MovementSpec> plan = {
        movement(C::emotion, 0, 4, 1, 1, {{P::zygomatic_minor_l, 0.8}}, hz),
        movement(C::emotion, 2, 3, 0.5, 1, {{P::zygomatic_minor_l, 0.4}}, hz),
        movement(C::speech, 2.5, 1, 0.2, 0.2, {{P::orbicularis_oris_funneler, 0.9}}, hz)};
    SCOPED_TRACE(hz);
    EXPECT_MATCHES_REFERENCE(config, plan);
  }
}

// Random dense plans over all channels and parameters, sequential per channel.
}  // namespace
std::vector<MovementSpec> random_plan(std::uint64_t seed, int per_channel) {
  Pcg32 rng(seed);
  std::vector<MovementSpec> plan;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    Tick start = static_cast<Tick>(rng.below(50));
    Tick prev_end = 0;
    for (int i = 0; i < per_channel; ++i) {
      MovementSpec m;
      m.channel = static_cast<Channel>(c);
      m.start = start;
      Tick len = 20 + static_cast<Tick>(rng.below(300));
      if (m.start + len <= prev_end) len = prev_end - m.start + 1 + static_cast<Tick>(rng.below(50));
      m.end = m.start + len;
      m.onset = static_cast<Tick>(rng.below(static_cast<std::uint32_t>(len / 2 + 1)));
      m.offset = static_cast<Tick>(rng.below(static_cast<std::uint32_t>(len - m.onset + 1)));
      for (std::size_t p = 0; p < kParamCount; ++p) {
        if (rng.below(6) != 0) continue;  // about 7 parameters a movement
        const auto v = static_cast<std::int32_t>(rng.below(kOne + 1));
        m.target[p] = static_cast<q14_storage>(is_signed(p) && rng.below(2) ? -v : v);
      }
      plan.push_back(m);
      prev_end = m.end;
      start += 1 + static_cast<Tick>(rng.below(static_cast<std::uint32_t>(len)));  // often overlapping
    }
  }
  return plan;
}

namespace {
// N of MIEN_TEST_SAMPLE=N (the sanitizer preset's normal run sets it,
// tests/CMakeLists.txt): about one plan in N; unset or 1, all of them (the
// long runs, scripts/long-tests).
std::uint64_t sample_every() {
  const char* n = std::getenv("MIEN_TEST_SAMPLE");
  const long v = n != nullptr ? std::strtol(n, nullptr, 10) : 1;
  return v > 1 ? static_cast<std::uint64_t>(v) : 1;
}

TEST(Golden, RandomDensePlans) {
  // Plans whose output changes when ε moves by ±2e-4 are left out: there a
  // curve meets ε within fixed-point error at some tick, and the two models
  // may put the activation step on different ticks (paper_reference.hpp).
  // A sampled run takes the seeds a fixed hash picks (the same every run),
  // and compares 20/N plans.
  const std::uint64_t every = sample_every();
  const int wanted = every == 1 ? 20 : static_cast<int>(std::max<std::uint64_t>(1, 20 / every));
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 200 && compared < wanted; ++seed) {
    if (every > 1 && ((seed * 0x9E3779B97F4A7C15ull) >> 40) % every != 0) continue;
    std::vector<MovementSpec> plan = random_plan(seed, 4);
    testing::sort_plan(plan);
    const Tick last = testing::last_tick_of(plan);
    const auto lo = reference::run(kConfig, plan, last, -2e-4);
    const auto hi = reference::run(kConfig, plan, last, +2e-4);
    bool ambiguous = false;
    for (std::size_t k = 0; k < lo.value.size() && !ambiguous; ++k)
      for (std::size_t p = 0; p < kParamCount; ++p) ambiguous |= std::fabs(lo.value[k][p] - hi.value[k][p]) > kTolerance / 2;
    if (ambiguous) continue;
    SCOPED_TRACE(seed);
    EXPECT_MATCHES_REFERENCE(kConfig, plan);
    ++compared;
  }
  EXPECT_EQ(compared, wanted);
}

}  // namespace
}  // namespace mien
