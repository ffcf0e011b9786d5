#include "mien/rig/servo_output.hpp"

#include <algorithm>

namespace mien::rig {
namespace {

std::size_t channel_count(const std::vector<rig::Servo>& servos) {
  std::size_t n = 0;
  for (const auto& s : servos) n = std::max<std::size_t>(n, s.channel + 1u);
  return n;
}

}  // namespace

std::vector<std::uint16_t> failsafe_table(const std::vector<rig::Servo>& servos) {
  // Channels no servo uses: hold, i.e. left alone (what "no change" is in a frame).
  std::vector<std::uint16_t> t(channel_count(servos), hal::hidp::kFailsafeHold);
  for (const auto& s : servos) t[s.channel] = failsafe_value(s);
  return t;
}

ServoOutput::ServoOutput(const rig::BoardConfig& board, HidLink& link, HidWriter& writer)
    : mapper_(board.servos, board.tick_hz), link_(link), writer_(writer),
      channels_(channel_count(board.servos), hal::hidp::kNoChange) {}  // unused channels: "no change" in every frame

bool ServoOutput::write(const Frame& frame) {
  if (link_.fatal()) return false;
  writer_.poll();
  const std::uint32_t generation = link_.generation();
  if (generation != generation_) {
    mapper_.rearm(link_.rearm_plan());
    generation_ = generation;
  }
  mapper_.map(frame, pulses_);
  for (std::size_t i = 0; i < pulses_.size(); ++i) channels_[mapper_.servos()[i].channel] = pulses_[i];
  writer_.submit(channels_, static_cast<std::uint32_t>(frame.tick), generation);
  return !link_.fatal();
}

}  // namespace mien::rig
