// The tick loop every board shares: feeds a plan's movements to the engine
// just before its lookahead head reaches them, steps the engine, and drains
// the frame ring into a sink. No heap; the plan is any array of
// MovementSpec sorted by start (a static table on a bare-metal board).
#pragma once
#include <cstddef>

#include "mien/engine/engine.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::firmware {

struct RunResult {
  Status status = Status::ok;
  std::size_t failed_movement = 0;  // index into the plan when add_movement failed
  bool sink_failed = false;
  Tick frames = 0;  // frames written
};

// Runs ticks 0..last_tick inclusive. The engine must be configured.
inline RunResult run_plan(EngineCore& engine, const MovementSpec* plan, std::size_t count, Tick last_tick,
                          hal::FrameSink* sink) {
  RunResult r;
  std::size_t next = 0;
  Frame frame;
  while (engine.next_emit_tick() <= last_tick) {
    while (next < count && plan[next].start <= engine.next_head_tick()) {
      const Status s = engine.add_movement(plan[next]);
      if (!ok(s)) {
        r.status = s;
        r.failed_movement = next;
        return r;
      }
      ++next;
    }
    const Status s = engine.step();
    if (!ok(s)) {
      r.status = s;
      return r;
    }
    while (!engine.frames().empty()) {
      if (!engine.frames().pop(frame)) break;
      if (sink != nullptr && !sink->write(frame)) {
        r.sink_failed = true;
        return r;
      }
      ++r.frames;
    }
  }
  return r;
}

}  // namespace mien::firmware
