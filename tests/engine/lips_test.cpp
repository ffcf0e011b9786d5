// The lip channel's fixed-point dominance blend against its float reference,
// and its streaming contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "engine_harness.hpp"
#include "lips_reference.hpp"
#include "mien/engine/rng.hpp"

namespace mien {
namespace {

// The graded rule's level for a conflicting activation a (full at 1):
// max(1 − a², min(0.55, 3.5 · (1 − a))).
double graded_level(double a) { return std::max(1 - a * a, std::min(0.55, 3.5 * (1 - a))); }

TEST(LipMath, Log2AndWideExp2) {
  double worst = 0;
  for (std::uint32_t x = 1; x < 4000000; x = x * 5 / 4 + 1)
    worst = std::max(worst, std::fabs(log2_q16(x) / 65536.0 - std::log2(static_cast<double>(x))));
  EXPECT_LE(worst, 3e-5);
  for (std::int32_t u = -16 << 16; u <= 14 << 16; u += 4099) {
    const double want = std::exp2(u / 65536.0);
    EXPECT_NEAR(exp2_q16(u) / 65536.0, want, want * 2e-6 + 1.0 / 65536) << u;
  }
}

std::vector<LipSegment> random_utterances(std::uint64_t seed, int hz) {
  Pcg32 rng(seed);
  std::vector<LipSegment> out;
  std::int32_t t = 10 * 256;
  for (std::uint16_t u = 0; u < 3; ++u) {
    const int n = 8 + static_cast<int>(rng.below(20));
    for (int i = 0; i < n; ++i) {
      LipSegment s;
      s.start = t;
      // 30–250 ms, with sub-tick boundaries
      s.end = t + static_cast<std::int32_t>((30 + rng.below(220)) * static_cast<std::uint32_t>(hz) * 256 / 1000) + static_cast<std::int32_t>(rng.below(256));
      s.viseme = i == 0 || i == n - 1 ? Viseme::sil : static_cast<Viseme>(rng.below(kVisemeCount));
      s.reduced = rng.below(5) == 0;
      s.utterance = u;
      out.push_back(s);
      t = s.end;
    }
    t += static_cast<std::int32_t>(rng.below(80)) * 256;  // sometimes a gap, sometimes adjacent
  }
  return out;
}

VisemeTable with_exponents() {
  // c = 1.5 and 2 and apex intervals: the general τ^c path.
  VisemeTable t = kDefaultVisemes;
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    t.viseme[v].exponent = v % 2 ? 32 : 24;
    t.viseme[v].apex_ms = static_cast<std::uint8_t>(v * 3);
    for (auto& d : t.viseme[v].param) {
      d.rate_before = static_cast<std::uint16_t>(d.rate_before * 4);  // θ per s^c: keep the reach near
      d.rate_after = static_cast<std::uint16_t>(d.rate_after * 4);
    }
  }
  return t;
}

TEST(LipChannel, MatchesTheFloatReference) {
  static const VisemeTable tables[] = {kDefaultVisemes, with_exponents()};
  for (const VisemeTable& table : tables)
  for (const int hz : {50, 100, 200}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const auto segs = random_utterances(seed, hz);
      static LipSegment storage[256];
      LipChannel lips;
      ASSERT_EQ(lips.configure(table, static_cast<std::uint16_t>(hz), storage, 256), Status::ok);
      for (const auto& s : segs) ASSERT_EQ(lips.add(s), Status::ok);
      double worst = 0;
      int inside = 0;
      const Tick last = segs.back().end / 256 + 2;
      for (Tick t = 0; t <= last; ++t) {
        std::array<q14_storage, kParamCount> got{};
        std::array<double, kLipParamCount> want{};
        LipValues values;
        const bool a = lips.evaluate(t, values);
        LipChannel::apply(values, got.data());
        const bool b = reference::lips(table, segs, hz, t, want);
        ASSERT_EQ(a, b) << "tick " << t;
        if (!a) {
          for (const auto v : got) ASSERT_EQ(v, 0);
          continue;
        }
        ++inside;
        for (std::size_t g = 0; g < kLipParamCount; ++g)
          for (std::uint64_t m = kLipParamMask[g]; m != 0; m &= m - 1)
            worst = std::max(worst, std::fabs(got[static_cast<std::size_t>(__builtin_ctzll(m))] / 16384.0 - want[g]));
      }
      EXPECT_GT(inside, 50);
      EXPECT_LE(worst, 1.0 / 1000) << "hz " << hz << " seed " << seed;
    }
  }
}

