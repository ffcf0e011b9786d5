// Simulated time: a clock that stands still until the loop waits, and then
// jumps to the deadline. A paced run on it does exactly what it does on the
// steady clock, in no time: `mien stream --capture` (a minute of frames in
// milliseconds), and the host tests (tests/support/fake_clock.hpp adds a
// hand-driven advance). Freestanding.
#pragma once
#include <cstdint>

#include "mien/hal/clock.hpp"

namespace mien::hal {

class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(std::uint32_t start_us = 0) : now_(start_us) {}
  std::uint32_t now_us() override { return now_; }
  void wait_until_us(std::uint32_t deadline_us) override {
    if (static_cast<std::int32_t>(deadline_us - now_) > 0) now_ = deadline_us;
  }

 private:
  std::uint32_t now_;
};

}  // namespace mien::hal
