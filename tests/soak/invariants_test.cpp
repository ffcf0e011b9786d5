// The soak checker must catch each kind of violation it claims to check
// (a checker that cannot fail proves nothing): hand-made ticks break one
// invariant each.
#include <gtest/gtest.h>

#include <cmath>

#include "invariants.hpp"
#include "mien/engine/conflicts.hpp"

namespace mien::soak {
namespace {

std::size_t ch(Channel c) { return index(c); }
std::size_t pa(Param p) { return index(p); }

class CheckerTest : public testing::Test {
 protected:
  CheckerTest() : checker_(paper_at_100()) {}
  // The paper's rule (blocked means 0); GradedChecker below checks the default's.
  static EngineConfig paper_at_100() {
    EngineConfig c = EngineConfig::at_rate(100);
    c.resolution = Resolution::paper;
    return c;
  }

  // Tick k: the given channels live, the frame their max.
  TickRecord tick(Tick k) {
    TickRecord r;
    r.tick = k;
    r.frame.tick = k;
    r.blocks_known = true;
    return r;
  }
  void set(TickRecord& r, Channel c, Param p, q14 v) {
    r.own[ch(c)][pa(p)] = static_cast<q14_storage>(v);
    r.resolved[ch(c)][pa(p)] = static_cast<q14_storage>(v);
    r.live |= 1u << ch(c);
    q14 high = 0, low = 0;  // the frame: max, or for signed parameters max(0, max) + min(0, min)
    for (std::size_t i = 0; i < kChannelCount; ++i) {
      high = std::max<q14>(high, r.resolved[i][pa(p)]);
      low = std::min<q14>(low, r.resolved[i][pa(p)]);
    }
    r.frame.value[pa(p)] = static_cast<q14_storage>(high + low);
  }
  // A movement on c from 0 to 1000 with onset and offset d.
  void admit(Channel c, Tick d) {
    MovementSpec m;
    m.channel = c;
    m.start = 0;
    m.end = 1000;
    m.onset = d;
    m.offset = d;
    checker_.on_movement(m);
  }
  bool says(const char* what) const {
    for (const Violation& v : checker_.violations())
      if (v.what.find(what) != std::string::npos) return true;
    return false;
  }

