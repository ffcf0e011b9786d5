// The tick loop every board shares (DESIGN.md "The tick loop is the seam
// every board shares"). Three entry points, one job each:
//
//   run_to_end  steps the engine from tick 0 to last_tick as fast as it can
//               and hands every frame to the sink (files, hashes, tests);
//   rehearse    only checks that the plan fits (EngineCore::rehearse_step):
//               no frames, no sink;
//   run_paced   real time: produces ahead while the frame ring has room and
//               presents one frame per output tick from the HAL clock;
//   run_just_in_time  the same output, but each frame computed just before
//               its deadline (the live server: what was queued until then
//               shows at once, not a ring of frames later).
//
// Pacing policy (run_paced), the same on every board:
//  * Output tick k is due at start + k/tick_hz (OutputPacer), start being the
//    clock when the ring has been primed. Lateness never shifts later ticks.
//  * The sink gets exactly one write per output tick, ticks 0..last_tick, in
//    order (Frame::tick = the output tick). Its values are the newest frame
//    the engine has produced for a tick <= k: normally frame k itself; when
//    the producer is late, an older one — the last frame written again
//    (repeated_frames: nothing new was ready) or a frame written after its
//    own tick (late_frames). Frames superseded before they could be written
//    (several became ready for one output tick) are dropped_frames. The
//    output never waits for the producer, so it stays aligned with the
//    clock (and with audio started at start), and it catches up to frame k
//    as soon as the producer does.
//  * A tick written at or after the next tick's deadline is a deadline miss
//    (the consumer fell behind: a slow sink, a long step); the ticks after
//    it are written as soon as they are due, catching up without drift.
//  * Between deadlines the loop steps the engine one tick at a time while
//    the ring has room, checking the clock after each step, and waits on
//    the clock when the ring is full or the plan is done.
//  * run_just_in_time steps the engine for frame j only from j's deadline
//    less the budget (ComputeBudget: a high percentile of the recent times
//    from that wake target to the frame being ready, plus a margin), and
//    feeds it what the source holds then; between, it waits on the clock.
//    A producer late (a step past the deadline, a starved thread) shows as
//    in run_paced, and raises the budget of the frames after it. The
//    frames are the same whatever the budget: only the wall time of each
//    step moves, and the source alone decides what each tick is fed.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mien/engine/engine.hpp"
#include "mien/firmware/compute_budget.hpp"
#include "mien/firmware/feeder.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/hal/clock.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::firmware {

struct RunResult {
  Status status = Status::ok;
  std::size_t failed_index = 0;    // what the engine refused: an index into the movements,
  bool failed_on_segment = false;  // or into the segments when this is set
  bool sink_failed = false;
  Tick frames = 0;  // frames written (run_to_end, run_paced) or ticks rehearsed
};

struct PaceStats {
  std::uint32_t ticks = 0;             // output ticks written
  std::uint32_t deadline_misses = 0;   // written at or after the next tick's deadline
  std::uint32_t repeated_frames = 0;   // producer late, nothing new ready: the last frame written again
  std::uint32_t late_frames = 0;       // producer late: a frame written after its own tick
  std::uint32_t dropped_frames = 0;    // produced but never written (superseded by a newer one)
  std::uint32_t worst_lateness_us = 0; // the latest write after its deadline, µs
  std::uint32_t worst_step_us = 0;     // the longest feed + engine step, µs (clock resolution)
};

struct PacedResult {
  RunResult run;
  PaceStats pace;
};

// The engine must be configured; ticks 0..last_tick.
RunResult run_to_end(EngineCore& engine, PlanSource& source, Tick last_tick, hal::FrameSink& sink);
// Afterwards the engine needs configure() again before it steps (EngineCore::rehearse_step).
RunResult rehearse(EngineCore& engine, PlanSource& source, Tick last_tick);
// Output rate: the engine's tick_hz.
PacedResult run_paced(EngineCore& engine, PlanSource& source, Tick last_tick, hal::FrameSink& sink, hal::Clock& clock);
// The budget adapts as it runs (its last value stays in it).
PacedResult run_just_in_time(EngineCore& engine, PlanSource& source, Tick last_tick, hal::FrameSink& sink,
                             hal::Clock& clock, ComputeBudget& budget);

}  // namespace mien::firmware
