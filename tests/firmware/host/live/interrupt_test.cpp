// The interrupt's speech cut (session_interrupt.cpp, EngineCore::cut_speech)
// through a Session on the live plan source, stepped as `mien serve
// --replay` steps it. Each case runs twice: with the engine's head at the
// request's tick when it is handled (as a replay) and some ticks short of
// it (as live, where the tick thread is behind the placement), and the
// frames must be equal bit for bit. The same harness runs a say's clauses
// (Clauses.*: "clause" lines are serve's recorded next_clause calls).
//
// N: the lips (the speech channel's lip parameters) are at rest (<= 0.01)
// from cut_tick + fall on, fall = interrupt_fall_ticks (10 at 100 Hz): the
// fall (1 + h)·2^(−x/Dr) − 1 is 0 at x = Dr·log2(1 + h) <= Dr for h <= 1.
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

// The speech alone (no interrupt): the ticks its lips are up at.
struct Speech {
  Tick first = -1, last = -1;
};
Speech speech_of(const Played& r) {
  Speech s;
  for (Tick k = 0; k < static_cast<Tick>(r.lips.size()); ++k)
    if (r.lips[static_cast<std::size_t>(k)] > kRest) {
      if (s.first < 0) s.first = k;
      s.last = k;
    }
  return s;
}

// The speech of `base` interrupted at `at` (and `more` after it): cut at
// at − 30 (the lookahead at 100 Hz), checked against base alone.
Played check_interrupt(Tick at, const std::string& interrupt = kInterrupt,
                       std::vector<std::pair<Tick, std::string>> extra = {}, Tick end = 700) {
  const Tick fall = interrupt_fall_ticks(100), cut = at - 30;
  std::vector<std::pair<Tick, std::string>> more = {{at, interrupt}};
  more.insert(more.end(), extra.begin(), extra.end());
  const Played plain = run(speech(), 0, end);
  const Played cut0 = run(speech(more), 0, end);
  const Played cut3 = run(speech(more), 3, end);
  EXPECT_TRUE(cut0.cut.is_object());
  EXPECT_EQ(cut0.cut.value("cut_tick", -1), cut);
  EXPECT_EQ(cut0.cut.value("rest_tick", -1), cut + fall);
  EXPECT_TRUE(same_frames(cut0, cut3)) << "the frames depend on where the head was";
  // No word of it from the cut on: the lips fall from there, the audio stopped when the interrupt came.
  for (const Json& w : of(cut0, "word")) EXPECT_LT(w["tick"].get<Tick>(), cut) << "a word the cut silenced: " << w.dump();
  // Unchanged up to the cut, no lip step over 0.2 from it on, at rest from cut + fall on.
  for (Tick k = 0; k < cut; ++k)
    EXPECT_EQ(cut0.frames[static_cast<std::size_t>(k)].value, plain.frames[static_cast<std::size_t>(k)].value) << "tick " << k;
  EXPECT_LE(largest_lip_step(cut0, cut, end), kStep);
  if (extra.empty()) {
    EXPECT_LE(lips_after(cut0, cut + fall, end), kRest) << "lips up after the fall";
  }
  return cut0;
}

const Played& plain_speech() {
  static const Played p = run(speech(), 0, 700);
  return p;
}

TEST(Interrupt, DuringAWord) {
  const Played& plain = plain_speech();
  const Speech s = speech_of(plain);
  ASSERT_GT(s.first, 0);
  // The widest lips in the second quarter of the speech.
  Tick cut = s.first + (s.last - s.first) / 4;
  for (Tick k = cut; k < s.first + (s.last - s.first) / 2; ++k)
    if (plain.lips[static_cast<std::size_t>(k)] > plain.lips[static_cast<std::size_t>(cut)]) cut = k;
  ASSERT_GT(plain.lips[static_cast<std::size_t>(cut - 1)], kOne / 4);
  const Played r = check_interrupt(cut + 30);
  // The fall's first step from the level h at cut − 1: (1 + h)·(1 − 2^(−1/10)) <= 0.134.
  const q14 step = plain.lips[static_cast<std::size_t>(cut - 1)] - r.lips[static_cast<std::size_t>(cut)];
  EXPECT_GT(step, 0);
  EXPECT_LE(step, 2200);
}

TEST(Interrupt, DuringAPause) {
  const Played& plain = plain_speech();
  const Speech s = speech_of(plain);
  // The first pause (lips lowest between the first and second fifth).
  Tick cut = s.first + (s.last - s.first) / 5;
  for (Tick k = cut; k < s.first + 2 * (s.last - s.first) / 5; ++k)
    if (plain.lips[static_cast<std::size_t>(k)] < plain.lips[static_cast<std::size_t>(cut)]) cut = k;
  check_interrupt(cut + 30);
}

