// The LED face's output stage: a FrameSink that draws the face (led_face.hpp),
// turns each module's picture by its orientation, and shows it on the
// board's MAX7219 chain: over spidev (bus "spi"), or bit-banged over three
// GPIO lines found by name (bus "gpio", and the capture of either).
#pragma once
#include <array>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "mien/hal/bitbang_spi_bus.hpp"
#include "mien/hal/frame_sink.hpp"
#include "mien/rig/board.hpp"
#include "mien/rig/led_face.hpp"
#include "mien/rig/max7219_driver.hpp"

namespace mien::rig {

// The rows each module of the chain shows for a face (mouth_k: columns
// 8k..8k+7), each turned by its orientation.
std::vector<std::array<std::uint8_t, 8>> chain_rows(const rig::LedConfig& led, const FaceBitmaps& face);
// One 8x8 picture (bit 7 = leftmost column) turned clockwise, then mirrored.
std::array<std::uint8_t, 8> orient(const std::array<std::uint8_t, 8>& rows, LedOrientation o);
// The three pins (MOSI, SCLK, CS) an SPI device drives, as a GPIO capture
// names them: GPIO10 GPIO11 GPIO8 for a Pi's /dev/spidev0.0 (CE1: GPIO7).
std::array<std::string, 3> spi_pin_names(const std::string& spi_device);

class LedOutput final : public hal::FrameSink {
 public:
  // Bit-banged over lines: names = {din, clk, load} (the board's by default).
  LedOutput(const rig::BoardConfig& board, hal::GpioLines& lines);
  LedOutput(const rig::BoardConfig& board, hal::GpioLines& lines, std::array<std::string, 3> names);
  // Over an SPI device (the board's spi_device and speed).
  LedOutput(const rig::BoardConfig& board, hal::SpiBus& spi);
  // Requests the lines or opens the SPI device, and initialises the chain.
  // false: one line on err says what and why.
  bool start(std::ostream& err);
  bool write(const Frame& frame) override;
  // Blank the LEDs, shut the chain down, release the lines or the device.
  void stop();
  std::size_t gpio_writes() const { return bitbang_ != nullptr ? bitbang_->writes() : 0; }
  std::size_t spi_transfers() const { return driver_.transfers(); }

 private:
  bool start_lines(std::ostream& err);
  bool start_spi(std::ostream& err);

  const rig::BoardConfig& board_;
  hal::GpioLines* lines_ = nullptr;
  std::array<std::string, 3> names_;
  std::unique_ptr<hal::BitbangSpiBus> bitbang_;
  hal::SpiBus& bus_;
  Max7219Driver driver_;
  bool started_ = false;
};

}  // namespace mien::rig
