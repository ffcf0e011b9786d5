// Keeps a blocking hid_write off the tick loop: one writer thread owns the
// HidLink (and so the device: hidapi's one thread per device), the loop hands
// it frames through a single slot. A frame arriving while the slot is still
// full replaces it: frames are dropped, never queued, and counted; a stall
// and its end are one log line each. Synchronous mode (capture, tests on a
// fake clock) calls the link directly.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "mien/rig/hid_link.hpp"

namespace mien::rig {

class HidWriter {
 public:
  HidWriter(HidLink& link, LinkLog& log, bool threaded);
  ~HidWriter();
  HidWriter(const HidWriter&) = delete;
  HidWriter& operator=(const HidWriter&) = delete;

  // Synchronous mode only: connect now if needed (so no frame is computed
  // for a stale generation).
  void poll();
  // Never blocks in threaded mode.
  void submit(const std::vector<std::uint16_t>& channel_values, std::uint32_t tick, std::uint32_t generation);
  // Waits up to timeout_ms for the writer to go idle, sends the failsafe
  // report, stops the thread. false if the failsafe could not be sent.
  bool finish(std::uint32_t tick, int timeout_ms);
  std::uint64_t dropped_stalled() const;
  // After finish() timed out: the thread is still inside a write. The caller
  // must not destroy the link or the device (exit the process instead).
  bool stuck() const;
  bool fatal() const { return link_.fatal(); }

 private:
  void run();
  HidLink& link_;
  LinkLog& log_;
  bool threaded_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
  bool has_pending_ = false;
  bool busy_ = false;
  bool stop_ = false;
  bool stalled_ = false;
  std::uint64_t dropped_ = 0;
  std::uint64_t dropped_this_stall_ = 0;
  std::vector<std::uint16_t> pending_;
  std::uint32_t pending_tick_ = 0;
  std::uint32_t pending_generation_ = 0;
};

}  // namespace mien::rig