TEST(Interrupt, AtTheVeryStart) {
  // Before anything was said; and right after the audio started: its speech never shows.
  const Played first = run({{40, kInterrupt}, {45, kSay}}, 0, 300);
  EXPECT_EQ(first.cut.value("cut_tick", -1), 10);
  EXPECT_GT(lips_after(first, 0, 300), kOne / 4);  // the say after it speaks
  const Played r = check_interrupt(52);
  EXPECT_LE(lips_after(r, 0, 700), kRest);
}

TEST(Interrupt, AfterTheEndChangesNothing) {
  const Played& plain = plain_speech();
  const Played r = check_interrupt(speech_of(plain).last + 60);
  EXPECT_TRUE(same_frames(plain, r));
}

TEST(Interrupt, EmotionsKeepRunningOrRelease) {
  const Played& plain = plain_speech();
  const Speech s = speech_of(plain);
  const Tick at = s.first + (s.last - s.first) / 3 + 30, later = at + 100;  // a second after: a release is over
  const std::vector<std::pair<Tick, std::string>> emotion = {
      {52, R"({"type":"markup","markup":"<EMOTIONDISPLAY time=\"0\" duration=\"6\" happiness=\"0.8\"/>"})"}};
  const auto with = [&](std::vector<std::pair<Tick, std::string>> more) {
    std::vector<std::pair<Tick, std::string>> lines = emotion;
    lines.insert(lines.end(), more.begin(), more.end());
    return speech(lines);
  };
  const Tick fall = interrupt_fall_ticks(100), cut = at - 30;
  const std::string release = R"({"type":"interrupt","release_emotions":true})";
  const Played kept = run(with({{at, kInterrupt}}), 0, 700);
  const Played released = run(with({{at, release}}), 0, 700);
  EXPECT_TRUE(same_frames(kept, run(with({{at, kInterrupt}}), 3, 700)));
  EXPECT_TRUE(same_frames(released, run(with({{at, release}}), 3, 700)));
  const auto smile = static_cast<std::size_t>(Param::zygomatic_major_l);
  EXPECT_GT(kept.frames[static_cast<std::size_t>(later)].value[smile], kOne / 2);
  EXPECT_LE(released.frames[static_cast<std::size_t>(later)].value[smile], kRest);
  for (const Played* r : {&kept, &released}) {
    EXPECT_LE(lips_after(*r, cut + fall, 700), kRest);
    EXPECT_LE(largest_lip_step(*r, cut, 700), kStep);
  }
}

TEST(Interrupt, AtTheSameTickAsANewSay) {
  const Played& plain = plain_speech();
  const Speech s = speech_of(plain);
  const Tick at = s.first + (s.last - s.first) / 4 + 30, cut = at - 30, fall = interrupt_fall_ticks(100);
  // (marks: espeak-ng's times for a say differ by a millisecond between two syntheses in a process)
  const Played r = check_interrupt(at, kInterrupt, {{at, marks_line("b")}, {at, audio_started("b")}});
  // At rest after the fall until the new say's lips come (from the lip
  // window of the interrupt's tick on), then speaking.
  EXPECT_LE(lips_after(r, cut + fall, at), kRest);
  EXPECT_GT(lips_after(r, at, 700), kOne / 4);
}

// A benchmark (docs/performance.md): 1,000 interrupts at ticks
// spread over the speech; the ticks from the interrupt's arrival (the tick
// the output shows then: at − 36) to the lips at rest for good.
TEST(Interrupt, DISABLED_Benchmark) {
  const Played& plain = plain_speech();
  const Speech s = speech_of(plain);
  std::vector<Tick> ticks;
  for (int i = 0; i < 1000; ++i) {
    const Tick at = s.first + 30 + static_cast<Tick>((static_cast<std::int64_t>(i) * 7919) % (s.last - s.first));
    const Played r = run(speech({{at, kInterrupt}}), 0, at + 60);
    Tick rest = at + 60;
    while (rest > 0 && r.lips[static_cast<std::size_t>(rest - 1)] <= kRest) --rest;
    ticks.push_back(rest - (at - 36));
  }
  std::sort(ticks.begin(), ticks.end());
  std::printf("interrupt -> lips at rest, ticks from arrival (1000): median %d p99 %d max %d\n", ticks[500], ticks[990],
              ticks.back());
}

