// The mien HID protocol v1 (docs/hid-protocol.md, byte by byte): 64-byte
// reports, little-endian, a CRC-16/CCITT-FALSE over bytes 1..61. Encoding and
// decoding only: no I/O, no heap, so a device's firmware can use it as is.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

namespace mien::hal::hidp {

inline constexpr std::size_t kReportSize = 64;  // including the report ID
inline constexpr std::uint8_t kOutputReportId = 0x01;
inline constexpr std::uint8_t kInputReportId = 0x02;
inline constexpr std::uint8_t kFeatureReportId = 0x10;
inline constexpr std::uint8_t kProtocolMajor = 1;
inline constexpr std::uint8_t kProtocolMinor = 0;
inline constexpr std::size_t kMaxValuesPerReport = 24;  // bytes 11..58
inline constexpr std::size_t kMaxChannels = 255;
inline constexpr std::size_t kCrcOffset = 62;           // bytes 62..63, over bytes 1..61

// Output report flags (byte 2).
inline constexpr std::uint8_t kFlagArm = 0x01;       // outputs enabled, values applied
inline constexpr std::uint8_t kFlagLast = 0x02;      // last fragment of a frame
inline constexpr std::uint8_t kFlagFailsafe = 0x04;  // apply these values as failsafe now, then disarm
inline constexpr std::uint8_t kKnownFlags = kFlagArm | kFlagLast | kFlagFailsafe;

// Values in a failsafe report: what each channel does on failsafe (and on
// the device's own watchdog). Any other value is a pulse to go to.
inline constexpr std::uint16_t kFailsafeLimp = 0x0000;  // stop pulsing
inline constexpr std::uint16_t kFailsafeHold = 0xFFFF;  // keep the last pulse
// Values in an armed frame: 0 = no pulse, 0xFFFF = no change (the channel
// keeps whatever it outputs now: a channel the host's board does not use),
// any other value a pulse in 0.25 µs. The same 0xFFFF as hold: in both
// reports it leaves the channel as it is.
inline constexpr std::uint16_t kNoPulse = 0x0000;
inline constexpr std::uint16_t kNoChange = 0xFFFF;

using Report = std::array<std::uint8_t, kReportSize>;

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor.
// Check value: crc16_ccitt_false("123456789") == 0x29B1.
std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t size);

// One fragment of a frame: up to 24 consecutive channels.
struct OutputFragment {
  std::uint8_t version = kProtocolMajor;
  std::uint8_t flags = 0;
  std::uint16_t sequence = 0;  // the same for every fragment of a frame, +1 per frame (wraps)
  std::uint32_t tick = 0;      // engine tick of the frame
  std::uint8_t first_channel = 0;
  std::uint8_t count = 0;      // <= 24
  std::array<std::uint16_t, kMaxValuesPerReport> values{};  // servo: pulse in 0.25 µs units
};

enum class DecodeError : std::uint8_t {
  none,
  wrong_report_id,
  wrong_size,
  bad_crc,
  unsupported_version,  // byte 1's major differs from kProtocolMajor
  unknown_flags,
  too_many_values,      // count > 24
  channel_overflow,     // first + count > 255
  nonzero_padding,
};
const char* decode_error_name(DecodeError e);

Report encode_output(const OutputFragment& f);
// Checks id, size, CRC, version, flags, count, padding; out is written only
// on success.
DecodeError decode_output(const std::uint8_t* data, std::size_t size, OutputFragment& out);

// Input report 0x02: the device's state, sent on request (hid_read).
enum class DeviceState : std::uint8_t { disarmed = 0, armed = 1, failsafe = 2 };
struct InputStatus {
  DeviceState state = DeviceState::disarmed;
  std::uint16_t last_sequence = 0;  // of the last complete frame applied
  std::uint16_t crc_errors = 0;     // saturating counters since power-up
  std::uint16_t sequence_errors = 0;  // frames that did not follow the last one (gaps, repeats)
  std::uint16_t watchdog_trips = 0;
  std::uint16_t frames_applied = 0;  // wraps
};
Report encode_input(const InputStatus& s);
DecodeError decode_input(const std::uint8_t* data, std::size_t size, InputStatus& out);

// Feature report 0x10: device info, read at open.
struct DeviceInfo {
  std::uint8_t major = kProtocolMajor;
  std::uint8_t minor = kProtocolMinor;
  std::uint8_t channels = 0;      // servo channels on the device
  std::uint16_t watchdog_ms = 0;  // failsafe after this long without a valid frame; 0 = none
};
Report encode_feature(const DeviceInfo& info);
// unsupported_version when the major differs (the caller refuses the device).
DecodeError decode_feature(const std::uint8_t* data, std::size_t size, DeviceInfo& out);

// Splits one frame of `count` channel values (from channel 0) into
// fragments of at most 24; returns how many (0 for count 0 or > 255).
std::size_t fragment_frame(const std::uint16_t* values, std::size_t count, std::uint8_t flags, std::uint16_t sequence,
                           std::uint32_t tick, OutputFragment* out, std::size_t out_capacity);

}  // namespace mien::hal::hidp