// evaluate() starts its search from the previous call's segment: the
// blend at a tick must not depend on which tick came before (in order,
// backwards, in jumps).
TEST(LipChannel, TheBlendDoesNotDependOnTheTickBefore) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto segs = random_utterances(seed, 100);
    static LipSegment in_order_storage[256];
    static LipSegment jumping_storage[256];
    LipChannel in_order, jumping;
    ASSERT_EQ(in_order.configure(kDefaultVisemes, 100, in_order_storage, 256), Status::ok);
    ASSERT_EQ(jumping.configure(kDefaultVisemes, 100, jumping_storage, 256), Status::ok);
    for (const auto& s : segs) {
      ASSERT_EQ(in_order.add(s), Status::ok);
      ASSERT_EQ(jumping.add(s), Status::ok);
    }
    const Tick ticks = segs.back().end / 256 + 2;
    std::vector<LipValues> want(static_cast<std::size_t>(ticks));
    std::vector<std::uint8_t> want_needed(static_cast<std::size_t>(ticks));
    for (Tick t = 0; t < ticks; ++t)
      in_order.evaluate(t, want[static_cast<std::size_t>(t)], &want_needed[static_cast<std::size_t>(t)]);
    int speaking = 0;
    for (Tick k = 0; k < ticks; ++k) {
      const Tick t = (k * 37) % ticks;  // jumps forward by 37 ticks and back across the whole utterance
      LipValues got;
      std::uint8_t needed = 0;
      speaking += jumping.evaluate(t, got, &needed) ? 1 : 0;
      ASSERT_EQ(got, want[static_cast<std::size_t>(t)]) << "seed " << seed << " tick " << t;
      ASSERT_EQ(needed, want_needed[static_cast<std::size_t>(t)]) << "seed " << seed << " tick " << t;
    }
    EXPECT_GT(speaking, 50);
  }
}

TEST(LipChannel, LipRadiusIsAConfiguredChannelsRadius) {
  static LipSegment storage[4];
  for (const VisemeTable& table : {kDefaultVisemes, with_exponents()})
    for (const std::uint16_t hz : {std::uint16_t{25}, std::uint16_t{50}, std::uint16_t{100}, std::uint16_t{240}}) {
      LipChannel lips;
      ASSERT_EQ(lips.configure(table, hz, storage, 4), Status::ok);
      const Result<std::int32_t> r = lip_radius(table, hz);
      ASSERT_TRUE(r.ok()) << hz;
      EXPECT_EQ(*r, lips.radius()) << hz;
      EXPECT_GT(*r, 0) << hz;
    }
  VisemeTable broken = kDefaultVisemes;
  broken.rest_rate = 0;
  const Result<std::int32_t> bad = lip_radius(broken, 100);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), Status::invalid_config);
  const Result<std::int32_t> no_rate = lip_radius(kDefaultVisemes, 0);
  ASSERT_FALSE(no_rate.ok());
  EXPECT_EQ(no_rate.error(), Status::invalid_config);
}

TEST(LipChannel, RejectsOverlapAndOverflow) {
  static LipSegment storage[4];
  LipChannel lips;
  ASSERT_EQ(lips.configure(kDefaultVisemes, 100, storage, 4), Status::ok);
  EXPECT_EQ(lips.add({0, 0, Viseme::sil, false, 0}), Status::invalid_movement);
  EXPECT_EQ(lips.add({0, 2560, Viseme::sil, false, 0}), Status::ok);
  EXPECT_EQ(lips.add({2000, 3000, Viseme::PP, false, 0}), Status::out_of_order);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(lips.add({2560 + i * 256, 2816 + i * 256, Viseme::aa, false, 0}), Status::ok);
  EXPECT_EQ(lips.add({5000, 6000, Viseme::aa, false, 0}), Status::capacity_exceeded);
}

