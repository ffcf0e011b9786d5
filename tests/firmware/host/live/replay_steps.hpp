// A live session stepped as `mien serve --replay` steps one: the idle life
// planned whenever it is due, each line handled when the head reaches its
// tick, frames into memory. The live tests that judge frames use it.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/live_plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "mien/live/session.hpp"

namespace mien::live::test {

using TestEngine = Engine<kDefaultSlotsPerChannel, firmware::kAppLookaheadCapacity, 4, firmware::kAppSegmentCapacity>;

struct Played {
  std::vector<Frame> frames;
  std::vector<Json> events;
};

// lines: (tick, request) in order, the idle life on (seed), replayed to
// `end` at tick_hz. No item may reach the engine late.
inline Played run(const std::vector<std::pair<Tick, std::string>>& lines, Tick end, std::uint64_t seed = 0,
                  bool idle = true, std::uint16_t tick_hz = 100) {
  auto engine = std::make_unique<TestEngine>();
  SessionOptions o;
  o.engine.seed = seed;
  o.engine.tick_hz = tick_hz;
  o.idle_life = idle;
  EXPECT_TRUE(ok(engine->configure(o.engine)));
  o.slots_per_channel = engine->slots_per_channel();
  o.lookahead_ticks = engine->lookahead_ticks();
  o.conflicting_params = engine->conflicting_params();
  auto source = std::make_unique<firmware::LivePlanSource>(*engine);
  Played r;
  const auto radius = static_cast<std::int32_t>(engine->lip_horizon() - lip_time(engine->next_head_tick()));
  Session session(o, radius, *source, [&](const Json& e, std::size_t) { r.events.push_back(e); });
  hal::MemoryFrameSink sink;
  const Tick lookahead = engine->lookahead_ticks();
  // To the frame `last_frame`, the idle life planned when due (at the
  // head + 1, as serve's placement would place it).
  const auto advance = [&](Tick last_frame) {
    while (engine->next_emit_tick() <= last_frame) {
      const Tick now = engine->next_emit_tick() + lookahead + 1;
      if (session.idle_due(now)) session.plan_idle(now);
      session.pump();
      const firmware::RunResult res = firmware::run_to_end(*engine, *source, engine->next_emit_tick(), sink);
      EXPECT_TRUE(ok(res.status)) << status_name(res.status);
      if (!ok(res.status)) return;
      session.shown(engine->next_emit_tick() - 1);
    }
  };
  for (const auto& [t, line] : lines) {
    advance(t - lookahead - 1);
    session.handle_line(line, [t = t] { return t; }, [t = t, d = o.output_delay_ticks()] { return t - d; });
  }
  advance(end);
  const firmware::LiveCounters c = source->counters();
  EXPECT_EQ(c.late_movements + c.late_segments + c.late_cancels + c.late_cuts, 0u);
  r.frames = std::move(sink.frames);
  return r;
}

}  // namespace mien::live::test