TEST(Clauses, SplitAtClausePunctuationThatASpaceFollows) {
  const std::vector<SayClause> c = split_clauses("Hello there, how are you? I'm fine... 3.5 is pi-ish. , ok");
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0].text, "Hello there,");
  EXPECT_EQ(c[1].text, " how are you?");
  EXPECT_EQ(c[1].column, 12);
  EXPECT_EQ(c[2].text, " I'm fine...");
  EXPECT_EQ(c[3].text, " 3.5 is pi-ish. ,");  // " ," has no letter: it stays with the clause before
  EXPECT_EQ(c[4].text, " ok");
  EXPECT_EQ(split_clauses("One clause.").size(), 1u);
  EXPECT_EQ(split_clauses("[[h@'loU]], there.").size(), 1u);  // espeak-ng phoneme input: one clause
}

// The later clauses continue the first exactly, whenever they are
// synthesised (in time): the same events at the same ticks (±1: two
// syntheses of a text in one process differ by up to a millisecond).
TEST(Clauses, ContinueWhereTheSpeechBeforeEnds) {
  const Played soon = run({{50, kSay}, {51, "clause"}, {52, "clause"}}, 0, 700);
  const Played later = run({{50, kSay}, {80, "clause"}, {95, "clause"}}, 0, 700);
  ASSERT_EQ(soon.events.size(), later.events.size());
  for (std::size_t i = 0; i < soon.events.size(); ++i) {
    EXPECT_EQ(soon.events[i]["event"], later.events[i]["event"]);
    EXPECT_EQ(soon.events[i].value("index", -1), later.events[i].value("index", -1));
    EXPECT_NEAR(soon.events[i]["tick"].get<double>(), later.events[i]["tick"].get<double>(), 1.0) << i;
  }
  const std::vector<Json> words = of(soon, "word");
  ASSERT_EQ(words.size(), 11u);
  for (std::size_t i = 0; i < words.size(); ++i) {
    EXPECT_EQ(words[i]["index"], i);
    if (i > 0) {
      EXPECT_GT(words[i]["tick"].get<Tick>(), words[i - 1]["tick"].get<Tick>());
    }
  }
  ASSERT_EQ(of(soon, "accepted").size(), 1u);
  ASSERT_EQ(of(soon, "ended").size(), 1u);
  EXPECT_GT(of(soon, "ended")[0]["tick"].get<Tick>(), words.back()["tick"].get<Tick>());
}

// An interrupt while the later clauses wait drops them: no word of them, the say interrupted.
TEST(Clauses, AnInterruptDropsTheWaitingOnes) {
  // (The first clause, from rest, sounds from tick 55 to about 140.)
  const Played r = run({{50, kSay}, {120, kInterrupt}, {121, "clause"}, {122, "clause"}}, 0, 700);
  EXPECT_EQ(of(r, "interrupted").size(), 1u);
  EXPECT_TRUE(of(r, "ended").empty());
  for (const Json& w : of(r, "word")) EXPECT_LT(w["index"].get<int>(), 2) << w.dump();
}

// An interrupt placed after the first clause's end while the later ones
// still wait: the say is interrupted, and its first clause's end (before
// the interrupt's tick) is no ended of it (docs/live.md: interrupted, not
// ended, is the last event of a request cut short).
// (The first clause ends at about tick 145: some interrupts here come
// with it shown, some with it between the tick shown and the placement.)
TEST(Clauses, AnInterruptAfterTheFirstClauseEndedSendsNoEnded) {
  for (Tick t = 120; t <= 200; t += 5) {
    const Played r = run({{50, kSay}, {t, kInterrupt}}, 0, 500);
    EXPECT_EQ(of(r, "interrupted").size(), 1u) << t;
    EXPECT_TRUE(of(r, "ended").empty()) << t << ": " << of(r, "ended")[0].dump();
    EXPECT_LT(of(r, "word").size(), 11u) << t;  // the later clauses' words never came
  }
}

// A request handled while clauses wait places them first: after= and a say
// queued behind wait for the last clause.
TEST(Clauses, ARequestAfterTheSayWaitsForItsLastClause) {
  const std::string b = R"({"type":"say","id":"b","text":"Yes.","after":"a"})";
  const Played r = run({{50, kSay}, {52, b}}, 0, 900);
  const Played alone = run({{50, kSay}, {51, "clause"}, {52, "clause"}}, 0, 900);
  ASSERT_EQ(of(r, "word").size(), 11u);
  ASSERT_EQ(of(r, "started", "b").size(), 1u);
  ASSERT_EQ(of(r, "ended").size(), 1u);
  ASSERT_EQ(of(alone, "ended").size(), 1u);
  // The last clause's end (±1 tick: syntheses of a text in one process differ by up to a ms).
  EXPECT_NEAR(of(r, "ended")[0]["tick"].get<double>(), of(alone, "ended")[0]["tick"].get<double>(), 1.0);
  EXPECT_GE(of(r, "started", "b")[0]["tick"].get<Tick>(), of(r, "ended")[0]["tick"].get<Tick>());
}

}  // namespace
}  // namespace mien::live
