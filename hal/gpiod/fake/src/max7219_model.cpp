#include "mien/hal/max7219_model.hpp"

namespace mien::hal {

Max7219Chain::Max7219Chain(std::size_t modules, std::size_t din_line, std::size_t clk_line, std::size_t load_line)
    : modules_(modules), shift_(modules, 0), din_(din_line), clk_(clk_line), load_(load_line) {}

void Max7219Chain::on_change(std::size_t line, bool high) {
  if (line == din_) {
    din_level_ = high;
  } else if (line == clk_) {
    if (high && !clk_level_) {
      ++bits_;
      std::uint16_t carry = din_level_ ? 1 : 0;
      for (auto& word : shift_) {
        const auto out = static_cast<std::uint16_t>(word >> 15);
        word = static_cast<std::uint16_t>((word << 1) | carry);
        carry = out;
      }
    }
    clk_level_ = high;
  } else if (line == load_) {
    if (high && !load_level_) {
      ++loads_;
      for (std::size_t m = 0; m < modules_.size(); ++m) {
        Max7219State& s = modules_[m];
        const auto reg = static_cast<std::uint8_t>((shift_[m] >> 8) & 0x0Fu);
        const auto data = static_cast<std::uint8_t>(shift_[m] & 0xFFu);
        if (reg == 0x00) continue;
        ++s.latches;
        if (reg >= 0x01 && reg <= 0x08) s.rows[reg - 1u] = data;
        else if (reg == 0x09) s.decode_mode = data;
        else if (reg == 0x0A) s.intensity = static_cast<std::uint8_t>(data & 0x0Fu);
        else if (reg == 0x0B) s.scan_limit = static_cast<std::uint8_t>(data & 0x07u);
        else if (reg == 0x0C) s.shutdown = (data & 1u) == 0;
        else if (reg == 0x0F) s.display_test = (data & 1u) != 0;
      }
    }
    load_level_ = high;
  }
}

std::array<std::uint8_t, 8> Max7219Chain::visible(std::size_t i) const {
  const Max7219State& s = modules_[i];
  std::array<std::uint8_t, 8> out{};
  if (s.display_test) {
    out.fill(0xFF);
    return out;
  }
  if (s.shutdown) return out;
  for (std::size_t r = 0; r <= s.scan_limit; ++r) out[r] = s.rows[r];
  return out;
}

void Max7219Chain::on_spi_transfer(const std::vector<std::uint8_t>& bytes) {
  on_change(load_, false);
  for (const std::uint8_t byte : bytes)
    for (int bit = 7; bit >= 0; --bit) {
      on_change(din_, ((byte >> bit) & 1u) != 0);
      on_change(clk_, true);
      on_change(clk_, false);
    }
  on_change(load_, true);
}

}  // namespace mien::hal
