// A say from rest through a live Session (speech_steps.hpp): its first
// sound at its placement, or behind the engine's head where the face is
// quiet (Session::speech_lead), with and without its emotion, after an
// interrupt and after other speech; the lips ramp in without a step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "speech_steps.hpp"

namespace mien::live {
namespace {

using namespace speech_test;

// A say from rest (no speech reaching its placement): its first sound is
// placed at the placement plus espeak-ng's lead-in (<= 6 ticks), not beyond
// the lip window (41 ticks at 100 Hz); the lips ramp in from there with no
// step over 0.2 a tick.
void expect_from_rest(const std::vector<std::pair<Tick, std::string>>& lines, Tick placed, const std::string& id,
                      Tick end) {
  // (Not compared with the head short of it: espeak-ng's times move by a
  // millisecond between two syntheses in a process; the engine's test
  // LipChannel.SpeechFromRestDoesNotDependOnWhereTheHeadWas does that.)
  const Played r = run(lines, 3, end);
  // The first word's tick: its first sound (accepted's is the emotion's start, the placement).
  const std::vector<Json> words = of(r, "word", id);
  ASSERT_FALSE(words.empty());
  const Tick first = words[0]["tick"].get<Tick>();
  EXPECT_GE(first, placed);
  EXPECT_LE(first, placed + 6) << "the first sound is not at the placement";
  // At rest before it (the anticipation is left out), moving within 2 ticks of it.
  Tick moving = -1;
  for (Tick k = placed - 40; k < end && moving < 0; ++k)
    if (r.lips[static_cast<std::size_t>(k)] > kRest) moving = k;
  EXPECT_GE(moving, first);
  EXPECT_LE(moving, first + 2);
  EXPECT_LE(largest_lip_step(r, placed - 40, end), kStep);
}

const std::string kHello = R"({"type":"say","id":"h","text":"Hello there.","emotion":{"happiness":0.6}})";

TEST(SayFromRest, FirstSoundAtThePlacement) { expect_from_rest({{100, kHello}}, 100, "h", 400); }

TEST(SayFromRest, AfterASayHasEnded) {
  // The say before it has ended (its lips at rest a lip radius after its last segment).
  const Played before = run({{50, kSay}, {51, "clause"}, {52, "clause"}}, 0, 900);
  const Tick ended = of(before, "ended")[0]["tick"].get<Tick>();
  expect_from_rest({{50, kSay}, {51, "clause"}, {52, "clause"}, {ended + 50, kHello}}, ended + 50, "h", ended + 400);
}

// The say before smiling, and its smile kept by the interrupt (no
// release_emotions): the lips' reach is not quiet after the cut.
const std::string kSmilingSay =
    R"({"type":"say","id":"a","text":"Hello there, how are you today? I am very well indeed.","emotion":{"happiness":0.6}})";

TEST(SayFromRest, AfterAnInterruptByThePapersRule) {
  // The paper's rule with the smile kept: the cut's keep_from (the lip
  // window of its tick) passed, from rest again at the placement.
  const Played r = run({{50, kSmilingSay}, {120, kInterrupt}, {170, kHello}}, 0, 500, Resolution::paper);
  ASSERT_FALSE(of(r, "word", "h").empty());
  EXPECT_GE(of(r, "word", "h")[0]["tick"].get<Tick>(), 170);
  EXPECT_LE(of(r, "word", "h")[0]["tick"].get<Tick>(), 170 + 6);
}

TEST(SayFromRest, NotWithinAnInterruptsLipWindowByThePapersRule) {
  // The paper's rule, a lookahead after an interrupt, with the smile
  // coming back: too late to follow its cut behind the head (below), the
  // say waits for the cut's keep_from (what the cut drops lies before it),
  // as speech waits for the lip window.
  const Played r = run({{50, kSmilingSay}, {120, kInterrupt}, {155, kHello}}, 0, 500, Resolution::paper);
  ASSERT_FALSE(of(r, "word", "h").empty());
  EXPECT_GE(of(r, "word", "h")[0]["tick"].get<Tick>(), 155 + 7);
}

// A say from rest without an emotion, on a face quiet for a second or more
// (no speech, nothing a request moved near the lips): it starts behind the
// engine's head, at the tick after the one it emits next (placement −
// lookahead + 1; its first sound espeak-ng's lead-in later), not at the
// placement; the lips ramp in from
// there as from the placement, with the head on time or 3 ticks short
// (a live session's head; a replay's is on time). Session::speech_lead.
const std::string kPlain = R"({"type":"say","id":"p","text":"Hello there."})";

// The lips at rest from still_from (default placed − 80) up to the first
// sound. The run with the head on time into on_time, if asked.
void expect_behind(const std::vector<std::pair<Tick, std::string>>& lines, Tick placed, Tick end, Tick still_from = -1,
                   Resolution resolution = Resolution::graded, Played* on_time = nullptr) {
  if (still_from < 0) still_from = placed - 80;
  for (const Tick lag : {Tick{0}, Tick{3}}) {
    const Played r = run(lines, lag, end, resolution);
    if (lag == 0 && on_time != nullptr) *on_time = r;
    const std::vector<Json> words = of(r, "word", "p");
    ASSERT_FALSE(words.empty());
    const Tick first = words[0]["tick"].get<Tick>();
    // The lookahead at 100 Hz: 30 ticks; then espeak-ng's lead-in (5
    // ticks; the word's tick its first sound's start rounded).
    EXPECT_GE(first, placed - 30 + 1 + 4) << "lag " << lag;
    EXPECT_LE(first, placed - 30 + 1 + 6) << "lag " << lag;
    Tick moving = -1;
    for (Tick k = still_from; k < end && moving < 0; ++k)
      if (r.lips[static_cast<std::size_t>(k)] > kRest) moving = k;
    EXPECT_GE(moving, first) << "lag " << lag;
    EXPECT_LE(moving, first + 2) << "lag " << lag;
    EXPECT_LE(largest_lip_step(r, placed - 80, end), kStep) << "lag " << lag;
  }
}

TEST(SayFromRest, BehindTheHeadOnAQuietFace) { expect_behind({{300, kPlain}}, 300, 600); }

TEST(SayFromRest, BehindTheHeadASecondAfterAnInterrupt) {
  expect_behind({{50, kSay}, {120, kInterrupt}, {400, kPlain}}, 400, 700);
}

// Barge-in (examples/live/chat.py: an interrupt, then a say its synthesis
// later): the say follows the cut behind the engine's head, its first
// sound at the tick after the next emitted one (placement − lookahead + 1)
// plus espeak-ng's lead-in, instead of after the cut's keep_from (a
// lookahead and a lip radius after the interrupt); the lips fall from the
// cut into it without a step over 0.2 a tick, with the head on time or 3
// ticks short (EngineCore's after_cut_fit: it waits for the head), with
// and without the say's emotion, and none of it is late.
TEST(SayFromRest, BehindTheHeadRightAfterAnInterrupt) {
  for (const std::string& say : {kPlain, std::string(R"({"type":"say","id":"p","text":"Hello there.","emotion":{"happiness":0.7}})")})
    for (const Tick placed : {Tick{120}, Tick{121}, Tick{126}, Tick{140}})  // 120: at the interrupt's tick
      for (const Tick lag : {Tick{0}, Tick{3}}) {
        const Played r = run({{50, kSay}, {120, kInterrupt}, {placed, say}}, lag, 500);
        const std::vector<Json> words = of(r, "word", "p");
        ASSERT_FALSE(words.empty());
        const Tick first = words[0]["tick"].get<Tick>();
        EXPECT_GE(first, placed - 30 + 1 + 4) << "placed " << placed << ", lag " << lag;
        EXPECT_LE(first, placed - 30 + 1 + 6) << "placed " << placed << ", lag " << lag;
        EXPECT_GT(lips_after(r, first, first + 20), 3277) << "placed " << placed << ", lag " << lag << ": it speaks";
        EXPECT_LE(largest_lip_step(r, 80, 500), kStep) << "placed " << placed << ", lag " << lag;
      }
}

// Later after an interrupt, from 0.3 s to over a second after it: behind
// the head too (EngineCore's after_cut_fit past the drop: it waits for the
// head), with and without the say's emotion, after a say without one (the
// cut speech's lowered ceilings still coming back), and after one whose
// smile the interrupt kept (it comes back after the cut; the new speech's
// blocks start at the head, so the smile yields from the next emitted tick
// on while the lips already move: no larger step than the cut's or the
// say's alone) or released.
// (Before, from ≈ 0.25 s to ≈ 1.2 s after an interrupt its first sound
// came a lookahead and the lead-in after it.)
TEST(SayFromRest, BehindTheHeadWithinASecondOfAnInterrupt) {
  const std::string happy = R"({"type":"say","id":"p","text":"Hello there.","emotion":{"happiness":0.7}})";
  const std::string release = R"({"type":"interrupt","id":"i","release_emotions":true})";
  const std::pair<std::string, std::string> cuts[] = {{kSay, kInterrupt}, {kSmilingSay, kInterrupt}, {kSmilingSay, release}};
  const auto largest_smile_step = [](const Played& r) {  // from tick 101 on, Q14
    int most = 0;
    for (std::size_t k = 101; k < r.frames.size(); ++k)
      most = std::max(most, std::abs(r.frames[k].value[index(Param::zygomatic_major_l)] -
                                     r.frames[k - 1].value[index(Param::zygomatic_major_l)]));
    return most;
  };
  for (const auto& [before, stop] : cuts)
    for (const std::string& say : {kPlain, happy})
      for (const Tick placed : {Tick{150}, Tick{170}, Tick{200}, Tick{240}}) {
        Played resumed;
        expect_behind({{50, before}, {120, stop}, {placed, say}}, placed, placed + 300, 101, Resolution::graded, &resumed);
        // The smile moves no more a tick than with the cut alone (coming
        // back, or released) or the new say alone (its own emotion's onset).
        const int most = largest_smile_step(resumed);
        const int cut_alone = largest_smile_step(run({{50, before}, {120, stop}}, 0, placed + 300));
        const int say_alone = largest_smile_step(run({{placed, say}}, 0, placed + 300));
        EXPECT_LE(most, std::max(cut_alone, say_alone)) << "placed " << placed << ": the smile's largest step, Q14";
      }
  // The paper's rule: the same once nothing near the lips is left moving
  // (the session counts what lowers the lips' reach too, wider than the
  // engine's test: the released signals' fall holds a say 0.3 s after the
  // interrupt at its placement).
  for (const Tick placed : {Tick{200}, Tick{240}})
    expect_behind({{50, kSay}, {120, kInterrupt}, {placed, kPlain}}, placed, placed + 300, 101, Resolution::paper);
  const Played r = run({{50, kSay}, {120, kInterrupt}, {150, kPlain}}, 0, 450, Resolution::paper);
  ASSERT_FALSE(of(r, "word", "p").empty());
  EXPECT_GE(of(r, "word", "p")[0]["tick"].get<Tick>(), 150);
}

// A say of two clauses behind the head, on a quiet face and after an
// interrupt: the second clause goes with the first (Session::say), so the
// pause between them is the one at the head (53 ticks from "Sorry" to "go"
// here; 66 before, when it waited for the lip window of its own round),
// and its lips move, with the head on time and 3 ticks short.
TEST(SayFromRest, TheClausesAfterOneBehindTheHeadKeepTheirPause) {
  const std::string two = R"({"type":"say","id":"p","text":"Sorry, go on."})";
  const std::string smile = R"({"type":"markup","markup":"<EMOTIONDISPLAY time=\"0\" duration=\"1\" happiness=\"0.8\"/>"})";
  const auto gap = [](const Played& r) {
    const std::vector<Json> words = of(r, "word", "p");
    EXPECT_GE(words.size(), 2u);
    return words.size() < 2 ? Tick{-1} : words[1]["tick"].get<Tick>() - words[0]["tick"].get<Tick>();
  };
  // A smile on the face: at the placement, its second clause the next round.
  const Tick at_head = gap(run({{100, smile}, {300, two}, {301, "clause"}}, 0, 700));
  EXPECT_GT(at_head, 0);
  // (A runner's next round one tick later: nothing is left for it.)
  for (const auto& lines : {std::vector<std::pair<Tick, std::string>>{{300, two}, {301, "clause"}},
                            std::vector<std::pair<Tick, std::string>>{{50, kSay}, {120, kInterrupt}, {200, two}, {201, "clause"}}})
    for (const Tick lag : {Tick{0}, Tick{3}}) {
      const Played r = run(lines, lag, 700);
      const Tick placed = lines[lines.size() - 2].first;
      const std::vector<Json> words = of(r, "word", "p");
      ASSERT_GE(words.size(), 2u);
      EXPECT_LE(words[0]["tick"].get<Tick>(), placed - 30 + 1 + 6) << "lag " << lag << ": behind the head";
      // (±1: espeak-ng's times move by a millisecond between two syntheses in a process)
      EXPECT_NEAR(gap(r), at_head, 1) << "placed " << placed << ", lag " << lag;
      const Tick go = words[1]["tick"].get<Tick>();
      EXPECT_GT(lips_after(r, go, go + 20), 3277) << "placed " << placed << ", lag " << lag << ": the second clause speaks";
      EXPECT_LE(largest_lip_step(r, placed - 80, 700), kStep) << "placed " << placed << ", lag " << lag;
    }
}

