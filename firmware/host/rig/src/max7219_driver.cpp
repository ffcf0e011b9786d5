#include "mien/rig/max7219_driver.hpp"

namespace mien::rig {

bool Max7219Driver::set(std::size_t line, bool high) {
  if (known_ && level_[line] == high) return true;
  ++writes_;
  level_[line] = high;
  return lines_.set(line, high);
}

bool Max7219Driver::shift_word(std::uint8_t reg, std::uint8_t data) {
  const auto word = static_cast<std::uint16_t>((reg << 8) | data);
  for (int bit = 15; bit >= 0; --bit) {
    if (!set(kDin, ((word >> bit) & 1u) != 0)) return false;
    if (!set(kClk, true) || !set(kClk, false)) return false;
  }
  return true;
}

bool Max7219Driver::write_all(const std::vector<std::uint16_t>& words) {
  if (!set(kLoad, false)) return false;
  for (std::size_t m = modules_; m-- > 0;)
    if (!shift_word(static_cast<std::uint8_t>(words[m] >> 8), static_cast<std::uint8_t>(words[m] & 0xFFu))) return false;
  return set(kLoad, true);
}

bool Max7219Driver::write_register(std::uint8_t reg, std::uint8_t data) {
  return write_all(std::vector<std::uint16_t>(modules_, static_cast<std::uint16_t>((reg << 8) | data)));
}

bool Max7219Driver::init(std::uint8_t intensity) {
  // The lines start low (request_outputs); force every level once.
  known_ = false;
  bool ok = set(kDin, false) && set(kClk, false) && set(kLoad, true);
  known_ = true;
  ok = ok && write_register(0x0F, 0x00)    // display test off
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