// Graded: a fully activated higher muscle still blocks fully
// (a blink closes the lids of a surprised face), and the ceiling falls no
// faster than 1/Dmin− a tick.
TEST(GradedResolution, AFullyActivatedMuscleStillBlocksFully) {
  std::vector<MovementSpec> plan = {
      testing::movement(Channel::emotion, 0, 4, 0.3, 0.3, {{Param::levator_palpebrae_superioris_l, 1.0}}),
      testing::movement(Channel::manipulator, 1.5, 0.3, 0.1, 0.1, {{Param::orbicularis_oculi_palpebralis_l, 1.0}})};
  testing::sort_plan(plan);
  EngineConfig config = EngineConfig::at_rate(100);
  config.resolution = Resolution::graded;
  const auto run = testing::run_engine(config, plan);
  const auto lid = [&](std::size_t k) { return run.frames.at(k).value[index(Param::levator_palpebrae_superioris_l)]; };
  EXPECT_EQ(lid(165), 0);  // the blink's apex
  EXPECT_EQ(lid(100), kOne);
  EXPECT_EQ(lid(300), kOne);
  const Tick dmin = config.dmin_offset[index(Param::levator_palpebrae_superioris_l)];
  for (std::size_t k = 100; k < 300; ++k) EXPECT_LE(lid(k) - lid(k + 1), (kOne + dmin - 1) / dmin + 64) << k;
}

// Graded: the ceiling is shared by every channel blocked on a parameter, and
// a channel's own activation lowers it for the channels under it; a cap of
// that channel, begun later by a higher channel's block, falls from the
// channel's value at Ψ's rate (1/Dmin− a tick), not to that ceiling at once.
// Parameter p of the plan's only channel showing it must never step more.
void expect_no_jump(const std::vector<MovementSpec>& plan, Param p, std::size_t from, std::size_t to) {
  EngineConfig config = EngineConfig::at_rate(100);
  config.resolution = Resolution::graded;
  const auto run = testing::run_engine(config, plan);
  ASSERT_GT(run.frames.size(), to);
  const Tick dmin = config.dmin_offset[index(p)];
  const int bound = (kOne + dmin - 1) / dmin + 64;
  int lowest = kOne;
  for (std::size_t k = from; k < to; ++k) {
    const int v = run.frames[k].value[index(p)];
    lowest = std::min(lowest, v);
    EXPECT_LE(std::abs(run.frames[k + 1].value[index(p)] - v), bound) << "param " << index(p) << " at tick " << k;
  }
  EXPECT_LT(lowest, kOne * 9 / 10) << "param " << index(p) << " still yields to the higher block";
}

// Soak seed 4: an emotion's smile under its own triangularis (which lowers
// the smile's ceiling to 0.28 for the gaze and head channels), then a
// rounded vowel on the speech channel: the smile stepped 1 -> 0.28.
TEST(GradedResolution, ACapBegunUnderTheChannelsOwnLevelFallsAtPsisRate) {
  expect_no_jump({testing::movement(Channel::emotion, 0, 6, 1.0, 1.0,
                                    {{Param::triangularis_l, 0.92}, {Param::zygomatic_minor_l, 1.0}}),
                  testing::movement(Channel::speech, 3.0, 0.6, 0.2, 0.2, {{Param::orbicularis_oris_funneler, 0.8}})},
                 Param::zygomatic_minor_l, 150, 450);
}

// Soak seed 5: the jaw always yields fully, so a channel's own pressor sets
// the jaw's ceiling to 0 for the channels under it; a higher channel's
// pressor then capped that channel's open jaw: 0.30 -> 0 in one tick.
TEST(GradedResolution, AJawCapBegunUnderTheChannelsOwnPressorFallsAtPsisRate) {
  expect_no_jump({testing::movement(Channel::conversational, 0, 6, 1.0, 1.0,
                                    {{Param::orbicularis_oris_pressor, 0.6}, {Param::masseter, 0.8}}),
                  testing::movement(Channel::speech, 3.0, 0.6, 0.2, 0.2, {{Param::orbicularis_oris_pressor, 0.8}})},
                 Param::masseter, 150, 450);
}

