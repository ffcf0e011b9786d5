#pragma once
// Where a live session places what it queues, and the fence that keeps the
// tick thread from running past a placement before its items are queued
// (docs/live.md, "Latency").
//
// A margin alone cannot make placement safe: the session thread reads the
// head, places at head + margin, composes, and pushes; a descheduled session
// thread (a loaded machine) may let the tick thread's head pass the placed
// tick first, and the engine then refuses or drops what arrives. The fence
// closes that race: the session publishes the tick it places at, and the
// tick side does not feed that tick while the fence stands. The session
// places at the first head the tick side has not claimed, so the tick side
// reaches the fence whenever its next wake-up (run_just_in_time: a compute
// budget before the frame's deadline) falls between the session's placing
// and its commit; it then waits that commit (tens of µs), and the adaptive
// budget covers the wait like any slow step.
#include <atomic>
#include <chrono>
#include <cstdint>

#include "mien/firmware/live_plan_source.hpp"

namespace mien::live {

// Ticks between the head the session reads (FencedSource::head: the head
// the tick side feeds now or fed last, published before its fence check)
// and the first tick it may place a request at: the first head not yet
// claimed, so no margin beyond it. The session cannot place at the head it
// reads: the tick side may have checked the fence for that head just before
// the session set it, and be feeding it. A head it reads as less than its
// placement has not been claimed: the tick side publishes a head before
// checking the fence, both sequentially consistent, so it will see the
// fence there and wait for the session's commit.
inline constexpr Tick kHandOverTicks = 1;

// The live plan source as the tick thread sees it, behind the fence. Each
// peek publishes the head it is about to feed, then waits while a
// placement at or before that head stands (sequentially consistent on both
// sides, the Dekker pattern: the session stores the fence then loads the
// head, the tick side stores the head then loads the fence, so either the
// session sees the head at or past its placement and places later, or the
// tick side sees the fence and waits). Between steps the published head
// stays the one fed last: run_just_in_time publishes the next one only
// when it wakes to compute its frame.
class FencedSource final : public firmware::PlanSource {
 public:
  // The longest the tick side waits for one placement: a session thread
  // stalled beyond it gives way to the output (that fence is then passed
  // without waiting again), and what it then queues late is dropped and
  // counted by the source (late_movements, late_segments).
  static constexpr std::chrono::milliseconds kMaxHold{500};

  FencedSource(firmware::LivePlanSource& inner, const EngineCore& engine,
               std::chrono::steady_clock::duration max_hold = kMaxHold)
      : inner_(&inner), engine_(&engine), max_hold_(max_hold) {}

  const MovementSpec* peek_movement() override;
  void take_movement() override { inner_->take_movement(); }
  const LipSegment* peek_segment() override;
  void take_segment() override { inner_->take_segment(); }
  const SpeechCut* peek_cut() override;
  void take_cut() override { inner_->take_cut(); }

  // The session's side: the fence at `tick` (the tick side feeds no head
  // at or beyond it), then lifted once the items placed there are queued.
  void hold_at(Tick tick) { fence_.store(tick, std::memory_order_seq_cst); }
  void lift() { fence_.store(kLifted, std::memory_order_seq_cst); }
  // The head the tick side feeds now, is waiting to feed, or fed last.
  Tick head() const { return head_.load(std::memory_order_seq_cst); }

  // How often the tick side waited at the fence, the longest wait, and the
  // waits that ran out (kMaxHold).
  struct Counters {
    std::uint32_t waits = 0;
    std::uint32_t timeouts = 0;
    std::uint32_t worst_wait_us = 0;
  };
  Counters counters() const;

 private:
  static constexpr Tick kLifted = -1;
  void wait_at_fence();
  firmware::LivePlanSource* inner_;
  const EngineCore* engine_;
  std::chrono::steady_clock::duration max_hold_;
  std::atomic<Tick> fence_{kLifted};
  Tick given_up_ = kLifted;  // the fence a wait ran out at (the tick side's own)
  std::atomic<Tick> head_{0};
  std::atomic<std::uint32_t> waits_{0}, timeouts_{0}, worst_wait_us_{0};
};

// The session's `now`: robust to a starved tick thread and a starved
// session thread. The head the tick side publishes is stale while the tick
// thread is descheduled, and the tick loop then catches up in a burst; the
// clock's head (the output tick due now plus the lookahead: the head of the
// next frame computed just in time) bounds where it catches up to, so
// placing after the greater of the two is normally never late for the tick
// side, and the fence makes it never late at all. The margin: the hand-over
// (the next head after the one read), plus the longest recent gap between
// two rounds of the session loop (decaying, at most the lookahead); never
// earlier than the tick placed last. Only the tick placed is
// recorded, so a replay is exact whatever the margin was.
class Placement {
 public:
  Placement(FencedSource& source, std::uint16_t hz, Tick ahead)
      : source_(&source), hz_(hz), ahead_(ahead), start_(Steady::now()), last_(start_) {}
  // The tick to place at, with the fence standing there until lift().
  // Never earlier than the last: a margin that shrinks again must not
  // place a request before the one placed just before it.
  Tick now();
  // Once what was placed is queued (the session pumped its outbox).
  void lift() { source_->lift(); }
  // Each round of the session loop.
  void round();
  // The tick the pacer is due to show now (frame 0 at start_).
  Tick shown() const { return ticks(Steady::now() - start_); }

 private:
  using Steady = std::chrono::steady_clock;
  Tick margin() const { return kHandOverTicks + std::min(ahead_, ticks(worst_)); }
  Tick ticks(Steady::duration d) const {
    return static_cast<Tick>(std::chrono::duration_cast<std::chrono::microseconds>(d).count() * hz_ / 1000000);
  }
  FencedSource* source_;
  std::uint16_t hz_;
  Tick ahead_;  // the lookahead: the head of the frame due now
  Steady::time_point start_, last_;
  // The longest round seen, decaying by half the time since: the placement
  // then still moves forward (0.5 tick a tick) as it shrinks, and a stall
  // of the whole machine (~95 ms, a few times a minute on the shared VM)
  // delays the requests of the next ~0.2 s, not of the next second.
  Steady::duration worst_{};
  Tick placed_ = 0;
};

}  // namespace mien::live
