// Servo controllers that take every used channel's pulse each tick, written
// synchronously from the loop's thread (the Pololu Maestro, the PCA9685;
// the HID head has its own writer thread, servo_output.hpp). What they
// share: the board's channels (limits, failsafe), connecting with a rescan
// interval while the device is absent (fatal at the first try with
// --require-hardware), a generation bumped at every (re)connect so the servo
// stage re-arms from the failsafe position through the rate limiter, and the
// counters the summary line reports. Every I/O is bounded by a timeout: a
// device that stops answering costs at most that per tick, never a hang.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mien/hal/clock.hpp"
#include "mien/hal/frame_sink.hpp"
#include "mien/rig/board.hpp"
#include "mien/rig/hid_link.hpp"  // LinkLog
#include "mien/rig/servo_map.hpp"

namespace mien::rig {

// One controller channel as the board file sets it.
struct ChannelSpec {
  bool used = false;
  std::uint16_t min_qus = 0, max_qus = 0;  // the soft limits, 0.25 µs
  Failsafe failsafe = Failsafe::limp;
  std::uint16_t neutral_qus = 0;
};
// Per channel 0..highest used.
std::vector<ChannelSpec> channel_specs(const std::vector<Servo>& servos);

class ServoLink {
 public:
  enum class Outcome { sent, dropped, fatal };

  ServoLink(hal::Clock& clock, std::vector<ChannelSpec> channels, bool require_hardware, LinkLog& log);
  virtual ~ServoLink() = default;
  ServoLink(const ServoLink&) = delete;
  ServoLink& operator=(const ServoLink&) = delete;

  // Connects when not connected (at most once per rescan interval). false
  // while absent; fatal() when it can never succeed.
  bool ensure_connected();
  // channel_qus[ch] for every used channel (others ignored), already
  // limited; clamped again to the channel's limits here. Dropped (and
  // counted) when not connected or computed for an older generation.
  Outcome send_frame(const std::vector<std::uint16_t>& channel_qus, std::uint32_t generation);
  // The failsafe now (end of the run, Ctrl-C): neutral channels to neutral,
  // limp ones unpowered, hold ones left. false if not sent.
  virtual bool send_failsafe() = 0;
  virtual void close() = 0;

  bool connected() const { return connected_; }
  bool fatal() const { return fatal_; }
  std::uint32_t generation() const { return generation_; }
  std::uint64_t frames_sent() const { return frames_sent_; }
  std::uint64_t frames_dropped() const { return dropped_; }
  std::uint64_t reconnects() const { return reconnects_; }
  const std::vector<ChannelSpec>& channels() const { return channels_; }
  void set_rescan_interval_us(std::uint32_t us) { rescan_interval_us_ = us; }

 protected:
  // Opens and initialises the device; false (with a line on the log) while it cannot.
  virtual bool try_connect() = 0;
  // Writes one frame of clamped pulses; false: dropped (lost() when the device went away).
  virtual bool write_frame(const std::vector<std::uint16_t>& clamped_qus) = 0;
  // Called by the backend's write path when the device went away: the next
  // ensure_connected() reopens (and re-initialises) it.
  void lost(const std::string& what, const std::string& why);
  // A connect succeeded: bumps the generation, counts a reconnect, says so.
  void connected_now(const std::string& line_first, const std::string& line_again);
  // A message said once until it changes (waiting for an absent device).
  void say_once(const std::string& text);
  bool first_try_failing() const { return require_hardware_ && !ever_connected_; }
  void make_fatal() { fatal_ = true; }

  hal::Clock& clock_;
  std::vector<ChannelSpec> channels_;
  LinkLog& log_;

 private:
  bool require_hardware_;
  std::uint32_t rescan_interval_us_ = 500000;
  bool connected_ = false, fatal_ = false, ever_tried_ = false, ever_connected_ = false;
  std::uint32_t generation_ = 0, last_scan_us_ = 0;
  std::string last_said_;
  std::uint64_t frames_sent_ = 0, dropped_ = 0, reconnects_ = 0;
  std::vector<std::uint16_t> clamped_;
};

// The servo stage over a ServoLink: frame in, limited pulses placed on the
// board's channels, sent; re-armed from the failsafe position at every
// (re)connect so the head never jumps.
class LinkServoOutput final : public hal::FrameSink {
 public:
  LinkServoOutput(const BoardConfig& board, ServoLink& link);
  bool write(const Frame& frame) override;  // false only when the link is fatal
  std::uint32_t frames() const { return frames_; }

 private:
  ServoMapper mapper_;
  ServoLink& link_;
  std::uint32_t generation_ = 0;
  std::uint32_t frames_ = 0;
  std::vector<std::uint16_t> pulses_;
  std::vector<std::uint16_t> channels_;
};

}  // namespace mien::rig
