// A PCA9685 at register level, from the NXP datasheet's register map and
// MODE1/MODE2 descriptions (independent of pca9685_protocol.hpp, so the
// encoder is checked against the chip, not against itself):
//  * a write is a control-register pointer then data; with MODE1 bit 5 (AI)
//    the pointer advances after each byte (0x45 → 0x00, 0xFF → 0x00),
//    without it every byte lands on the same register;
//  * power-up: MODE1 0x11 (SLEEP, ALLCALL), MODE2 0x04 (OUTDRV), every
//    LEDn_OFF_H 0x10 (full off), PRE_SCALE 0x1E (200 Hz at 25 MHz);
//  * PRE_SCALE (0xFE) takes a write only while SLEEP is set (others are
//    ignored and counted), and never below 3;
//  * ALL_LED_ON_L..OFF_H (0xFA..0xFD) write that byte of every channel and
//    read back as 0;
//  * a channel's high time: full off (OFF_H bit 4) wins over full on (ON_H
//    bit 4), else (OFF − ON) mod 4096 counts; nothing while asleep or while
//    OE (active low) is high;
//  * the reserved addresses 0x46..0xF9 take no data (writes counted).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "mien/hal/fake_i2c_bus.hpp"

namespace mien::hal {

class Pca9685Model final : public I2cTargetModel {
 public:
  // osc_hz: this board's oscillator (nominal 25 MHz, often 25–27 MHz).
  explicit Pca9685Model(std::uint32_t osc_hz = 25000000);

  bool on_write(const std::uint8_t* data, std::size_t size) override;
  bool on_read(std::uint8_t* data, std::size_t size) override;

  void set_output_enable(bool oe_pin_low) { outputs_enabled_ = oe_pin_low; }

  std::uint8_t reg(std::uint8_t address) const { return regs_[address]; }
  bool sleeping() const { return (regs_[0x00] & 0x10u) != 0; }
  std::uint8_t prescale() const { return regs_[0xFE]; }
  bool full_off(std::size_t channel) const;
  bool full_on(std::size_t channel) const;
  std::uint16_t on_count(std::size_t channel) const;
  std::uint16_t off_count(std::size_t channel) const;
  // Counts of 4096 the output is high, as the pin shows it (0 when asleep,
  // OE high or full off; 4096 when full on).
  std::uint32_t high_counts(std::size_t channel) const;
  // That high time in nanoseconds at this oscillator and prescale.
  std::uint64_t high_ns(std::size_t channel) const;
  // The PWM period in nanoseconds.
  std::uint64_t period_ns() const;

  std::size_t ignored_prescale_writes() const { return ignored_prescale_; }
  std::size_t reserved_writes() const { return reserved_writes_; }
  std::size_t writes() const { return writes_; }

 private:
  void store(std::uint8_t address, std::uint8_t value);
  std::uint8_t next(std::uint8_t address) const;

  std::array<std::uint8_t, 256> regs_{};
  std::uint8_t pointer_ = 0;
  std::uint32_t osc_hz_;
  bool outputs_enabled_ = true;
  std::size_t ignored_prescale_ = 0, reserved_writes_ = 0, writes_ = 0;
};

}  // namespace mien::hal
