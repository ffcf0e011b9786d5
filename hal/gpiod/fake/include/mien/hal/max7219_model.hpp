// A daisy chain of MAX7219 8x8 LED drivers, fed line edges (DIN, CLK, LOAD)
// and decoding the register writes back into bitmaps, as the chips would:
// DIN is sampled on CLK's rising edge into a 16-bit shift register per chip
// (MSB first; a chip's bit 15 shifts on into the next chip), and every chip
// latches its word on LOAD's rising edge: bits 11..8 register, 7..0 data.
// Registers (datasheet): 0x00 no-op, 0x01..0x08 digit (row) 0..7, 0x09
// decode mode, 0x0A intensity, 0x0B scan limit, 0x0C shutdown, 0x0F test.
// Module 0 is the one whose DIN is wired to the GPIO line.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mien::hal {

struct Max7219State {
  std::array<std::uint8_t, 8> rows{};  // digit register n+1; bit 7 = leftmost column
  std::uint8_t decode_mode = 0;
  std::uint8_t intensity = 0;
  std::uint8_t scan_limit = 0;
  bool shutdown = true;  // power-up state: shut down
  bool display_test = false;
  std::size_t latches = 0;  // words latched (no-ops excluded)
};

class Max7219Chain {
 public:
  Max7219Chain(std::size_t modules, std::size_t din_line, std::size_t clk_line, std::size_t load_line);
  void on_change(std::size_t line, bool high);
  // One SPI transfer as the chain sees it (mode 0, MSB first): LOAD/CS low,
  // every bit on DIN clocked in on CLK's rising edge, LOAD/CS high.
  void on_spi_transfer(const std::vector<std::uint8_t>& bytes);
  const Max7219State& module(std::size_t i) const { return modules_[i]; }
  std::size_t size() const { return modules_.size(); }
  std::size_t bits_clocked() const { return bits_; }
  std::size_t loads() const { return loads_; }
  // What a module shows: its rows when on, blank when shut down (test lights all).
  std::array<std::uint8_t, 8> visible(std::size_t i) const;

 private:
  std::vector<Max7219State> modules_;
  std::vector<std::uint16_t> shift_;
  std::size_t din_, clk_, load_;
  bool din_level_ = false, clk_level_ = false, load_level_ = false;
  std::size_t bits_ = 0, loads_ = 0;
};

}  // namespace mien::hal
