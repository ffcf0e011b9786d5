// An SpiBus bit-banged over three GpioLines (MOSI, SCLK, CS) already
// requested by the caller: for a MAX7219 chain wired to other pins than the
// SPI controller's, and for the GPIO capture of an SPI board (the pin
// changes the controller would make). Mode 0, MSB first: MOSI set while
// SCLK is low, sampled on SCLK's rising edge; CS low for the transfer, its
// rising edge latches (MAX7219 LOAD). Only line changes are written (each
// is an ioctl on libgpiod). Write-only: rx buffers get zeros.
#pragma once
#include <cstddef>

#include "mien/hal/gpio_lines.hpp"
#include "mien/hal/spi_bus.hpp"

namespace mien::hal {

class BitbangSpiBus final : public SpiBus {
 public:
  static constexpr std::size_t kMosi = 0, kSclk = 1, kCs = 2;  // line indices as requested

  explicit BitbangSpiBus(GpioLines& lines) : lines_(lines) {}
  // Forces MOSI and SCLK low and CS high (idle). Only mode 0 is offered.
  SpiError open(const char* path, const SpiConfig& config) override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  SpiError transfer(const SpiSegment* segments, std::size_t count) override;
  // Line changes written since construction.
  std::size_t writes() const { return writes_; }

 private:
  bool set(std::size_t line, bool high);

  GpioLines& lines_;
  bool open_ = false;
  bool level_[3] = {false, false, false};
  bool known_ = false;  // the levels above are the lines' levels
  std::size_t writes_ = 0;
};

}  // namespace mien::hal
