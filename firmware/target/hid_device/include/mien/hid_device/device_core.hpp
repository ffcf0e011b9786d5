// The device side of the mien HID protocol v1 (docs/hid-protocol.md), as a
// servo controller's firmware runs it: output reports in, assembled into
// frames, clamped to the device's own per-channel limits and applied; the
// watchdog; the failsafe table; the status counters; input report 0x02 at
// a fixed rate and on every state change; the feature report.
// Freestanding: no heap, no exceptions, no OS. Time is the caller's
// microsecond counter (32-bit, wraps; compared with wrap-safe differences).
// The USB stack, the PWM timer and the clock stay outside (see README.md).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "mien/hal/hid_protocol.hpp"

namespace mien::hid_device {

namespace hidp = mien::hal::hidp;

// The device's own limits for one channel, in 0.25 µs units. Whatever pulse
// the host sends is clamped into [min, max]: a host bug or a corrupted
// board file cannot drive a servo into its end stop.
struct ChannelLimits {
  std::uint16_t min_qus = 500 * 4;   // 500 µs: the widest servo range
  std::uint16_t max_qus = 2500 * 4;  // 2500 µs
};

struct DeviceSettings {
  std::uint16_t watchdog_ms = 250;       // failsafe after this long without a valid frame; 0 = none
  std::uint16_t status_period_ms = 100;  // input report 0x02 at 10/s
  std::uint8_t protocol_minor = hidp::kProtocolMinor;
};

enum class Verdict : std::uint8_t {
  fragment_stored,  // part of a frame; applied when its last fragment comes
  frame_applied,    // a complete frame (armed, disarmed or failsafe) took effect
  repeat_dropped,   // the same sequence as the last applied frame: counted, not applied again
  refused,          // size, ID, CRC, version, flags, count, channels or padding wrong
};

struct Outcome {
  Verdict verdict = Verdict::refused;
  hidp::DecodeError error = hidp::DecodeError::none;  // why it was refused
  std::uint16_t sequence = 0;                         // of the report (when decoded)
  std::uint32_t tick = 0;
  std::uint8_t flags = 0;
};

// Everything but the storage, so code can take any device size (the
// storage class below fixes the channel count at compile time).
class DeviceCoreBase {
 public:
  // One output report as the OUT endpoint received it (report ID first).
  Outcome on_output_report(const std::uint8_t* data, std::size_t size, std::uint32_t now_us);
  // Runs the watchdog; call at least every millisecond or two (a timer tick).
  void poll(std::uint32_t now_us);
  // An input report is due (the state changed, or a status period passed
  // since the last one): writes it and returns true. Call as the IN
  // endpoint becomes free.
  bool next_input_report(hidp::Report& out, std::uint32_t now_us);
  // The state now, for a GET_REPORT(Input) on the control pipe.
  hidp::Report status_report() const { return hidp::encode_input(status_); }
  hidp::DeviceInfo device_info() const;
  hidp::Report feature_report() const { return hidp::encode_feature(device_info()); }
  // A USB bus reset or a new configuration: a new host session. The frame
  // being assembled is dropped and sequence checking starts over; the
  // outputs and the failsafe table stay.
  void on_bus_reset();
  // Power-up (also run by the constructor): outputs off, failsafe table
  // limp, status counters zero, state disarmed. A brown-out or watchdog
  // reset of the controller ends here too.
  void power_up(std::uint32_t now_us);

  void set_limits(std::size_t channel, ChannelLimits limits);
  std::size_t channel_count() const { return channels_; }
  // What channel c outputs now: a pulse in 0.25 µs units, 0 = no pulse.
  std::uint16_t output(std::size_t channel) const { return outputs_[channel]; }
  std::uint16_t failsafe_entry(std::size_t channel) const { return failsafe_[channel]; }
  const hidp::InputStatus& status() const { return status_; }
  std::uint32_t refused_reports() const { return refused_; }

 protected:
  struct Storage {
    std::uint16_t* outputs;
    std::uint16_t* failsafe;
    std::uint16_t* pending;
    ChannelLimits* limits;
  };
  DeviceCoreBase(Storage storage, std::size_t channels, DeviceSettings settings);
  ~DeviceCoreBase() = default;
  DeviceCoreBase(const DeviceCoreBase&) = delete;
  DeviceCoreBase& operator=(const DeviceCoreBase&) = delete;

 private:
  Outcome refuse(hidp::DecodeError e);
  void store_fragment(const hidp::OutputFragment& f);
  Verdict apply(const hidp::OutputFragment& last, std::uint32_t now_us);
  void enter_failsafe();
  void set_state(hidp::DeviceState s);
  std::uint16_t clamped(std::size_t channel, std::uint16_t qus) const;

  std::uint16_t* outputs_;   // per channel, 0.25 µs, 0 = no pulse
  std::uint16_t* failsafe_;  // per channel: limp (0), hold (0xFFFF) or a pulse
  std::uint16_t* pending_;   // the frame being assembled
  ChannelLimits* limits_;
  std::size_t channels_;
  DeviceSettings settings_;
  hidp::InputStatus status_;
  bool have_sequence_ = false;
  bool pending_valid_ = false;
  std::uint16_t pending_sequence_ = 0;
  std::uint32_t last_valid_us_ = 0;
  bool report_due_ = true;  // the first input report goes out at once
  std::uint32_t last_report_us_ = 0;
  std::uint32_t refused_ = 0;
};

namespace detail {
// Storage as a base initialised before DeviceCoreBase, which points into it.
template <std::size_t N>
struct DeviceStorage {
  std::array<std::uint16_t, N> outputs{};
  std::array<std::uint16_t, N> failsafe{};
  std::array<std::uint16_t, N> pending{};
  std::array<ChannelLimits, N> limits{};
};
}  // namespace detail

// A device with N servo channels (at most 255: channel numbers are a byte
// and first + count may not pass 255). Static storage only; 8·N bytes.
template <std::size_t N>
class DeviceCore final : private detail::DeviceStorage<N>, public DeviceCoreBase {
  static_assert(N >= 1 && N <= hidp::kMaxChannels, "a HID v1 device has 1..255 channels");

 public:
  // channels: how many this device reports and accepts (<= N).
  explicit DeviceCore(DeviceSettings settings = {}, std::size_t channels = N)
      : DeviceCoreBase({this->outputs.data(), this->failsafe.data(), this->pending.data(), this->limits.data()},
                       channels <= N ? channels : N, settings) {}
};

}  // namespace mien::hid_device
