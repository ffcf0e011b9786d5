// The LED face's output stage: a FrameSink that draws the face (led_face.hpp)
// and shows it on the board's MAX7219 chain over GPIO lines found by name.
#pragma once
#include <array>
#include <ostream>
#include <vector>

#include "mien/rig/board.hpp"
#include "mien/hal/frame_sink.hpp"
#include "mien/rig/led_face.hpp"
#include "mien/rig/max7219_driver.hpp"

namespace mien::rig {

// The rows each module of the chain shows for a face (mouth_k: columns 8k..8k+7).
std::vector<std::array<std::uint8_t, 8>> chain_rows(const rig::LedConfig& led, const FaceBitmaps& face);

class LedOutput final : public hal::FrameSink {
 public:
  LedOutput(const rig::BoardConfig& board, hal::GpioLines& lines) : board_(board), lines_(lines), driver_(lines, board.led.chain.size()) {}
  // Requests the three lines by name and initialises the chain. false: one
  // line on err says which line and why.
  bool start(std::ostream& err);
  bool write(const Frame& frame) override;
  // Blank the LEDs, shut the chain down, release the lines.
  void stop();
  std::size_t gpio_writes() const { return driver_.writes(); }

 private:
  const rig::BoardConfig& board_;
  hal::GpioLines& lines_;
  Max7219Driver driver_;
  bool started_ = false;
};

}  // namespace mien::rig
