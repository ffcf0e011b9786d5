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
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/live_plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "mien/live/session.hpp"

namespace mien::live {
namespace {

using TestEngine = Engine<kDefaultSlotsPerChannel, firmware::kAppLookaheadCapacity, 4, firmware::kAppSegmentCapacity>;

// The speech channel's lip parameters at every emitted tick, before the resolver.
class LipObserver final : public EngineObserver {
 public:
  void on_head(Tick, const std::array<std::uint64_t, kChannelCount>&, const LookaheadEntry&) override {}
  void on_channel_values(Tick, const ChannelValues& own, std::uint32_t live) override {
    q14 most = 0;
    if (((live >> index(Channel::speech)) & 1u) != 0)
      for (std::size_t g = 0; g < kLipParamCount; ++g)
        most = std::max<q14>(most, own[index(Channel::speech)][static_cast<std::size_t>(__builtin_ctzll(kLipParamMask[g]))]);
    lips.push_back(most);
  }
  void on_emit(Tick, const ChannelValues&, std::uint32_t, const Frame&) override {}
  std::vector<q14> lips;  // the largest lip parameter, Q14, per tick from 0
};

struct Played {
  std::vector<Frame> frames;
  std::vector<q14> lips;
  std::vector<Json> events;
  Json cut;  // the interrupt's accepted event
};

// lines: (tick, request) in order; lag: ticks the head is short of the tick.
Played run(const std::vector<std::pair<Tick, std::string>>& lines, Tick lag, Tick end) {
  auto engine = std::make_unique<TestEngine>();
  SessionOptions o;
  o.idle_life = false;
  EXPECT_TRUE(ok(engine->configure(o.engine)));
  o.slots_per_channel = engine->slots_per_channel();
  o.lookahead_ticks = engine->lookahead_ticks();
  LipObserver observer;
  engine->set_observer(&observer);
  auto source = std::make_unique<firmware::LivePlanSource>(*engine);
  Played r;
  const auto radius = static_cast<std::int32_t>(engine->lip_horizon() - lip_time(engine->next_head_tick()));
  Session session(o, radius, *source, [&](const Json& e, std::size_t) {
    r.events.push_back(e);
    if (e["event"] == "accepted" && e.contains("cut_tick")) r.cut = e;
  });
  hal::MemoryFrameSink sink;
  const auto advance = [&](Tick last_frame) {
    while (engine->next_emit_tick() <= last_frame) {
      session.pump();
      const firmware::RunResult res =
          firmware::run_to_end(*engine, *source, std::max<Tick>(engine->next_emit_tick(), 0), sink);
      EXPECT_TRUE(ok(res.status)) << status_name(res.status);
      if (!ok(res.status)) return;
      session.shown(engine->next_emit_tick() - 1);
    }
  };
  for (const auto& [t, line] : lines) {
    advance(t - engine->lookahead_ticks() - 1 - lag);
    if (line == "clause") session.next_clause([t = t] { return t; });  // a say's later clause (serve's record)
    else session.handle_line(line, [t = t] { return t; }, [t = t, d = o.output_delay_ticks()] { return t - d; });
  }
  advance(end);
  EXPECT_EQ(source->counters().late_cuts, 0u);
  EXPECT_EQ(source->counters().late_segments, 0u);
  r.frames = std::move(sink.frames);
  r.lips = std::move(observer.lips);
  return r;
}

constexpr q14 kRest = 164;   // 0.01
constexpr q14 kStep = 3277;  // 0.2
const std::string kSay = R"({"type":"say","id":"a","text":"Hello there, how are you today? I am very well indeed."})";
const std::string kInterrupt = R"({"type":"interrupt","id":"i"})";

// The largest step of any lip parameter of the frames over [from, to).
q14 largest_lip_step(const Played& r, Tick from, Tick to) {
  q14 most = 0;
  for (Tick k = std::max<Tick>(from, 1); k < to && k < static_cast<Tick>(r.frames.size()); ++k)
    for (std::size_t g = 0; g < kLipParamCount; ++g)
      for (std::uint64_t m = kLipParamMask[g]; m != 0; m &= m - 1) {
        const auto p = static_cast<std::size_t>(__builtin_ctzll(m));
        most = std::max<q14>(most, std::abs(r.frames[static_cast<std::size_t>(k)].value[p] - r.frames[static_cast<std::size_t>(k - 1)].value[p]));
      }
  return most;
}

q14 lips_after(const Played& r, Tick from, Tick to) {
  q14 most = 0;
  for (Tick k = from; k < to && k < static_cast<Tick>(r.lips.size()); ++k) most = std::max(most, r.lips[static_cast<std::size_t>(k)]);
  return most;
}

bool same_frames(const Played& a, const Played& b) {
  if (a.frames.size() != b.frames.size()) return false;
  for (std::size_t i = 0; i < a.frames.size(); ++i)
    if (a.frames[i].tick != b.frames[i].tick || a.frames[i].value != b.frames[i].value) return false;
  return true;
}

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

// Speech from timed marks (Polly's form), deterministic where espeak-ng's
// word times move by a millisecond from one synthesis to the next in a
// process: 15 words of 4 visemes 70 ms apart, a 300 ms pause after every
// 5th; the audio starts 0.8 s after its audio_started (tick 95 for 51).
std::string marks_line(const std::string& id) {
  static const char* const kVisemes[] = {"p", "a", "t", "E", "k", "o", "s", "i", "f", "u", "r", "e"};
  std::string marks;
  int t = 0, v = 0;
  const auto mark = [&](const char* type, const std::string& value) {
    marks += std::string(marks.empty() ? "" : ",") + R"({"time":)" + std::to_string(t) + R"(,"type":")" + type +
             R"(","value":")" + value + R"("})";
  };
  for (int w = 0; w < 15; ++w) {
    mark("word", "w" + std::to_string(w));
    for (int i = 0; i < 4; ++i, t += 70) mark("viseme", kVisemes[v++ % 12]);
    if (w % 5 == 4) {
      mark("viseme", "sil");
      t += 300;
    }
  }
  mark("viseme", "sil");
  return R"({"type":"marks","id":")" + id + R"(","marks":[)" + marks + "]}";
}

