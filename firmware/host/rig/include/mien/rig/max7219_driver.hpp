// A chain of MAX7219 8x8 modules bit-banged over three GpioLines (DIN, CLK,
// LOAD): 16-bit words MSB first, DIN sampled on CLK's rising edge, latched
// on LOAD's rising edge, the word for the farthest module shifted first.
// Only line changes are written (each is an ioctl on libgpiod), and a row
// is sent only when some module's row changed.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mien/hal/gpio_lines.hpp"

namespace mien::rig {

class Max7219Driver {
 public:
  static constexpr std::size_t kDin = 0, kClk = 1, kLoad = 2;  // line indices as requested

  Max7219Driver(hal::GpioLines& lines, std::size_t modules) : lines_(lines), shown_(modules), modules_(modules) {}
  // Display test off, no decode, scan all 8 rows, intensity, on; rows cleared.
  bool init(std::uint8_t intensity);
  // rows[m] for module m of the chain (0 = wired to DIN).
  bool show(const std::vector<std::array<std::uint8_t, 8>>& rows);
  // Rows cleared, then shut down (register 0x0C = 0).
  bool blank();
  std::size_t writes() const { return writes_; }

 private:
  bool set(std::size_t line, bool high);
  bool shift_word(std::uint8_t reg, std::uint8_t data);
  // One word for every module (farthest first), then latch.
  bool write_all(const std::vector<std::uint16_t>& words_by_module);
  bool write_register(std::uint8_t reg, std::uint8_t data);

  hal::GpioLines& lines_;
  std::vector<std::array<std::uint8_t, 8>> shown_;
  std::size_t modules_;
  bool level_[3] = {false, false, false};
  bool known_ = false;  // the levels above are the lines' levels
  std::size_t writes_ = 0;
};

}  // namespace mien::rig