// A say with its own emotion on a quiet face: its speech behind the head
// as a say without one; its display from the placement on (it needs the
// lookahead: the smile conflicts with the lips), up to a lookahead after
// the first sound, and up there. Session::say_clause.
TEST(SayFromRest, BehindTheHeadWithItsEmotion) {
  const std::string happy = R"({"type":"say","id":"p","text":"Hello there.","emotion":{"happiness":0.7}})";
  expect_behind({{300, happy}}, 300, 600);
  for (const Tick lag : {Tick{0}, Tick{3}}) {
    const Played r = run({{300, happy}}, lag, 600);
    const auto smile = [&](Tick k) { return int{r.frames[static_cast<std::size_t>(k)].value[index(Param::zygomatic_major_l)]}; };
    int before = 0, after = 0;
    for (Tick k = 200; k <= 300; ++k) before = std::max(before, smile(k));
    for (Tick k = 301; k < 400; ++k) after = std::max(after, smile(k));
    EXPECT_EQ(before, 0) << "lag " << lag << ": the display starts at the placement";
    EXPECT_GT(after, 3277) << "lag " << lag;
  }
}

// 1.6 s after an interrupt (2.1 s and more before): the cut's lips block
// nothing from the tick after its placement (the engine drops the cut
// segments there), not from its keep_from a lip radius later, and the
// released signals count a lookahead and a recovery, not two lookaheads
// and a recovery (engine.LateSpeech.AfterSpeechAndAfterACut,
// .AfterAMovementNearTheLips). Here the release of the say's signals is
// what holds it: its fall (to tick 149; it ends at 155, where the signal
// it releases would have, which counted before: from 271 on,
// engine.LateSpeech.AfterARelease), a lookahead and a recovery before the
// first tick: from 267 on, 1.47 s after the interrupt.
TEST(SayFromRest, BehindTheHead1point5SecondsAfterAnInterrupt) {
  expect_behind({{50, kSay}, {120, kInterrupt}, {267, kPlain}}, 267, 567);
}