TEST(LipChannel, InTheEngineSpeechTakesTheMaxWithMovementsAndBlocksTheSmile) {
  // "ou" rounds the lips; the funneler blocks an emotion channel's smile.
  std::vector<LipSegment> segs = {{0, 100 * 256, Viseme::sil, false, 0},
                                  {100 * 256, 130 * 256, Viseme::ou, false, 0},
                                  {130 * 256, 200 * 256, Viseme::sil, false, 0}};
  std::vector<MovementSpec> plan = {testing::movement(Channel::emotion, 0, 4, 0.5, 0.5, {{Param::zygomatic_major_l, 0.8}}),
                                    testing::movement(Channel::speech, 0.2, 0.5, 0.1, 0.1, {{Param::masseter, 0.9}})};
  testing::sort_plan(plan);
  for (const Resolution resolution : {Resolution::paper, Resolution::graded}) {
    auto engine = std::make_unique<Engine<>>();
    EngineConfig config = EngineConfig::at_rate(100);
    config.resolution = resolution;
    ASSERT_EQ(engine->configure(config), Status::ok);
    testing::CollectSink sink;
    const auto r = testing::run_arrays(*engine, plan, segs, 400, sink);
    ASSERT_EQ(r.status, Status::ok);
    const auto& f = sink.frames;
    const double funneler = f[115].value[index(Param::orbicularis_oris_funneler)] / 16384.0;
    EXPECT_GT(funneler, 0.5);
    if (resolution == Resolution::paper) EXPECT_EQ(f[115].value[index(Param::zygomatic_major_l)], 0);  // blocked
    else EXPECT_LE(f[115].value[index(Param::zygomatic_major_l)] / 16384.0, graded_level(funneler) + 0.01);  // as far as needed
    EXPECT_NEAR(f[300].value[index(Param::zygomatic_major_l)] / 16384.0, 0.8, 1e-3);  // after the utterance
    EXPECT_NEAR(f[45].value[index(Param::masseter)] / 16384.0, 0.9, 1e-3);           // the movement wins the max
    EXPECT_EQ(f[250].value[index(Param::orbicularis_oris_funneler)], 0);             // outside the utterance
  }
}

TEST(LipChannel, ThePapersCasesUseTheFunneler) {
  // "@U" (Hello) is oh then ou, "v" (very) is FF: both round with the funneler.
  const auto funneler = static_cast<std::size_t>(LipParam::funneler);
  EXPECT_GE(kDefaultVisemes.viseme[static_cast<std::size_t>(Viseme::oh)].param[funneler].target, kOne * 3 / 10);
  EXPECT_GE(kDefaultVisemes.viseme[static_cast<std::size_t>(Viseme::ou)].param[funneler].target, kOne * 7 / 10);
  EXPECT_GE(kDefaultVisemes.viseme[static_cast<std::size_t>(Viseme::FF)].param[funneler].target, kOne * 3 / 10);
  for (const auto& d : kDefaultVisemes.viseme[static_cast<std::size_t>(Viseme::sil)].param) EXPECT_EQ(d.target, 0);
}

TEST(LipChannel, MinutesOfSpeechPlayInFixedMemory) {
  // Ten minutes at 100 Hz: utterances of ~40 phonemes with pauses between,
  // over 5000 segments, through the 32 the engine holds.
  Pcg32 rng(11);
  std::vector<LipSegment> segs;
  std::int32_t t = 0;
  for (std::uint16_t u = 0; t < 600 * 100 * 256; ++u) {
    for (int i = 0; i < 40; ++i) {
      LipSegment s{t, t + static_cast<std::int32_t>(5 * 256 + rng.below(10 * 256)),
                   i == 0 || i == 39 ? Viseme::sil : static_cast<Viseme>(rng.below(kVisemeCount)), false, u};
      segs.push_back(s);
      t = s.end;
    }
    t += static_cast<std::int32_t>(rng.below(100)) * 256;
  }
  ASSERT_GT(segs.size(), 5000u);
  auto engine = std::make_unique<Engine<>>();
  ASSERT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  std::size_t next = 0, held_max = 0;
  Tick emitted = 0;
  long rounded = 0;
  Frame f;
  const Tick last = segs.back().end / 256 + 1;
  while (engine->next_emit_tick() <= last) {
    while (next < segs.size() && segs[next].start <= engine->lip_horizon()) ASSERT_EQ(engine->add_segment(segs[next++]), Status::ok);
    ASSERT_EQ(engine->step(), Status::ok);
    held_max = std::max(held_max, engine->segments_held());
    while (!engine->frames().empty()) {
      ASSERT_TRUE(engine->frames().pop(f));
      ASSERT_EQ(f.tick, emitted++);
      rounded += f.value[index(Param::orbicularis_oris_funneler)] > kOne / 2;
    }
  }
  EXPECT_EQ(next, segs.size());
  EXPECT_LE(held_max, kDefaultSegmentCapacity);
  EXPECT_GT(rounded, 1000);  // the lips did move all along
}

