// The board's sink of a live session (mien serve --board): the sim window or
// a rig (open_rig), written on a thread of its own so the tick thread never
// waits for it. The tick thread offers each frame it shows to a lock-free
// ring of kBoardRingFrames; a full ring (a sink slower than the ticks: a
// window drawing slowly, a serial port stalled, a HID device reconnecting)
// drops the frame and counts it, and the sink sees the newest frames once
// it catches up. A sink that refuses a frame (the window closed, Ctrl-C on a
// rig, a fatal device fault) stops the output: stopped() tells the session
// to end.
#pragma once
#include <atomic>
#include <cstdint>
#include <thread>

#include "mien/engine/frame.hpp"
#include "mien/engine/ring.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::live {

constexpr std::size_t kBoardRingFrames = 256;  // 2.56 s at 100 Hz

class BoardOutput {
 public:
  explicit BoardOutput(hal::FrameSink& sink);
  ~BoardOutput();
  BoardOutput(const BoardOutput&) = delete;
  BoardOutput& operator=(const BoardOutput&) = delete;

  // The tick thread: never blocks (a wake-up of the output thread at most).
  void offer(const Frame& frame);
  // Writes what is offered, then ends the thread.
  void finish();
  bool stopped() const { return stopped_.load(std::memory_order_acquire); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }

 private:
  void run();
  hal::FrameSink& sink_;
  RingBuffer<Frame, kBoardRingFrames> ring_{};
  std::atomic<std::uint32_t> offered_{0};
  std::atomic<bool> done_{false}, stopped_{false};
  std::atomic<std::uint64_t> dropped_{0}, written_{0};
  std::thread thread_;
};

}  // namespace mien::live