// A say interrupted as it starts (bench-audio's rounds): the auto signals
// it queued near the lips are dropped, never played, and hold no later say
// back: 1.3 s after the interrupt the next say goes behind the head. (They
// counted to their ends before, seconds on, and every other say of
// `scripts/bench-audio --quiet 1.6` waited.)
TEST(SayFromRest, BehindTheHeadAfterASayCutAsItStarted) {
  const std::string say = R"({"type":"say","id":"f","text":"Hello there, how are you doing today?"})";
  for (const Tick cut : {Tick{206}, Tick{210}})  // the say at 200 placed as before: speech 0.65 s before it
    expect_behind({{100, say}, {135, kInterrupt}, {200, say}, {cut, kInterrupt}, {cut + 130, kPlain}}, cut + 130, cut + 430);
}

TEST(SayFromRest, AtThePlacementWithASmileOnTheFace) {
  // A smile queued by a markup request (no interrupt): placed as before
  // (the first sound 5 ticks on).
  const std::string smile = R"({"type":"markup","markup":"<EMOTIONDISPLAY time=\"0\" duration=\"1\" happiness=\"0.8\"/>"})";
  const Played r = run({{100, smile}, {300, kPlain}}, 0, 700);
  const std::vector<Json> words = of(r, "word", "p");
  ASSERT_FALSE(words.empty());
  EXPECT_GE(words[0]["tick"].get<Tick>(), 300);
}

