#include "mien/firmware/tick_loop.hpp"

#include "mien/firmware/pacer.hpp"

namespace mien::firmware {
namespace {

// Feeds and steps the engine one tick at a time; records the first failure.
class Producer {
 public:
  Producer(EngineCore& engine, PlanSource& source, Tick last_tick, RunResult& result)
      : engine_(engine), feeder_(source), last_tick_(last_tick), result_(result) {}

  // Every frame up to last_tick has been produced.
  bool done() const { return engine_.next_emit_tick() > last_tick_; }
  bool has_room() const { return !engine_.frames().full(); }

  // false: the engine refused something (result_ says what).
  bool step() { return admit() && record(engine_.step()); }
  bool rehearse_step() { return admit() && record(engine_.rehearse_step()); }

 private:
  bool admit() {
    const FeedResult f = feeder_.admit(engine_);
    if (ok(f.status)) return true;
    result_.status = f.status;
    result_.failed_index = f.failed_index;
    result_.failed_on_segment = f.failed_on_segment;
    return false;
  }
  bool record(Status s) {
    result_.status = s;
    return ok(s);
  }

  EngineCore& engine_;
  Feeder feeder_;
  Tick last_tick_;
  RunResult& result_;
};

// Drains the ring into the sink; false if the sink failed.
bool drain(RingBufferBase<Frame>& ring, hal::FrameSink& sink, RunResult& r) {
  Frame frame;
  while (!ring.empty() && ring.pop(frame)) {
    if (!sink.write(frame)) {
      r.sink_failed = true;
      return false;
    }
    ++r.frames;
  }
  return true;
}

std::uint32_t elapsed_us(std::uint32_t from, std::uint32_t to) { return to - from; }  // wrap-safe

}  // namespace

RunResult run_to_end(EngineCore& engine, PlanSource& source, Tick last_tick, hal::FrameSink& sink) {
  RunResult r;
  Producer producer(engine, source, last_tick, r);
  while (!producer.done()) {
    while (!producer.done() && producer.has_room())
      if (!producer.step()) return r;
    if (!drain(engine.frames(), sink, r)) return r;
  }
  drain(engine.frames(), sink, r);
  return r;
}

RunResult rehearse(EngineCore& engine, PlanSource& source, Tick last_tick) {
  RunResult r;
  Producer producer(engine, source, last_tick, r);
  while (!producer.done())
    if (!producer.rehearse_step()) return r;
  r.frames = last_tick + 1;
  return r;
}

namespace {

// Writes one output tick: the newest frame the engine has produced for a
// tick <= k, frames ahead of k staying in the ring (tick_loop.hpp's policy).
class Presenter {
 public:
  Presenter(RingBufferBase<Frame>& ring, hal::FrameSink& sink, PacedResult& out) : ring_(ring), sink_(sink), out_(out) {}

  // false: the sink failed.
  bool present(Tick k, std::uint32_t now, const OutputPacer& pacer) {
    PaceStats& stats = out_.pace;
    const auto lateness = static_cast<std::uint32_t>(pacer.lateness_us(now));
    if (lateness > stats.worst_lateness_us) stats.worst_lateness_us = lateness;
    if (static_cast<std::int32_t>(now - pacer.next_deadline_us()) >= 0) ++stats.deadline_misses;
    std::uint32_t taken = 0;
    Frame frame;
    while (next_in_ring_ <= k && !ring_.empty() && ring_.pop(frame)) {
      ++next_in_ring_;
      ++taken;
    }
    if (taken == 0) {
      ++stats.repeated_frames;
    } else {
      stats.dropped_frames += taken - 1;
      if (frame.tick < k) ++stats.late_frames;
      shown_.value = frame.value;
    }
    shown_.tick = k;
    if (!sink_.write(shown_)) {
      out_.run.sink_failed = true;
      return false;
    }
    ++out_.run.frames;
    ++stats.ticks;
    return true;
  }

 private:
  RingBufferBase<Frame>& ring_;
  hal::FrameSink& sink_;
  PacedResult& out_;
  Frame shown_{};          // the neutral face until frame 0 exists
  Tick next_in_ring_ = 0;  // the ring holds frames next_in_ring_, next_in_ring_ + 1, ... (consecutive)
};

void note_step(PaceStats& stats, std::uint32_t from, std::uint32_t to) {
  const std::uint32_t step_us = elapsed_us(from, to);
  if (step_us > stats.worst_step_us) stats.worst_step_us = step_us;
}

}  // namespace

PacedResult run_paced(EngineCore& engine, PlanSource& source, Tick last_tick, hal::FrameSink& sink, hal::Clock& clock) {
  PacedResult out;
  Producer producer(engine, source, last_tick, out.run);
  Presenter presenter(engine.frames(), sink, out);

  // Prime: the ring full (or the plan done) before the first deadline.
  while (!producer.done() && producer.has_room())
    if (!producer.step()) return out;

  OutputPacer pacer(clock.now_us(), engine.config().tick_hz);
  for (Tick k = 0; k <= last_tick; ++k, pacer.advance()) {
    // Produce ahead until tick k is due.
    for (std::uint32_t now = clock.now_us(); pacer.lateness_us(now) < 0; now = clock.now_us()) {
      if (producer.done() || !producer.has_room()) {
        clock.wait_until_us(pacer.deadline_us());
        continue;
      }
      if (!producer.step()) return out;
      note_step(out.pace, now, clock.now_us());
    }
    if (!presenter.present(k, clock.now_us(), pacer)) return out;
  }
  return out;
}

PacedResult run_just_in_time(EngineCore& engine, PlanSource& source, Tick last_tick, hal::FrameSink& sink,
                             hal::Clock& clock, ComputeBudget& budget) {
  PacedResult out;
  Producer producer(engine, source, last_tick, out.run);
  Presenter presenter(engine.frames(), sink, out);
  // The head's first lookahead ticks emit no frame: fed at once.
  while (!producer.done() && engine.next_emit_tick() < 0)
    if (!producer.step()) return out;
  // Frame 0 is due one budget from now: it is computed at once.
  const std::uint32_t start = clock.now_us() + budget.us();
  OutputPacer pacer(start, engine.config().tick_hz);  // output tick k
  OutputPacer due(start, engine.config().tick_hz);    // the next frame to compute, engine.next_emit_tick()
  for (Tick k = 0; k <= last_tick; ++k, pacer.advance()) {
    for (std::uint32_t now = clock.now_us(); pacer.lateness_us(now) < 0; now = clock.now_us()) {
      const std::uint32_t wake = due.deadline_us() - budget.us();
      const bool idle = producer.done() || !producer.has_room();
      if (idle || static_cast<std::int32_t>(now - wake) < 0) {
        // The earlier of the next wake target and tick k's deadline.
        const bool wake_first = !idle && static_cast<std::int32_t>(wake - pacer.deadline_us()) < 0;
        clock.wait_until_us(wake_first ? wake : pacer.deadline_us());
        continue;
      }
      if (!producer.step()) return out;
      const std::uint32_t ready = clock.now_us();
      note_step(out.pace, now, ready);
      budget.record(elapsed_us(wake, ready));
      due.advance();
    }
    if (!presenter.present(k, clock.now_us(), pacer)) return out;
  }
  return out;
}

}  // namespace mien::firmware