  InvariantChecker checker_;
};

TEST(UnitStep, IsTheLastStepOfTwoToTheXOverD) {
  EXPECT_DOUBLE_EQ(unit_step(1), 1.0);
  EXPECT_NEAR(unit_step(30), 2.0 - std::exp2(1.0 - 1.0 / 30), 1e-12);
  EXPECT_LT(unit_step(30), 2 * std::log(2.0) / 30);
  EXPECT_DOUBLE_EQ(unit_step(0), 2.0);  // D = 0 is a step
}

TEST_F(CheckerTest, RestingFacePasses) {
  for (Tick k = 0; k < 10; ++k) EXPECT_TRUE(checker_.check(tick(k)));
  EXPECT_EQ(checker_.violation_count(), 0u);
  EXPECT_GT(checker_.checks(), 0u);
}

TEST_F(CheckerTest, StepWithinTheMovementsRatePasses) {
  admit(Channel::emotion, 30);
  TickRecord r = tick(0);
  EXPECT_TRUE(checker_.check(r));
  r = tick(1);
  set(r, Channel::emotion, Param::frontalis_lateralis_l, static_cast<q14>(0.045 * kOne));  // no conflicts
  EXPECT_TRUE(checker_.check(r)) << checker_.violations()[0].what;
}

TEST_F(CheckerTest, StepFasterThanTheMovementsRateFails) {
  admit(Channel::emotion, 30);  // u(30) = 0.046 a tick
  EXPECT_TRUE(checker_.check(tick(0)));
  TickRecord r = tick(1);
  set(r, Channel::emotion, Param::frontalis_medialis_l, static_cast<q14>(0.1 * kOne));
  EXPECT_FALSE(checker_.check(r));
  EXPECT_TRUE(says("step larger than its curves allow"));
}

TEST_F(CheckerTest, StepWithNothingUnderWayFails) {
  EXPECT_TRUE(checker_.check(tick(0)));
  TickRecord r = tick(1);
  set(r, Channel::gaze, Param::eye_yaw, 100);
  EXPECT_FALSE(checker_.check(r));
}

TEST_F(CheckerTest, LipStepAboveTwoTenthsFails) {
  admit(Channel::emotion, 1);  // a one-tick onset would allow the jump on its own
  EXPECT_TRUE(checker_.check(tick(0)));
  TickRecord r = tick(1);
  set(r, Channel::emotion, Param::masseter, static_cast<q14>(0.3 * kOne));
  EXPECT_FALSE(checker_.check(r));
  EXPECT_TRUE(says("lip step larger than 0.2"));
}

TEST_F(CheckerTest, BlockedParameterAboveZeroFails) {
  admit(Channel::emotion, 1);
  TickRecord r = tick(0);
  set(r, Channel::emotion, Param::zygomatic_major_l, 10);
  r.blocked[ch(Channel::emotion)] = bit(Param::zygomatic_major_l);
  EXPECT_FALSE(checker_.check(r));
  EXPECT_TRUE(says("blocked parameter above zero"));
}

// Graded: a block lowers to 1 − (a/full)² of the strongest conflicting
// activation above, recomputed from the channels' own values.
TEST(GradedChecker, BlockedParameterAboveItsLevelFails) {
  EngineConfig config = EngineConfig::at_rate(100);
  config.resolution = Resolution::graded;
  for (const q14 resolved : {q14{12000}, q14{13000}}) {  // level 1 − 0.5² = 0.75 = 12288
    InvariantChecker checker(config);
    MovementSpec m;
    m.end = 1000;
    m.onset = m.offset = 1;
    for (const Channel c : {Channel::conversational, Channel::emotion}) {
      m.channel = c;
      checker.on_movement(m);
    }
    TickRecord r;
    r.blocks_known = true;
    r.ceiling.fill(0);
    const std::size_t conv = index(Channel::conversational), emo = index(Channel::emotion);
    r.own[conv][index(Param::zygomatic_major_l)] = r.resolved[conv][index(Param::zygomatic_major_l)] = 8192;
    r.own[emo][index(Param::triangularis_l)] = 16000;
    r.resolved[emo][index(Param::triangularis_l)] = static_cast<q14_storage>(resolved);
    r.live = (1u << conv) | (1u << emo);
    r.frame.value[index(Param::zygomatic_major_l)] = 8192;
    r.frame.value[index(Param::triangularis_l)] = static_cast<q14_storage>(resolved);
    std::uint64_t conflicts[kParamCount];
    ASSERT_TRUE(expand_conflicts(kDefaultConflicts, conflicts));
    for (const Channel below : {Channel::emotion, Channel::gaze, Channel::head})
      r.blocked[index(below)] = conflicts[index(Param::zygomatic_major_l)];
    checker.check(r);
    bool above = false;
    for (const Violation& v : checker.violations()) above |= v.what.find("above its level") != std::string::npos;
    EXPECT_EQ(above, resolved > 12288) << resolved;
  }
}

TEST_F(CheckerTest, MissingBlockBelowAnActiveConflictFails) {
  admit(Channel::conversational, 1);
  admit(Channel::emotion, 1);
  TickRecord r = tick(0);
  // Zygomatic major (01) conflicts with triangularis (03) on its side;
  // conversational is above emotion by default.
  set(r, Channel::conversational, Param::zygomatic_major_l, 1000);  // above ε = 164
  set(r, Channel::emotion, Param::triangularis_l, 50);
  EXPECT_FALSE(checker_.check(r));
  EXPECT_TRUE(says("not blocked although a higher channel activates"));
}

TEST_F(CheckerTest, BlockBelowAnActiveConflictPasses) {
  admit(Channel::conversational, 1);
  admit(Channel::emotion, 1);
  TickRecord r = tick(0);
  set(r, Channel::conversational, Param::zygomatic_major_l, 1000);
  r.own[ch(Channel::emotion)][pa(Param::triangularis_l)] = 50;  // its own curve; resolved 0
  r.live |= 1u << ch(Channel::emotion);
  std::uint64_t conflicts[kParamCount];
  ASSERT_TRUE(expand_conflicts(kDefaultConflicts, conflicts));
  for (const Channel below : {Channel::emotion, Channel::gaze, Channel::head})
    r.blocked[ch(below)] = conflicts[pa(Param::zygomatic_major_l)];
  EXPECT_TRUE(checker_.check(r)) << (checker_.violations().empty() ? "" : checker_.violations()[0].what);
}

TEST_F(CheckerTest, ValueOutOfRangeFails) {
  admit(Channel::emotion, 1);
  TickRecord r = tick(0);
  r.own[ch(Channel::emotion)][pa(Param::zygomatic_major_l)] = -1;
  r.live |= 1u << ch(Channel::emotion);
  EXPECT_FALSE(checker_.check(r));
  EXPECT_TRUE(says("out of range"));
}

TEST_F(CheckerTest, FrameThatIsNotTheMaxFails) {
  admit(Channel::emotion, 1);
  TickRecord r = tick(0);
  set(r, Channel::emotion, Param::zygomatic_major_l, 100);
  r.frame.value[pa(Param::zygomatic_major_l)] = 99;
  EXPECT_FALSE(checker_.check(r));
  EXPECT_TRUE(says("frame is not the max"));
}

TEST_F(CheckerTest, SkippedOrUnrecordedTickFails) {
  EXPECT_TRUE(checker_.check(tick(0)));
  EXPECT_FALSE(checker_.check(tick(2)));
  EXPECT_TRUE(says("emitted after tick 0"));
  TickRecord r = tick(3);
  r.blocks_known = false;
  EXPECT_FALSE(checker_.check(r));
}

}  // namespace
}  // namespace mien::soak
