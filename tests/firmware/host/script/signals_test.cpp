// The new tags (BLINK, CONVSIGNAL, GAZE, HEAD) and the signal shapes they
// are built from: channels, targets, the chains' order rule, errors.
#include <gtest/gtest.h>

#include <algorithm>

#include "mien/compose/rehearsal.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/script/signals.hpp"

namespace mien::script {

using compose::play;
using script::PlannedMovement;
using script::append_signal;
using compose::dry_run;
using script::kNsPerSecond;
using script::signal_by_name;
using script::signal_movement_count;
using script::signal_name;
using script::signal_names;
namespace {

ParseResult parse(const std::string& text) { return parse_script("t.xml", text); }

// Each channel's movements start and end one after another (paper §5.2).
void expect_chain(const std::vector<PlannedMovement>& plan) {
  for (std::size_t i = 1; i < plan.size(); ++i) {
    EXPECT_GT(plan[i].time, plan[i - 1].time) << i;
    EXPECT_GT(plan[i].time + plan[i].duration, plan[i - 1].time + plan[i - 1].duration) << i;
    EXPECT_LE(plan[i].onset + plan[i].offset, plan[i].duration) << i;
  }
}

TEST(Signals, NodGoesDownThenBackUpAsTwoMovementsInTurn) {
  std::vector<PlannedMovement> plan;
  append_signal({SignalType::nod, kNsPerSecond, kNsPerSecond / 2, 0.8, 1}, Channel::head, {3, 1}, plan);
  ASSERT_EQ(plan.size(), 2u);
  expect_chain(plan);
  EXPECT_EQ(plan[1].time, plan[0].time + plan[0].duration);  // one after the other: no §5.2 snap between them
  EXPECT_LT(plan[0].target[index(Param::head_pitch)], 0);    // down
  EXPECT_GT(plan[1].target[index(Param::head_pitch)], 0);    // back up
  EXPECT_DOUBLE_EQ(plan[0].target[index(Param::head_pitch)], -0.25 * 0.8);
  EXPECT_EQ(plan[0].time, kNsPerSecond);
  EXPECT_EQ(plan[1].time + plan[1].duration, kNsPerSecond + kNsPerSecond / 2);
  EXPECT_EQ(plan[0].at.line, 3);
  EXPECT_EQ(plan[1].channel, Channel::head);
}

TEST(Signals, ShakeIsLeftRightLeft) {
  std::vector<PlannedMovement> plan;
  append_signal({SignalType::shake, 0, kNsPerSecond, 1, 1}, Channel::conversational, {}, plan);
  ASSERT_EQ(plan.size(), 3u);
  expect_chain(plan);
  EXPECT_GT(plan[0].target[index(Param::head_yaw)], 0);
  EXPECT_LT(plan[1].target[index(Param::head_yaw)], 0);
  EXPECT_GT(plan[2].target[index(Param::head_yaw)], 0);
}

TEST(Signals, RepeatsFitTheDurationAndKeepTheOrderRule) {
  for (const SignalType type : {SignalType::nod, SignalType::shake, SignalType::tilt}) {
    for (int repeat = 1; repeat <= 4; ++repeat) {
      std::vector<PlannedMovement> plan;
      const Signal s{type, 2 * kNsPerSecond, 2 * kNsPerSecond, 1, repeat};
      append_signal(s, Channel::head, {}, plan);
      EXPECT_EQ(plan.size(), signal_movement_count(s));
      expect_chain(plan);
      for (const auto& m : plan) {
        EXPECT_GE(m.time, s.start);
        EXPECT_LE(m.time + m.duration, s.start + s.duration);
      }
    }
  }
}

TEST(Signals, WinksAndBrowsMoveTheirOwnMuscles) {
  std::vector<PlannedMovement> plan;
  append_signal({SignalType::wink_r, 0, kNsPerSecond, 0.5, 1}, Channel::conversational, {}, plan);
  append_signal({SignalType::brow_frown, 2 * kNsPerSecond, kNsPerSecond, 1, 1}, Channel::conversational, {}, plan);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_DOUBLE_EQ(plan[0].target[index(Param::orbicularis_oculi_palpebralis_r)], 0.5);
  EXPECT_DOUBLE_EQ(plan[0].target[index(Param::orbicularis_oculi_palpebralis_l)], 0);
  for (const Param p : {Param::corrugator_supercilii_l, Param::corrugator_supercilii_r, Param::depressor_supercilii_l,
                        Param::depressor_supercilii_r})
    EXPECT_DOUBLE_EQ(plan[1].target[index(p)], 1);
  EXPECT_DOUBLE_EQ(plan[1].target[index(Param::frontalis_medialis_l)], 0);
}

TEST(Signals, NamesPerTagComeFromTheTable) {
  EXPECT_EQ(signal_names(false), (std::vector<std::string>{"brow_raise", "brow_frown", "wink_l", "wink_r", "nod", "shake"}));
  EXPECT_EQ(signal_names(true), (std::vector<std::string>{"nod", "shake", "tilt"}));
  for (const auto& n : signal_names(true)) EXPECT_EQ(signal_name(*signal_by_name(n)), n);
}

TEST(Tags, BlinkIsAFastCloseAndSlowerOpeningOnTheManipulatorChannel) {
  const auto r = parse("<BLINK time=\"1\"/>\n<BLINK time=\"2\" duration=\"0.6\"/>");
  ASSERT_TRUE(r.errors.empty()) << r.errors[0].message;
  ASSERT_EQ(r.script.movements.size(), 2u);
  const MovementSpec& m = r.script.movements[0].spec;
  EXPECT_EQ(m.channel, Channel::manipulator);
  EXPECT_EQ(m.start, 100);
  EXPECT_EQ(m.end, 130);    // default 0.3 s
  EXPECT_EQ(m.onset, 10);   // closing ≈ 0.1 s
  EXPECT_EQ(m.offset, 20);  // opening slower
  EXPECT_EQ(m.target[index(Param::orbicularis_oculi_palpebralis_l)], kOne);
  EXPECT_EQ(m.target[index(Param::orbicularis_oculi_palpebralis_r)], kOne);
  EXPECT_EQ(r.script.movements[1].spec.end - r.script.movements[1].spec.start, 60);
}

struct ValueSink final : hal::FrameSink {
  std::vector<Frame> frames;
  bool write(const Frame& f) override {
    frames.push_back(f);
    return true;
  }
};

TEST(Tags, ABlinkClosesTheEyesInTheFrames) {
  const auto r = parse("<BLINK time=\"0.5\"/>");
  ASSERT_TRUE(r.errors.empty());
  ValueSink sink;
  ASSERT_TRUE(ok(play(r.script, sink).status));
  const auto lid = [&](Tick t) { return sink.frames.at(static_cast<std::size_t>(t)).value[index(Param::orbicularis_oculi_palpebralis_l)]; };
  EXPECT_EQ(lid(49), 0);
  EXPECT_EQ(lid(60), kOne);  // closed after 0.1 s
  EXPECT_GT(lid(70), 0);     // still opening 0.2 s later
  EXPECT_EQ(lid(80), 0);
}

// A nod never moves the head by more than 0.02 in a tick at 100 Hz (the
// auto_signals nods are 0.3..0.7; 0.8 is the limit of that promise): its two
// parts follow each other instead of concatenating (a 0.07 snap before).
TEST(Tags, ANodMovesTheHeadSmoothly) {
  for (const char* intensity : {"0.3", "0.7", "0.8"}) {
    const auto r = parse(std::string("<CONFIG random_blinks=\"off\" idle_motion=\"off\" auto_signals=\"off\"/>\n"
                                     "<HEAD type=\"nod\" time=\"0.5\" duration=\"0.5\" intensity=\"") + intensity + "\"/>\n");
    ASSERT_TRUE(r.errors.empty()) << r.errors[0].message;
    ValueSink sink;
    ASSERT_TRUE(ok(play(r.script, sink).status));
    int worst = 0, lowest = 0, highest = 0;
    for (std::size_t k = 1; k < sink.frames.size(); ++k) {
      const int v = sink.frames[k].value[index(Param::head_pitch)];
      worst = std::max(worst, std::abs(v - sink.frames[k - 1].value[index(Param::head_pitch)]));
      lowest = std::min(lowest, v);
      highest = std::max(highest, v);
    }
    EXPECT_LE(worst, 328) << "intensity " << intensity << ": a step of " << worst / 16384.0;  // 0.02
    EXPECT_LT(lowest, 0) << "down";
    EXPECT_GT(highest, 0) << "and up past rest";
  }
}

TEST(Tags, ConvSignalGazeAndHeadLandOnTheirChannels) {
  const auto r = parse(
      "<CONVSIGNAL time=\"0\" duration=\"1\" type=\"brow_raise\" intensity=\"0.5\"/>\n"
      "<GAZE time=\"0\" duration=\"1\" yaw=\"-0.5\"/>\n"
      "<HEAD time=\"0\" duration=\"1\" roll=\"0.25\"/>\n"
      "<HEAD type=\"nod\" time=\"2\" duration=\"1\" repeat=\"2\"/>\n"
      "<CONVSIGNAL time=\"2\" duration=\"1\" type=\"shake\"/>\n");
  ASSERT_TRUE(r.errors.empty()) << r.errors[0].message;
  std::array<int, kChannelCount> per_channel{};
  for (const auto& m : r.script.movements) ++per_channel[index(m.spec.channel)];
  EXPECT_EQ(per_channel[index(Channel::conversational)], 1 + 3);
  EXPECT_EQ(per_channel[index(Channel::gaze)], 1);
  EXPECT_EQ(per_channel[index(Channel::head)], 1 + 4);
  const auto find = [&](Channel c) {
    return std::find_if(r.script.movements.begin(), r.script.movements.end(),
                        [&](const SourcedMovement& m) { return m.spec.channel == c; })->spec;
  };
  EXPECT_EQ(find(Channel::conversational).target[index(Param::frontalis_lateralis_r)], kOne / 2);
  EXPECT_EQ(find(Channel::gaze).target[index(Param::eye_yaw)], -kOne / 2);
  EXPECT_EQ(find(Channel::head).target[index(Param::head_roll)], kOne / 4);
  EXPECT_TRUE(dry_run(r.script).empty());
}

TEST(Tags, ErrorsPointAtTheAttributeAndSuggest) {
  const auto r = parse("<CONVSIGNAL time=\"0\" duration=\"1\" type=\"brow_rase\"/>\n"
                       "<HEAD type=\"nodd\" time=\"0\" duration=\"1\"/>\n"
                       "<GAZE time=\"0\" duration=\"1\" yaw=\"0.1\" pich=\"0.1\"/>\n"
                       "<BLNK time=\"0\"/>\n");
  ASSERT_EQ(r.errors.size(), 4u);
  EXPECT_EQ(r.errors[0].at.line, 1);
  EXPECT_EQ(r.errors[0].at.column, 35);
  EXPECT_NE(r.errors[0].message.find("did you mean 'brow_raise'"), std::string::npos) << r.errors[0].message;
  EXPECT_NE(r.errors[1].message.find("did you mean 'nod'"), std::string::npos) << r.errors[1].message;
  EXPECT_NE(r.errors[1].message.find("nod|shake|tilt"), std::string::npos) << r.errors[1].message;
  EXPECT_NE(r.errors[2].message.find("unknown GAZE attribute 'pich' (did you mean 'pitch'?)"), std::string::npos);
  EXPECT_NE(r.errors[3].message.find("did you mean 'BLINK'"), std::string::npos) << r.errors[3].message;
}

TEST(Tags, NestingOnOneChannelIsAnError) {
  const auto r = parse("<HEAD time=\"0\" duration=\"3\" yaw=\"0.5\"/>\n"
                       "<HEAD type=\"nod\" time=\"1\" duration=\"0.5\"/>\n");
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors[0].at.line, 2);
  EXPECT_NE(r.errors[0].message.find("nested inside the head movement at line 1"), std::string::npos)
      << r.errors[0].message;
}

TEST(Tags, GeneratorSwitchesParseIntoTheScript) {
  const auto r = parse("<CONFIG random_blinks=\"on\" idle_motion=\"off\" auto_signals=\"on\"/>");
  ASSERT_TRUE(r.errors.empty());
  EXPECT_TRUE(r.script.random_blinks);
  EXPECT_FALSE(r.script.idle_motion);
  EXPECT_TRUE(r.script.auto_signals);
}

}  // namespace
}  // namespace mien::script