// Marks from rest: their lips may start at the placement, so audio that
// starts the output's delay (+ 4 ticks) after audio_started is in sync,
// no warning (before, they waited for the lip window: 0.41 s late).
TEST(SayFromRest, MarksFromRestStartAtThePlacement) {
  const std::string marks =
      R"({"type":"marks","id":"m","marks":[{"time":0,"type":"word","value":"Bob"},{"time":0,"type":"viseme","value":"p"},)"
      R"({"time":100,"type":"viseme","value":"a"},{"time":250,"type":"viseme","value":"p"},{"time":320,"type":"viseme","value":"sil"}]})";
  const std::string started = R"({"type":"audio_started","marks":"m","time":10.35,"clock":10.0})";
  const Played r = run({{300, marks}, {301, started}}, 0, 700);
  EXPECT_TRUE(of(r, "warning").empty()) << (of(r, "warning").empty() ? "" : of(r, "warning")[0].dump());
  const std::vector<Json> words = of(r, "word", "m");
  ASSERT_EQ(words.size(), 1u);
  // The audio's tick: shown (now − the output's delay) + 0.35 s, at or after the placement.
  EXPECT_GE(words[0]["tick"].get<Tick>(), 301);
  EXPECT_LE(words[0]["tick"].get<Tick>(), 301 + 5);
}

