// The host side of the mien HID protocol v1 over any hal::HidDevice: finds the
// board's device (re-enumerating while it is absent), opens it, reads and
// checks its device info, sets the failsafe table, then sends one frame per
// tick. Every fault is one line on the log stream and the caller keeps
// running: device absent (waits, listing what was seen), permission denied
// (names the node and the udev rule), unplug (reconnects, re-reads the info
// and the device's status, bumps generation() so the servo stage re-arms
// from where the servos are: rearm_plan()), a transient I/O error (the frame
// dropped, the device kept open). While streaming it reads the device's
// status reports and says when its error counters grow.
// Not thread-safe: one thread drives it (hidapi's rule), see HidWriter;
// generation() and rearm_plan() may be read from another.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "mien/hal/clock.hpp"
#include "mien/hal/hid_device.hpp"
#include "mien/hal/hid_protocol.hpp"
#include "mien/rig/servo_map.hpp"

namespace mien::rig {

struct HidLinkOptions {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string serial;              // "" = any
  bool require_hardware = false;   // absent or unopenable at the first try: fatal
  std::uint32_t rescan_interval_us = 500000;
  std::size_t channels_needed = 0;  // highest channel used + 1
  // A reconnect resumes without the failsafe when the device is still armed
  // at one of the last kRecentFrames frames sent, and the last frame went
  // out at most this long ago (a device without a watchdog stays armed).
  std::uint32_t resume_window_us = 1000000;
  // Consecutive transient write errors after which the device counts as lost.
  std::uint32_t transient_error_limit = 25;  // 0.5 s at 50 Hz
};

// Serialises log lines from the writer thread and the main thread.
class LinkLog {
 public:
  explicit LinkLog(std::ostream& out) : out_(out) {}
  void line(const std::string& text);

 private:
  std::mutex mutex_;
  std::ostream& out_;
};

class HidLink {
 public:
  enum class Outcome { sent, dropped, fatal };

  // failsafe: per channel, hid_protocol.hpp's failsafe values (0 limp, 0xFFFF hold, or a pulse).
  HidLink(hal::HidDevice& device, hal::Clock& clock, HidLinkOptions options, std::vector<std::uint16_t> failsafe,
          LinkLog& log);

  // Connects when not connected (at most once per rescan interval). false
  // while absent; fatal() when it can never succeed.
  bool ensure_connected();
  // Sends a frame of per-channel values (qus) as fragments with the next
  // sequence number. Dropped when not connected or when generation is not
  // the current one (computed before a re-arm).
  Outcome send_frame(const std::vector<std::uint16_t>& channel_values, std::uint32_t tick, std::uint32_t generation);
  // The failsafe report now (Ctrl-C, end of stream). false if not sent.
  bool send_failsafe(std::uint32_t tick);
  void close();

  bool connected() const { return connected_; }
  bool fatal() const { return fatal_.load(); }
  // +1 at every (re)connect; frames must be computed for the current one.
  std::uint32_t generation() const { return generation_.load(); }
  // How the servo stage re-arms for the current generation.
  RearmPlan rearm_plan() const;
  const hal::hidp::DeviceInfo& device_info() const { return info_; }
  std::uint64_t transient_errors() const { return transient_errors_; }
  std::uint64_t resumes() const { return resumes_; }
  std::uint64_t frames_sent() const { return frames_sent_; }
  std::uint64_t frames_dropped_disconnected() const { return dropped_disconnected_; }
  std::uint64_t reconnects() const { return reconnects_; }
  std::string udev_rule() const;

 private:
  static constexpr std::size_t kRecentFrames = 8;
  struct SentFrame {
    bool valid = false;
    std::uint16_t sequence = 0;
    std::vector<std::uint16_t> values;
  };

  bool try_connect();
  bool check_info(const hal::HidDeviceInfo& chosen);
  void arm_after_connect(const hal::HidDeviceInfo& chosen);
  bool write_frame(const std::vector<std::uint16_t>& values, std::uint8_t flags, std::uint32_t tick);
  void transient_failure(hal::HidError e);
  void lost(const char* why);
  bool read_status(hal::hidp::InputStatus& out);
  void poll_status();
  const SentFrame* sent(std::uint16_t sequence) const;
  std::string seen_summary(const std::vector<hal::HidDeviceInfo>& all) const;

  hal::HidDevice& device_;
  hal::Clock& clock_;
  HidLinkOptions options_;
  std::vector<std::uint16_t> failsafe_;
  LinkLog& log_;
  bool connected_ = false;
  bool ever_tried_ = false;
  bool ever_connected_ = false;
  std::atomic<bool> fatal_{false};
  std::atomic<std::uint32_t> generation_{0};
  std::uint32_t last_scan_us_ = 0;
  std::string last_seen_;
  std::string last_open_error_;
  std::string path_;
  std::string serial_;
  std::uint16_t sequence_ = 0;
  std::array<SentFrame, kRecentFrames> recent_;  // the armed frames sent last, a ring
  std::size_t recent_next_ = 0;
  std::uint32_t last_sent_us_ = 0;
  mutable std::mutex plan_mutex_;
  RearmPlan plan_;
  hal::hidp::InputStatus status_;  // the device's counters as last reported
  bool have_status_ = false;
  std::uint32_t transient_streak_ = 0;
  std::uint64_t transient_errors_ = 0;
  std::uint64_t resumes_ = 0;
  hal::hidp::DeviceInfo info_;
  std::uint64_t frames_sent_ = 0;
  std::uint64_t dropped_disconnected_ = 0;
  std::uint64_t reconnects_ = 0;
};

}  // namespace mien::rig