TEST(LipChannel, SpeechAtTheLipClockLimitIsNotCutShort) {
  // The last ticks the lip clock can hold: end + radius no longer fits
  // int32 there (it overflowed and retired the vowel while it played).
  constexpr std::int32_t L = kMaxLipTick;
  const std::vector<LipSegment> segs = {{(L - 60) * 256, (L - 50) * 256, Viseme::sil, false, 0},
                                        {(L - 50) * 256, (L - 10) * 256, Viseme::aa, false, 0},
                                        {(L - 10) * 256, L * 256, Viseme::sil, false, 0}};
  static LipSegment storage[8];
  LipChannel lips;
  ASSERT_EQ(lips.configure(kDefaultVisemes, 100, storage, 8), Status::ok);
  for (const auto& s : segs) ASSERT_EQ(lips.add(s), Status::ok);
  for (Tick t = L - 70; t <= L; ++t) {
    lips.retire(t);
    ASSERT_GE(lips.held(), 2u) << "the vowel retired at tick " << t << " while it still shapes the lips";
    LipValues got;
    std::array<double, kLipParamCount> want{};
    const bool a = lips.evaluate(t, got);
    ASSERT_EQ(a, reference::lips(kDefaultVisemes, segs, 100, t, want)) << t;
    for (std::size_t g = 0; g < kLipParamCount; ++g) EXPECT_NEAR(got[g] / 16384.0, want[g], 1e-3) << t;
  }
  LipValues mid;
  ASSERT_TRUE(lips.evaluate(L - 30, mid));
  EXPECT_GT(mid[static_cast<std::size_t>(LipParam::masseter)], kOne / 2) << "the vowel opens the jaw at the limit";
}

TEST(LipChannel, LateSegmentsAreRejected) {
  auto engine = std::make_unique<Engine<>>();
  ASSERT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  Frame f;
  // 40 ticks evaluated, 10 emitted: a segment from tick 5 is late (speech
  // from rest may start behind the head only after the next emitted tick,
  // tests/engine/late_speech_test.cpp).
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(engine->step(), Status::ok);
    while (!engine->frames().empty()) ASSERT_TRUE(engine->frames().pop(f));
  }
  EXPECT_EQ(engine->add_segment({5 * 256, 20 * 256, Viseme::sil, false, 0}), Status::late_movement);
  const auto horizon = static_cast<std::int32_t>(engine->lip_horizon());
  EXPECT_EQ(engine->add_segment({horizon, horizon + 256, Viseme::sil, false, 0}), Status::ok);
}

// Speech from rest (EngineCore::segment_admissible): an utterance whose
// first segment starts `lead` ticks after the head, the face at rest
// before it, added when the head is `head_short` ticks short of `at`.
// Returns the frames from the tick 40 before `at` on.
std::vector<Frame> speech_from_rest(Viseme first, Tick lead, Tick head_short, Status* added = nullptr) {
  auto engine = std::make_unique<Engine<>>();
  EXPECT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  constexpr Tick kAt = 200;
  std::vector<Frame> out;
  Frame f;
  const auto drain = [&] {
    while (!engine->frames().empty()) {
      EXPECT_TRUE(engine->frames().pop(f));
      if (f.tick >= kAt - 40) out.push_back(f);
    }
  };
  while (engine->next_head_tick() < kAt - head_short) {
    EXPECT_EQ(engine->step(), Status::ok);
    drain();
  }
  const std::int32_t s0 = (kAt + lead) * 256;
  const std::vector<LipSegment> utterance = {{s0, s0 + 9 * 256 + 77, first, false, 1},
                                             {s0 + 9 * 256 + 77, s0 + 21 * 256, Viseme::aa, false, 1},
                                             {s0 + 21 * 256, s0 + 30 * 256, Viseme::PP, false, 1},
                                             {s0 + 30 * 256, s0 + 60 * 256, Viseme::sil, false, 1}};
  Status status = Status::ok;
  for (const LipSegment& s : utterance)
    if (const Status st = engine->add_segment(s); !ok(st) && ok(status)) status = st;
  if (added != nullptr) *added = status;
  while (engine->next_emit_tick() < kAt + 120) {
    EXPECT_EQ(engine->step(), Status::ok);
    drain();
  }
  return out;
}

