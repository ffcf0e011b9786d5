// The servo head's output stage: a FrameSink that maps each frame to limited
// pulses (servo_map.hpp), places them on the board's channels and hands them
// to the HID writer. On a (re)connect it re-arms every limiter from the
// failsafe position, so the head never jumps.
#pragma once
#include <cstdint>
#include <vector>

#include "mien/rig/board.hpp"
#include "mien/hal/frame_sink.hpp"
#include "mien/rig/hid_writer.hpp"
#include "mien/rig/servo_map.hpp"

namespace mien::rig {

// Per channel (0..highest used), what the failsafe report carries.
std::vector<std::uint16_t> failsafe_table(const std::vector<rig::Servo>& servos);

class ServoOutput final : public hal::FrameSink {
 public:
  ServoOutput(const rig::BoardConfig& board, HidLink& link, HidWriter& writer);
  bool write(const Frame& frame) override;  // false only when the link is fatal
  const ServoMapper& mapper() const { return mapper_; }

 private:
  ServoMapper mapper_;
  HidLink& link_;
  HidWriter& writer_;
  std::uint32_t generation_ = 0;
  std::vector<std::uint16_t> pulses_;
  std::vector<std::uint16_t> channels_;
};

}  // namespace mien::rig
