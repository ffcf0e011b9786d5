#include "mien/rig/hid_writer.hpp"

#include <chrono>

namespace mien::rig {

HidWriter::HidWriter(HidLink& link, LinkLog& log, bool threaded) : link_(link), log_(log), threaded_(threaded) {
  if (threaded_) thread_ = std::thread([this] { run(); });
}

HidWriter::~HidWriter() {
  if (!thread_.joinable()) return;
  bool in_write = false;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    in_write = busy_;
  }
  cv_.notify_all();
  // Idle: it sees stop_ and returns. Stuck in a write (see stuck()): joining
  // would hang until the kernel's timeout, so it is left behind.
  if (in_write) thread_.detach();
  else thread_.join();
}

void HidWriter::poll() {
  if (!threaded_) link_.ensure_connected();
}

void HidWriter::submit(const std::vector<std::uint16_t>& channel_values, std::uint32_t tick, std::uint32_t generation) {
  if (!threaded_) {
    link_.send_frame(channel_values, tick, generation);
    return;
  }
  std::lock_guard lock(mutex_);
  if (has_pending_) {  // the writer has not taken the last one: it is stuck in a write
    ++dropped_;
    ++dropped_this_stall_;
    if (!stalled_) {
      stalled_ = true;
      log_.line("mien: HID write stalled; dropping frames (never queued)");
    }
  }
  pending_ = channel_values;
  pending_tick_ = tick;
  pending_generation_ = generation;
  has_pending_ = true;
  cv_.notify_all();
}

void HidWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || has_pending_; });
    if (stop_) return;
    std::vector<std::uint16_t> values = std::move(pending_);
    const std::uint32_t tick = pending_tick_;
    const std::uint32_t generation = pending_generation_;
    has_pending_ = false;
    busy_ = true;
    if (stalled_) {
      stalled_ = false;
      log_.line("mien: HID write resumed after dropping " + std::to_string(dropped_this_stall_) + " frames (" +
                std::to_string(dropped_) + " in all)");
      dropped_this_stall_ = 0;
    }
    lock.unlock();
    link_.send_frame(values, tick, generation);
    lock.lock();
    busy_ = false;
    cv_.notify_all();
  }
}

bool HidWriter::finish(std::uint32_t tick, int timeout_ms) {
  if (!threaded_) {
    const bool ok = link_.send_failsafe(tick);
    link_.close();
    return ok;
  }
  std::unique_lock lock(mutex_);
  // The last frame goes out first (unless the writer is stuck), then the failsafe.
  const bool idle =
      cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [this] { return !busy_ && !has_pending_; });
  if (!idle) return false;  // stuck in a write: the destructor detaches the thread
  stop_ = true;
  lock.unlock();
  cv_.notify_all();
  thread_.join();
  const bool ok = link_.send_failsafe(tick);
  link_.close();
  return ok;
}

bool HidWriter::stuck() const {
  std::lock_guard lock(mutex_);
  return threaded_ && busy_;
}

std::uint64_t HidWriter::dropped_stalled() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace mien::rig