// Barge-in twice (a second interrupt while the say that followed the first
// cut speaks): the second interrupt cuts that say too, and the third say
// follows its cut behind the head.
TEST(SayFromRest, BargeInTwice) {
  const std::string third = R"({"type":"say","id":"t","text":"Hello there."})";
  const std::string second = R"({"type":"interrupt","id":"j"})";
  for (const Tick again : {Tick{122}, Tick{140}, Tick{165}}) {  // as the second say starts, within it
    const Played r = run({{50, kSay}, {120, kInterrupt}, {120, kPlain}, {again, second}, {again, third}}, 0, 500);
    ASSERT_FALSE(of(r, "accepted", "j").empty());
    EXPECT_TRUE(of(r, "accepted", "j")[0].contains("cut_tick")) << of(r, "accepted", "j")[0].dump();
    const std::vector<Json> words = of(r, "word", "t");
    ASSERT_FALSE(words.empty());
    EXPECT_GE(words[0]["tick"].get<Tick>(), again - 30 + 1 + 4) << "again at " << again;
    EXPECT_LE(words[0]["tick"].get<Tick>(), again - 30 + 1 + 6) << "again at " << again;
    EXPECT_LE(largest_lip_step(r, 80, 500), kStep) << "again at " << again;
  }
}

}  // namespace
}  // namespace mien::live
