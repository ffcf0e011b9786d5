// A mien HID protocol v1 device in software, for tests and `--capture`-free
// runs without hardware. The device's behaviour (decoding, CRC and sequence
// checks, frame assembly, its own limits, the watchdog failsafe, the status
// and feature reports) is the device firmware's own core
// (firmware/target/hid_device) run on a hal::Clock; this class adds the
// USB side as hidapi shows it and scripted faults (EACCES at open, ENODEV
// after N frames, a write that blocks until released).
#pragma once
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "mien/hal/clock.hpp"
#include "mien/hal/hid_device.hpp"
#include "mien/hal/hid_protocol.hpp"
#include "mien/hid_device/device_core.hpp"
#include "mien/hid_device/usb_descriptor.hpp"

namespace mien::hal {

struct HidEmulatorFaults {
  bool absent = false;                  // not enumerated, open fails with not_found
  bool open_permission_denied = false;  // open fails with EACCES (permission_denied)
  int unplug_after_frames = -1;         // >= 0: after this many applied frames the device goes away (ENODEV)
  int replug_after_enumerations = 0;    // once unplugged: comes back after this many enumerate() calls (0 = never)
  bool block_writes = false;            // write() blocks until release_writes()
  int transient_write_errors = 0;       // the next N writes fail with a transient I/O error (EIO, node still there)
  std::uint8_t feature_major = hidp::kProtocolMajor;  // what the feature report claims
};

// One frame as the device applied it.
struct EmulatedFrame {
  std::uint16_t sequence = 0;
  std::uint32_t tick = 0;
  std::uint8_t flags = 0;
  std::uint32_t time_us = 0;                 // the clock when the frame completed
  std::vector<std::uint16_t> values;         // per channel, 0.25 µs units
};

class HidEmulator final : public HidDevice {
 public:
  HidEmulator(Clock& clock, hidp::DeviceInfo info, std::string path = "/dev/hidraw-emulated0",
              std::uint16_t vendor_id = hid_device::kDevelopmentVendorId,
              std::uint16_t product_id = hid_device::kDevelopmentProductId);

  std::vector<HidDeviceInfo> enumerate(std::uint16_t vendor_id, std::uint16_t product_id) override;
  HidError open(const std::string& path) override;
  void close() override;
  bool is_open() const override;
  HidResult write(const std::uint8_t* report, std::size_t size) override;
  HidResult read(std::uint8_t* buffer, std::size_t size, int timeout_ms) override;
  HidResult get_feature(std::uint8_t* buffer, std::size_t size) override;
  HidResult get_input_report(std::uint8_t* buffer, std::size_t size) override;

  // Scripting (any thread).
  void set_faults(const HidEmulatorFaults& f);
  void release_writes();     // unblocks a blocked write and stops blocking
  void unplug();             // as if the cable were pulled now
  void replug();             // back; its watchdog has put the servos at their failsafe positions
  // The controller loses power (and USB with it): unplugged, and it comes
  // back (replug, or replug_after_enumerations) freshly powered up: outputs
  // off, failsafe table limp, counters zero, disarmed.
  void power_loss();
  int blocked_writers() const;
  // Runs the watchdog against the clock now (the device's own timer).
  void poll_watchdog();
  // The device's own limits for one channel (default 500–2500 µs).
  void set_limits(std::size_t channel, hid_device::ChannelLimits limits);

  // What the device saw.
  std::vector<EmulatedFrame> frames() const;     // applied frames, in order
  std::vector<std::uint16_t> channels() const;   // current outputs (0 = limp), clamped to the device's limits
  hidp::InputStatus status() const;
  std::size_t reports_received() const;
  std::size_t decode_errors() const;  // reports refused by the decoder, any reason
  int opens() const;
  int feature_reads() const;  // device-info reports answered

 private:
  void record_frame_locked(const hid_device::Outcome& o);
  void come_back_locked();

  mutable std::mutex mutex_;
  std::condition_variable unblocked_;
  Clock& clock_;
  hid_device::DeviceCore<hidp::kMaxChannels> core_;
  std::string path_;
  std::uint16_t vendor_id_, product_id_;
  HidEmulatorFaults faults_;
  bool plugged_ = true;
  bool open_ = false;
  int enumerations_while_unplugged_ = 0;
  int blocked_ = 0;
  int opens_ = 0;
  int feature_reads_ = 0;
  std::vector<EmulatedFrame> frames_;
  std::size_t reports_ = 0;
  int frames_since_open_ = 0;
};

}  // namespace mien::hal
