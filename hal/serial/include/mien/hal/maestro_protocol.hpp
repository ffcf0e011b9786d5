// The Pololu Maestro compact serial protocol, host side (Maestro user's
// guide, "Serial Servo Commands"): a command byte with bit 7 set, then
// data bytes of 7 bits each; a 14-bit value goes low 7 bits first. No I/O.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace mien::hal::maestro_protocol {

inline constexpr std::uint8_t kSetTarget = 0x84;
inline constexpr std::uint8_t kSetSpeed = 0x87;
inline constexpr std::uint8_t kSetAcceleration = 0x89;
inline constexpr std::uint8_t kSetMultipleTargets = 0x9F;  // Mini Maestro 12/18/24 only
inline constexpr std::uint8_t kGetErrors = 0xA1;            // answers 2 bytes, low first
inline constexpr std::uint8_t kGoHome = 0xA2;
inline constexpr std::uint16_t kMaxValue = 0x3FFF;          // 14 bits

using Command4 = std::array<std::uint8_t, 4>;

// target in 0.25 µs (1500 µs = 6000 → 84 02 70 2E on channel 2); 0 stops the pulses.
constexpr Command4 set_target(std::uint8_t channel, std::uint16_t target_qus) {
  return {kSetTarget, static_cast<std::uint8_t>(channel & 0x7Fu), static_cast<std::uint8_t>(target_qus & 0x7Fu),
          static_cast<std::uint8_t>((target_qus >> 7) & 0x7Fu)};
}
// speed in 0.25 µs per 10 ms; 0 = unlimited.
constexpr Command4 set_speed(std::uint8_t channel, std::uint16_t speed) {
  Command4 c = set_target(channel, speed);
  c[0] = kSetSpeed;
  return c;
}
// acceleration in 0.25 µs per 10 ms per 80 ms; 0 = unlimited.
constexpr Command4 set_acceleration(std::uint8_t channel, std::uint16_t accel) {
  Command4 c = set_target(channel, accel);
  c[0] = kSetAcceleration;
  return c;
}

// Set Multiple Targets for count consecutive channels from first into out
// (3 + 2·count bytes); returns the bytes used, 0 if out is too small.
inline std::size_t set_multiple_targets(std::uint8_t first, const std::uint16_t* targets_qus, std::size_t count,
                                        std::uint8_t* out, std::size_t capacity) {
  if (count == 0 || count > 24 || capacity < 3 + 2 * count) return 0;
  out[0] = kSetMultipleTargets;
  out[1] = static_cast<std::uint8_t>(count);
  out[2] = static_cast<std::uint8_t>(first & 0x7Fu);
  for (std::size_t i = 0; i < count; ++i) {
    out[3 + 2 * i] = static_cast<std::uint8_t>(targets_qus[i] & 0x7Fu);
    out[4 + 2 * i] = static_cast<std::uint8_t>((targets_qus[i] >> 7) & 0x7Fu);
  }
  return 3 + 2 * count;
}

// The Get Errors register's bits by name, as the user's guide calls them.
inline constexpr const char* kErrorNames[9] = {
    "serial signal", "serial overrun", "serial buffer full", "serial CRC", "serial protocol",
    "serial timeout", "script stack", "script call stack", "script program counter"};

// "serial protocol, serial timeout" for 0x0030; "none" for 0.
inline std::string error_bits_text(std::uint16_t bits) {
  std::string out;
  for (std::size_t b = 0; b < 16; ++b) {
    if ((bits & (1u << b)) == 0) continue;
    if (!out.empty()) out += ", ";
    out += b < 9 ? kErrorNames[b] : "bit " + std::to_string(b);
  }
  return out.empty() ? "none" : out;
}

}  // namespace mien::hal::maestro_protocol
