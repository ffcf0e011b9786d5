// A PCA9685 16-channel PWM board over Linux I²C (hal::I2cBus: i2c-dev
// I2C_RDWR; the capture; the fake bus). At connect: MODE1 SLEEP (PRE_SCALE
// takes a write only then), PRE_SCALE from the board's calibrated osc_hz and
// its tick_hz (the PWM period is the tick), MODE2 totem-pole, every used
// channel at its failsafe position (neutral's count, or full off), wake with
// auto-increment, RESTART after the oscillator's 500 µs, then PRE_SCALE read
// back (a device that answers something else is not taken), then OE low
// when an oe_line is wired. Per tick: only the channels whose OFF count
// changed, consecutive ones merged, all in one I2C_RDWR transaction. On
// stop: neutral channels to neutral, limp ones full off (OFF_H bit 4), hold
// ones left; with OE wired and every channel limp, OE high as well. The chip
// has no watchdog: a host that dies leaves the last pulses running (wire OE
// through a pull-up for limp on a dead host). A board that stops
// acknowledging is re-initialised when it answers again (a power-cycled
// chip wakes asleep at 200 Hz).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mien/hal/gpio_lines.hpp"
#include "mien/hal/i2c_bus.hpp"
#include "mien/rig/servo_link.hpp"

namespace mien::rig {

struct Pca9685LinkOptions {
  std::string bus = "/dev/i2c-1";
  std::uint8_t address = 0x40;
  std::uint32_t osc_hz = 25000000;
  std::uint32_t rate_hz = 50;   // the PWM rate: the board's tick_hz
  std::string oe_line, oe_chip;
  bool require_hardware = false;
  bool verify = true;           // read PRE_SCALE back (a capture answers zeros: off)
};

class Pca9685Link final : public ServoLink {
 public:
  // oe: the OE pin's lines backend, or nullptr when none is wired (or capturing).
  Pca9685Link(hal::I2cBus& bus, hal::GpioLines* oe, hal::Clock& clock, Pca9685LinkOptions options,
              std::vector<ChannelSpec> channels, LinkLog& log);
  bool send_failsafe() override;
  void close() override;
  std::uint8_t prescale() const { return prescale_; }
  std::uint64_t transactions() const { return transactions_; }

 protected:
  bool try_connect() override;
  bool write_frame(const std::vector<std::uint16_t>& clamped_qus) override;

 private:
  bool initialise();
  bool verified();
  bool set_oe(bool high);
  // One transaction: the channels marked in `write_mask` with counts[ch]
  // (kFullOff = full off), consecutive channels in one message.
  bool write_channels(const std::vector<std::uint16_t>& counts, const std::vector<bool>& write_mask);
  bool write_register(std::uint8_t reg, std::uint8_t value);
  std::string name() const;
  void waiting(const std::string& why);

  static constexpr std::uint16_t kFullOff = 0xFFFF;

  hal::I2cBus& bus_;
  hal::GpioLines* oe_;
  Pca9685LinkOptions options_;
  std::uint8_t prescale_;
  bool oe_requested_ = false;
  std::vector<std::uint16_t> last_counts_, counts_;
  std::vector<bool> mask_;
  std::vector<std::uint8_t> bytes_;
  std::vector<hal::I2cMessage> messages_;
  std::vector<std::size_t> starts_;
  std::uint64_t transactions_ = 0;
};

}  // namespace mien::rig