std::string audio_started(const std::string& id) {
  return R"({"type":"audio_started","marks":")" + id + R"(","time":1.8,"clock":1.0})";
}

std::vector<std::pair<Tick, std::string>> speech(std::vector<std::pair<Tick, std::string>> more = {}) {
  std::vector<std::pair<Tick, std::string>> lines = {{50, marks_line("a")}, {51, audio_started("a")}};
  lines.insert(lines.end(), more.begin(), more.end());
  return lines;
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

}  // namespace
}  // namespace mien::live

namespace mien::live {
namespace {

std::vector<Json> of(const Played& r, const std::string& kind, const std::string& id = "a") {
  std::vector<Json> out;
  for (const Json& e : r.events)
    if (e["event"] == kind && e.value("id", Json()) == id) out.push_back(e);
  return out;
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

TEST(SayFromRest, AfterAnInterrupt) {
  // The cut's keep_from (the lip window of its tick) passed: from rest again.
  expect_from_rest({{50, kSay}, {120, kInterrupt}, {170, kHello}}, 170, "h", 500);
}

TEST(SayFromRest, NotWithinAnInterruptsLipWindow) {
  // Just after an interrupt the say waits for the cut's keep_from (what the
  // cut drops lies before it), as speech waits for the lip window.
  const Played r = run({{50, kSay}, {120, kInterrupt}, {125, kHello}}, 0, 500);
  ASSERT_FALSE(of(r, "word", "h").empty());
  EXPECT_GE(of(r, "word", "h")[0]["tick"].get<Tick>(), 120 + 42);
}

// A say from rest without an emotion, on a face quiet for a second or more
// (no speech, nothing a request moved near the lips): it starts behind the
// engine's head, at the tick after the one it emits next (placement −
// lookahead + 1; its first sound espeak-ng's lead-in later), not at the
// placement; the lips ramp in from
// there as from the placement, with the head on time or 3 ticks short
// (a live session's head; a replay's is on time). Session::speech_lead.
const std::string kPlain = R"({"type":"say","id":"p","text":"Hello there."})";

void expect_behind(const std::vector<std::pair<Tick, std::string>>& lines, Tick placed, Tick end) {
  for (const Tick lag : {Tick{0}, Tick{3}}) {
    const Played r = run(lines, lag, end);
    const std::vector<Json> words = of(r, "word", "p");
    ASSERT_FALSE(words.empty());
    const Tick first = words[0]["tick"].get<Tick>();
    // The lookahead at 100 Hz: 30 ticks; then espeak-ng's lead-in (5
    // ticks; the word's tick its first sound's start rounded).
    EXPECT_GE(first, placed - 30 + 1 + 4) << "lag " << lag;
    EXPECT_LE(first, placed - 30 + 1 + 6) << "lag " << lag;
    Tick moving = -1;
    for (Tick k = placed - 80; k < end && moving < 0; ++k)
      if (r.lips[static_cast<std::size_t>(k)] > kRest) moving = k;
    EXPECT_GE(moving, first);
    EXPECT_LE(moving, first + 2);
    EXPECT_LE(largest_lip_step(r, placed - 80, end), kStep);
  }
}

TEST(SayFromRest, BehindTheHeadOnAQuietFace) { expect_behind({{300, kPlain}}, 300, 600); }

TEST(SayFromRest, BehindTheHeadASecondAfterAnInterrupt) {
  expect_behind({{50, kSay}, {120, kInterrupt}, {400, kPlain}}, 400, 700);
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
// .AfterAMovementNearTheLips). Here the release of the say's signals (to
// tick 155) is what holds it: from 271 on.
TEST(SayFromRest, BehindTheHead1point6SecondsAfterAnInterrupt) {
  expect_behind({{50, kSay}, {120, kInterrupt}, {280, kPlain}}, 280, 580);
}

TEST(SayFromRest, AtThePlacementSoonAfterSpeechOrAnEmotion) {
  // Within a second of an interrupt's lip window, or with a smile queued
  // by a markup request: placed as before (the first sound 5 ticks on).
  const std::string smile = R"({"type":"markup","markup":"<EMOTIONDISPLAY time=\"0\" duration=\"1\" happiness=\"0.8\"/>"})";
  for (const auto& lines : {std::vector<std::pair<Tick, std::string>>{{50, kSay}, {120, kInterrupt}, {200, kPlain}},
                            std::vector<std::pair<Tick, std::string>>{{100, smile}, {300, kPlain}}}) {
    const Played r = run(lines, 0, 700);
    const std::vector<Json> words = of(r, "word", "p");
    ASSERT_FALSE(words.empty());
    EXPECT_GE(words[0]["tick"].get<Tick>(), lines.back().first);
  }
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

}  // namespace
}  // namespace mien::live
