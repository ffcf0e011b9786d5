#include "mien/rig/max7219_driver.hpp"

namespace mien::rig {

bool Max7219Driver::write_all(const std::vector<std::uint16_t>& words) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(2 * modules_);
  for (std::size_t m = modules_; m-- > 0;) {
    bytes.push_back(static_cast<std::uint8_t>(words[m] >> 8));
    bytes.push_back(static_cast<std::uint8_t>(words[m] & 0xFFu));
  }
  hal::SpiSegment segment;
  segment.tx = bytes.data();
  segment.size = static_cast<std::uint32_t>(bytes.size());
  ++transfers_;
  return bus_.transfer(&segment, 1) == hal::SpiError::none;
}

bool Max7219Driver::write_register(std::uint8_t reg, std::uint8_t data) {
  return write_all(std::vector<std::uint16_t>(modules_, static_cast<std::uint16_t>((reg << 8) | data)));
}

bool Max7219Driver::init(std::uint8_t intensity) {
  bool ok = write_register(0x0F, 0x00)    // display test off
       && write_register(0x09, 0x00)       // no BCD decode: raw rows
       && write_register(0x0B, 0x07)       // scan all eight rows
       && write_register(0x0A, static_cast<std::uint8_t>(intensity & 0x0Fu));
  for (std::uint8_t r = 1; ok && r <= 8; ++r) ok = write_register(r, 0x00);
  for (auto& m : shown_) m.fill(0);
  return ok && write_register(0x0C, 0x01);  // on
}

bool Max7219Driver::show(const std::vector<std::array<std::uint8_t, 8>>& rows) {
  std::vector<std::uint16_t> words(modules_);
  for (std::size_t r = 0; r < 8; ++r) {
    bool changed = false;
    for (std::size_t m = 0; m < modules_; ++m) changed = changed || rows[m][r] != shown_[m][r];
    if (!changed) continue;
    for (std::size_t m = 0; m < modules_; ++m) words[m] = static_cast<std::uint16_t>(((r + 1) << 8) | rows[m][r]);
    if (!write_all(words)) return false;
    for (std::size_t m = 0; m < modules_; ++m) shown_[m][r] = rows[m][r];
  }
  return true;
}

bool Max7219Driver::blank() {
  bool ok = true;
  for (std::uint8_t r = 1; ok && r <= 8; ++r) ok = write_register(r, 0x00);
  for (auto& m : shown_) m.fill(0);
  return ok && write_register(0x0C, 0x00);
}

}  // namespace mien::rig