// The largest step a tick of any lip parameter's muscles, Q14.
int largest_lip_step(const std::vector<Frame>& frames) {
  int worst = 0;
  for (std::size_t i = 1; i < frames.size(); ++i)
    for (std::size_t g = 0; g < kLipParamCount; ++g)
      for (std::size_t p = 0; p < kParamCount; ++p)
        if (((kLipParamMask[g] >> p) & 1u) != 0)
          worst = std::max(worst, std::abs(frames[i].value[p] - frames[i - 1].value[p]));
  return worst;
}

TEST(LipChannel, SpeechFromRestStartsAtTheHeadAndRampsIn) {
  // The face at rest: the first segment may start at the head, well inside
  // the lip window of the ticks evaluated (41 ticks at 100 Hz), and sounds
  // there; its anticipation before that start is left out (those ticks keep
  // the rest), and the lips ramp in without a step over 0.2 a tick.
  int worst = 0;
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    const Viseme first = static_cast<Viseme>(v);
    if (first == Viseme::sil) continue;
    Status added = Status::invalid_config;
    const std::vector<Frame> frames = speech_from_rest(first, 0, 0, &added);
    ASSERT_EQ(added, Status::ok) << "viseme " << v;
    const int step = largest_lip_step(frames);
    worst = std::max(worst, step);
    EXPECT_LE(step, testing::q(0.2)) << "viseme " << v;
    // Rest before the head, the lips moving within 2 ticks of it.
    Tick moving = -1;
    for (const Frame& f : frames) {
      int lips = 0;
      for (std::size_t p = 0; p < kParamCount; ++p)
        if (((kLipParamMask[0] | kLipParamMask[1] | kLipParamMask[2] | kLipParamMask[3] | kLipParamMask[4]) >> p) & 1u)
          lips = std::max<int>(lips, f.value[p]);
      if (f.tick < 200) {
        EXPECT_EQ(lips, 0) << "tick " << f.tick;
      }
      if (moving < 0 && lips > 164) moving = f.tick;
    }
    EXPECT_GE(moving, 200);
    EXPECT_LE(moving, 202) << "viseme " << v;
  }
  std::printf("largest lip step from rest: %.3f a tick\n", worst / 16384.0);
}

TEST(LipChannel, SpeechFromRestDoesNotDependOnWhereTheHeadWas) {
  // Added with the head at the segment's start, or 1, 5 or 30 ticks short
  // of it: the same frames (the ticks before the start keep the rest).
  const std::vector<Frame> at_head = speech_from_rest(Viseme::PP, 0, 0);
  for (const Tick shorter : {1, 5, 30}) {
    const std::vector<Frame> early = speech_from_rest(Viseme::PP, 0, shorter);
    ASSERT_EQ(early.size(), at_head.size());
    for (std::size_t i = 0; i < early.size(); ++i)
      ASSERT_EQ(early[i].value, at_head[i].value) << "tick " << early[i].tick << ", head " << shorter << " short";
  }
}

TEST(LipChannel, SpeechNotFromRestStillWaitsForTheLipWindow) {
  auto engine = std::make_unique<Engine<>>();
  ASSERT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  ASSERT_EQ(engine->add_segment({10 * 256, 50 * 256, Viseme::aa, false, 0}), Status::ok);
  ASSERT_EQ(engine->add_segment({50 * 256, 60 * 256, Viseme::sil, false, 0}), Status::ok);
  for (int i = 0; i < 70; ++i) {
    ASSERT_EQ(engine->step(), Status::ok);
    Frame f;
    while (!engine->frames().empty()) ASSERT_TRUE(engine->frames().pop(f));
  }
  // The last segment ended at 60, its reach runs to 60 + the radius: a
  // segment before that would blend with what the ticks before 70 had.
  const auto radius = static_cast<std::int32_t>(engine->lip_horizon() - lip_time(engine->next_head_tick()));
  EXPECT_EQ(engine->add_segment({71 * 256, 80 * 256, Viseme::aa, false, 1}), Status::late_movement);
  EXPECT_EQ(engine->add_segment({60 * 256 + radius, 80 * 256 + radius, Viseme::aa, false, 1}), Status::ok);
}

}  // namespace
}  // namespace mien
