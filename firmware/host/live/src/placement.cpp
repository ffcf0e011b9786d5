#include "mien/live/placement.hpp"

#include <algorithm>
#include <thread>

namespace mien::live {

FencedSource::Counters FencedSource::counters() const {
  Counters c;
  c.waits = waits_.load(std::memory_order_relaxed);
  c.timeouts = timeouts_.load(std::memory_order_relaxed);
  c.worst_wait_us = worst_wait_us_.load(std::memory_order_relaxed);
  return c;
}

// Polled every 100 µs: the wait is the exception (a session thread held up
// past its margin), and the output shows the frame ring meanwhile.
void FencedSource::wait_at_fence() {
  const Tick head = engine_->next_head_tick();
  head_.store(head, std::memory_order_seq_cst);
  const auto stands = [&] {
    const Tick f = fence_.load(std::memory_order_seq_cst);
    return f != kLifted && f <= head && f != given_up_;
  };
  if (!stands()) return;
  using Steady = std::chrono::steady_clock;
  const auto start = Steady::now();
  waits_.fetch_add(1, std::memory_order_relaxed);
  while (stands()) {
    if (Steady::now() - start >= max_hold_) {
      timeouts_.fetch_add(1, std::memory_order_relaxed);
      given_up_ = fence_.load(std::memory_order_seq_cst);
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  const auto us = static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(Steady::now() - start).count());
  if (us > worst_wait_us_.load(std::memory_order_relaxed)) worst_wait_us_.store(us, std::memory_order_relaxed);
}

const MovementSpec* FencedSource::peek_movement() {
  wait_at_fence();
  return inner_->peek_movement();
}

const LipSegment* FencedSource::peek_segment() {
  wait_at_fence();
  return inner_->peek_segment();
}

const SpeechCut* FencedSource::peek_cut() {
  wait_at_fence();
  return inner_->peek_cut();
}

// The fence first, then the head read again: a tick side that fed `at`
// before it saw the fence shows here, and the placement moves behind it.
Tick Placement::now() {
  const Tick clock_head = shown() + ahead_;
  Tick at = std::max(placed_, std::max(source_->head(), clock_head) + margin());
  source_->hold_at(at);
  for (Tick head = source_->head(); head >= at; head = source_->head()) {
    at = head + margin();
    source_->hold_at(at);
  }
  placed_ = at;
  return at;
}

void Placement::round() {
  const auto t = Steady::now();
  const auto gap = t - last_;
  worst_ = std::max(worst_ > gap / 2 ? worst_ - gap / 2 : Steady::duration::zero(), gap);
  last_ = t;
}

}  // namespace mien::live
