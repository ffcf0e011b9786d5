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
  std::size_t failed_index = 0;   // what failed to be added: an index into the movements,
  bool failed_on_segment = false;  // or into the segments when this is set
  bool sink_failed = false;
  Tick frames = 0;  // frames written
};

// A plan: movements sorted by start, phoneme segments in time order.
struct PlanView {
  const MovementSpec* movements = nullptr;
  std::size_t movement_count = 0;
  const LipSegment* segments = nullptr;
  std::size_t segment_count = 0;
};

// Runs ticks 0..last_tick inclusive. The engine must be configured.
// rehearse: only check that the plan fits (EngineCore::rehearse_step), no frames.
inline RunResult run_plan(EngineCore& engine, const PlanView& plan, Tick last_tick, hal::FrameSink* sink,
                          bool rehearse = false) {
  RunResult r;
  std::size_t next = 0;
  std::size_t next_segment = 0;
  Frame frame;
  while (engine.next_emit_tick() <= last_tick) {
    while (next_segment < plan.segment_count && plan.segments[next_segment].start <= engine.lip_horizon()) {
      const Status s = engine.add_segment(plan.segments[next_segment]);
      if (!ok(s)) {
        r.status = s;
        r.failed_index = next_segment;
        r.failed_on_segment = true;
        return r;
      }
      ++next_segment;
    }
    while (next < plan.movement_count && plan.movements[next].start <= engine.next_head_tick()) {
      const Status s = engine.add_movement(plan.movements[next]);
      if (!ok(s)) {
        r.status = s;
        r.failed_index = next;
        return r;
      }
      ++next;
    }
    const Status s = rehearse ? engine.rehearse_step() : engine.step();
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

// Movements only.
inline RunResult run_plan(EngineCore& engine, const MovementSpec* plan, std::size_t count, Tick last_tick,
                          hal::FrameSink* sink) {
  return run_plan(engine, PlanView{plan, count, nullptr, 0}, last_tick, sink);
}

}  // namespace mien::firmware
