// A chain of MAX7219 8x8 modules on an SPI bus: spidev on the SPI pins, or
// bit-banged over three GPIO lines (hal::BitbangSpiBus). Each register
// write is one transfer of 16-bit words, MSB first, the word for the
// farthest module first, latched by chip select's (LOAD's) rising edge. A
// row is sent only when some module's row changed.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mien/hal/spi_bus.hpp"

namespace mien::rig {

class Max7219Driver {
 public:
  Max7219Driver(hal::SpiBus& bus, std::size_t modules) : bus_(bus), shown_(modules), modules_(modules) {}
  // Display test off, no decode, scan all 8 rows, intensity, on; rows cleared.
  bool init(std::uint8_t intensity);
  // rows[m] for module m of the chain (0 = wired to DIN).
  bool show(const std::vector<std::array<std::uint8_t, 8>>& rows);
  // Rows cleared, then shut down (register 0x0C = 0).
  bool blank();
  std::size_t transfers() const { return transfers_; }

 private:
  // One word for every module (farthest first), then latch.
  bool write_all(const std::vector<std::uint16_t>& words_by_module);
  bool write_register(std::uint8_t reg, std::uint8_t data);

  hal::SpiBus& bus_;
  std::vector<std::array<std::uint8_t, 8>> shown_;
  std::size_t modules_;
  std::size_t transfers_ = 0;
};

}  // namespace mien::rig
