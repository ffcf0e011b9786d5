// Real-time pacing for `mien stream`: the one small place that decides when a
// frame goes out (to be replaced by firmware/target/loop's run_paced, the one paced loop). Frames
// come from compose::play() at the script's tick rate; this presents them at
// the board's rate (sample and hold: the latest engine frame at or before
// each board tick) on a hal::Clock, and stops when asked (Ctrl-C).
#pragma once
#include <atomic>
#include <cstdint>

#include "mien/hal/clock.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::cli {

// Simulated time for capture runs: waiting jumps to the deadline, so a
// minute of frames is captured in milliseconds (`--realtime` uses the
// steady clock instead).
class SimulatedClock final : public hal::Clock {
 public:
  std::uint32_t now_us() override { return now_; }
  void wait_until_us(std::uint32_t deadline_us) override {
    if (static_cast<std::int32_t>(deadline_us - now_) > 0) now_ = deadline_us;
  }

 private:
  std::uint32_t now_ = 0;
};

class PacedSink final : public hal::FrameSink {
 public:
  PacedSink(hal::FrameSink& inner, hal::Clock& clock, unsigned engine_hz, unsigned board_hz,
            const std::atomic<bool>& stop)
      : inner_(inner), clock_(clock), engine_hz_(engine_hz), board_hz_(board_hz), stop_(stop) {}

  bool write(const Frame& frame) override {
    if (stop_.load()) return false;
    // Board tick k shows the engine frame at floor(k * engine_hz / board_hz).
    const auto due = static_cast<std::int64_t>(next_board_tick_) * engine_hz_ / board_hz_;
    if (frame.tick < due) return true;  // between board ticks: not shown
    if (!started_) {
      start_us_ = clock_.now_us();
      started_ = true;
    }
    const auto offset_us = static_cast<std::uint32_t>(static_cast<std::uint64_t>(next_board_tick_) * 1000000u / board_hz_);
    clock_.wait_until_us(start_us_ + offset_us);
    ++next_board_tick_;
    // Engine frames that fall behind several board ticks (engine slower than the board) catch up here.
    while (static_cast<std::int64_t>(next_board_tick_) * engine_hz_ / board_hz_ <= frame.tick) ++next_board_tick_;
    if (stop_.load()) return false;
    ++presented_;
    return inner_.write(frame);
  }
  std::uint64_t presented() const { return presented_; }

 private:
  hal::FrameSink& inner_;
  hal::Clock& clock_;
  unsigned engine_hz_, board_hz_;
  const std::atomic<bool>& stop_;
  bool started_ = false;
  std::uint32_t start_us_ = 0;
  std::uint64_t next_board_tick_ = 0;
  std::uint64_t presented_ = 0;
};

}  // namespace mien::cli
