#include "mien/live/board_output.hpp"

namespace mien::live {

BoardOutput::BoardOutput(hal::FrameSink& sink) : sink_(sink), thread_([this] { run(); }) {}

BoardOutput::~BoardOutput() { finish(); }

void BoardOutput::offer(const Frame& frame) {
  if (!ring_.push(frame)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  offered_.fetch_add(1, std::memory_order_release);
  offered_.notify_one();
}

void BoardOutput::finish() {
  if (!thread_.joinable()) return;
  done_.store(true, std::memory_order_release);
  offered_.fetch_add(1, std::memory_order_release);
  offered_.notify_one();
  thread_.join();
}

// Waits for frames (a futex wait on the offer count), writes them in order.
// After a refusal the frames are taken and not written.
void BoardOutput::run() {
  for (;;) {
    const std::uint32_t seen = offered_.load(std::memory_order_acquire);
    for (Frame f; !ring_.empty() && ring_.pop(f);) {
      if (stopped()) continue;
      if (sink_.write(f)) written_.fetch_add(1, std::memory_order_relaxed);
      else stopped_.store(true, std::memory_order_release);
    }
    if (done_.load(std::memory_order_acquire) && ring_.empty()) return;
    offered_.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace mien::live
