// A live Session on the live plan source, stepped as `mien serve --replay`
// steps it, with the head at each line's tick when it is handled (as a
// replay) or some ticks short of it (as live, where the tick thread is
// behind the placement): the harness of the speech tests (interrupt_test,
// say_from_rest_test). "clause" lines are serve's recorded next_clause calls.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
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

namespace mien::live::speech_test {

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
inline Played run(const std::vector<std::pair<Tick, std::string>>& lines, Tick lag, Tick end,
                  Resolution resolution = Resolution::graded) {
  auto engine = std::make_unique<TestEngine>();
  SessionOptions o;
  o.idle_life = false;
  o.engine.resolution = resolution;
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

inline constexpr q14 kRest = 164;   // 0.01
inline constexpr q14 kStep = 3277;  // 0.2
inline const std::string kSay = R"({"type":"say","id":"a","text":"Hello there, how are you today? I am very well indeed."})";
inline const std::string kInterrupt = R"({"type":"interrupt","id":"i"})";

// The largest step of any lip parameter of the frames over [from, to).
inline q14 largest_lip_step(const Played& r, Tick from, Tick to) {
  q14 most = 0;
  for (Tick k = std::max<Tick>(from, 1); k < to && k < static_cast<Tick>(r.frames.size()); ++k)
    for (std::size_t g = 0; g < kLipParamCount; ++g)
      for (std::uint64_t m = kLipParamMask[g]; m != 0; m &= m - 1) {
        const auto p = static_cast<std::size_t>(__builtin_ctzll(m));
        most = std::max<q14>(most, std::abs(r.frames[static_cast<std::size_t>(k)].value[p] - r.frames[static_cast<std::size_t>(k - 1)].value[p]));
      }
  return most;
}

inline q14 lips_after(const Played& r, Tick from, Tick to) {
  q14 most = 0;
  for (Tick k = from; k < to && k < static_cast<Tick>(r.lips.size()); ++k) most = std::max(most, r.lips[static_cast<std::size_t>(k)]);
  return most;
}

inline bool same_frames(const Played& a, const Played& b) {
  if (a.frames.size() != b.frames.size()) return false;
  for (std::size_t i = 0; i < a.frames.size(); ++i)
    if (a.frames[i].tick != b.frames[i].tick || a.frames[i].value != b.frames[i].value) return false;
  return true;
}

// Speech from timed marks (Polly's form), deterministic where espeak-ng's
// word times move by a millisecond from one synthesis to the next in a
// process: 15 words of 4 visemes 70 ms apart, a 300 ms pause after every
// 5th; the audio starts 0.8 s after its audio_started (tick 95 for 51).
inline std::string marks_line(const std::string& id) {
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

inline std::string audio_started(const std::string& id) {
  return R"({"type":"audio_started","marks":")" + id + R"(","time":1.8,"clock":1.0})";
}

inline std::vector<std::pair<Tick, std::string>> speech(std::vector<std::pair<Tick, std::string>> more = {}) {
  std::vector<std::pair<Tick, std::string>> lines = {{50, marks_line("a")}, {51, audio_started("a")}};
  lines.insert(lines.end(), more.begin(), more.end());
  return lines;
}

inline std::vector<Json> of(const Played& r, const std::string& kind, const std::string& id = "a") {
  std::vector<Json> out;
  for (const Json& e : r.events)
    if (e["event"] == kind && e.value("id", Json()) == id) out.push_back(e);
  return out;
}

}  // namespace mien::live::speech_test
