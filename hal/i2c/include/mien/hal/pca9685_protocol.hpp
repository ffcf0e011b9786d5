// The PCA9685 16-channel, 12-bit PWM controller's registers (NXP datasheet,
// rev. 4) and the arithmetic a servo output needs. No I/O: the bytes of each
// I²C write, register pointer first.
#pragma once
#include <array>
#include <cstdint>

namespace mien::hal::pca9685 {

inline constexpr std::uint8_t kDefaultAddress = 0x40;
inline constexpr std::uint8_t kMode1 = 0x00;
inline constexpr std::uint8_t kMode2 = 0x01;
inline constexpr std::uint8_t kLed0OnL = 0x06;  // LEDn_ON_L = 0x06 + 4n: ON_L, ON_H, OFF_L, OFF_H
inline constexpr std::uint8_t kAllLedOnL = 0xFA;  // ALL_LED_ON_L..OFF_H: 0xFA..0xFD
inline constexpr std::uint8_t kPreScale = 0xFE;   // writable only while MODE1.SLEEP is set
inline constexpr std::uint8_t kMode1Restart = 0x80;
inline constexpr std::uint8_t kMode1AutoIncrement = 0x20;
inline constexpr std::uint8_t kMode1Sleep = 0x10;
inline constexpr std::uint8_t kMode1AllCall = 0x01;
inline constexpr std::uint8_t kMode2OutDrv = 0x04;  // totem-pole outputs (servo boards)
inline constexpr std::uint8_t kFullBit = 0x10;      // bit 4 of ON_H (full on) or OFF_H (full off)
inline constexpr std::uint32_t kCounts = 4096;      // steps per PWM period
inline constexpr std::uint32_t kNominalOscHz = 25000000;
inline constexpr std::size_t kChannels = 16;

constexpr std::uint8_t led_register(std::size_t channel) { return static_cast<std::uint8_t>(kLed0OnL + 4 * channel); }

// prescale = round(osc / (4096 · rate)) − 1: 0x79 (121) at 25 MHz and 50 Hz.
constexpr std::uint8_t prescale_for(std::uint32_t osc_hz, std::uint32_t rate_hz) {
  const std::uint64_t div = std::uint64_t{kCounts} * rate_hz;
  const std::uint64_t p = (osc_hz + div / 2) / div - 1;
  return static_cast<std::uint8_t>(p < 3 ? 3 : p > 255 ? 255 : p);  // the chip forces at least 3
}

// A pulse in 0.25 µs units as the OFF count of a period starting at count 0:
// one count lasts (prescale + 1) / osc; 1500 µs is 307 counts (4.88 µs
// each) at 25 MHz and prescale 121. Rounded to the nearest count.
constexpr std::uint16_t off_count_for(std::uint32_t pulse_qus, std::uint32_t osc_hz, std::uint8_t prescale) {
  const std::uint64_t num = std::uint64_t{pulse_qus} * osc_hz;
  const std::uint64_t den = std::uint64_t{4000000} * (prescale + 1u);
  const std::uint64_t c = (num + den / 2) / den;
  return static_cast<std::uint16_t>(c > kCounts - 1 ? kCounts - 1 : c);
}

// One channel's write: pointer, ON_L, ON_H, OFF_L, OFF_H (needs MODE1's
// auto-increment). limp: OFF_H bit 4 (full off), the output held low.
using ChannelWrite = std::array<std::uint8_t, 5>;
constexpr ChannelWrite channel_write(std::size_t channel, std::uint16_t off_count, bool limp = false) {
  return {led_register(channel), 0x00, 0x00, static_cast<std::uint8_t>(off_count & 0xFFu),
          static_cast<std::uint8_t>(limp ? kFullBit : (off_count >> 8) & 0x0Fu)};
}
// Every channel at once through ALL_LED: full off.
constexpr std::array<std::uint8_t, 5> all_off_write() { return {kAllLedOnL, 0x00, 0x00, 0x00, kFullBit}; }

}  // namespace mien::hal::pca9685
