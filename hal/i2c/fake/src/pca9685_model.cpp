#include "mien/hal/pca9685_model.hpp"

namespace mien::hal {
namespace {
constexpr std::uint8_t kMode1 = 0x00, kMode2 = 0x01, kLed0 = 0x06, kLastLed = 0x45;
constexpr std::uint8_t kAllLedFirst = 0xFA, kAllLedLast = 0xFD, kPreScale = 0xFE;
constexpr std::uint8_t kSleep = 0x10, kAutoIncrement = 0x20, kRestart = 0x80, kFull = 0x10;
}  // namespace

Pca9685Model::Pca9685Model(std::uint32_t osc_hz) : osc_hz_(osc_hz) {
  regs_[kMode1] = 0x11;
  regs_[kMode2] = 0x04;
  regs_[0x02] = 0xE2;  // SUBADR1..3, ALLCALLADR: the datasheet's reset values
  regs_[0x03] = 0xE4;
  regs_[0x04] = 0xE8;
  regs_[0x05] = 0xE0;
  for (std::size_t ch = 0; ch < 16; ++ch) regs_[kLed0 + 4 * ch + 3] = kFull;
  regs_[kPreScale] = 0x1E;
}

std::uint8_t Pca9685Model::next(std::uint8_t address) const {
  if (address == kLastLed) return 0x00;
  return static_cast<std::uint8_t>(address + 1);  // 0xFF wraps to 0x00
}

bool Pca9685Model::on_write(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return true;  // an address-only probe is acknowledged
  pointer_ = data[0];
  ++writes_;
  for (std::size_t i = 1; i < size; ++i) {
    store(pointer_, data[i]);
    if ((regs_[kMode1] & kAutoIncrement) != 0) pointer_ = next(pointer_);
  }
  return true;
}

bool Pca9685Model::on_read(std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    const bool all_led = pointer_ >= kAllLedFirst && pointer_ <= kAllLedLast;
    data[i] = all_led ? 0 : regs_[pointer_];
    if ((regs_[kMode1] & kAutoIncrement) != 0) pointer_ = next(pointer_);
  }
  return true;
}

void Pca9685Model::store(std::uint8_t address, std::uint8_t value) {
  if (address == kMode1) {
    // RESTART reads 1 only while a restart is pending; writing 1 clears it.
    const bool was_asleep = sleeping();
    std::uint8_t v = static_cast<std::uint8_t>(value & ~kRestart);
    if (!was_asleep && (value & kSleep) != 0) v = static_cast<std::uint8_t>(v | kRestart);  // PWM was running
    if ((value & kRestart) != 0) v = static_cast<std::uint8_t>(v & ~kRestart);
    regs_[kMode1] = v;
  } else if (address == kPreScale) {
    if (!sleeping()) {
      ++ignored_prescale_;
      return;
    }
    regs_[kPreScale] = value < 3 ? 3 : value;
  } else if (address >= kAllLedFirst && address <= kAllLedLast) {
    const std::size_t offset = address - kAllLedFirst;
    for (std::size_t ch = 0; ch < 16; ++ch) regs_[kLed0 + 4 * ch + offset] = value;
  } else if (address > kLastLed && address < kAllLedFirst) {
    ++reserved_writes_;
  } else if (address != 0xFF) {  // 0xFF is the test mode register: not for users
    regs_[address] = value;
  }
}

bool Pca9685Model::full_off(std::size_t ch) const { return (regs_[kLed0 + 4 * ch + 3] & kFull) != 0; }
bool Pca9685Model::full_on(std::size_t ch) const { return (regs_[kLed0 + 4 * ch + 1] & kFull) != 0; }
std::uint16_t Pca9685Model::on_count(std::size_t ch) const {
  return static_cast<std::uint16_t>(regs_[kLed0 + 4 * ch] | ((regs_[kLed0 + 4 * ch + 1] & 0x0Fu) << 8));
}
std::uint16_t Pca9685Model::off_count(std::size_t ch) const {
  return static_cast<std::uint16_t>(regs_[kLed0 + 4 * ch + 2] | ((regs_[kLed0 + 4 * ch + 3] & 0x0Fu) << 8));
}

std::uint32_t Pca9685Model::high_counts(std::size_t ch) const {
  if (sleeping() || !outputs_enabled_ || full_off(ch)) return 0;
  if (full_on(ch)) return 4096;
  return (off_count(ch) + 4096u - on_count(ch)) % 4096u;
}

std::uint64_t Pca9685Model::high_ns(std::size_t ch) const {
  return std::uint64_t{high_counts(ch)} * (prescale() + 1u) * 1000000000ULL / osc_hz_;
}

std::uint64_t Pca9685Model::period_ns() const {
  return std::uint64_t{4096} * (prescale() + 1u) * 1000000000ULL / osc_hz_;
}

}  // namespace mien::hal
