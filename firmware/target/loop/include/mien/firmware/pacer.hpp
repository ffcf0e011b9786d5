// The output ticks' deadlines: tick k is due at start + k·10^6/hz µs,
// computed exactly (whole µs plus a remainder in 1/hz µs, Bresenham style)
// instead of by adding a rounded period, so a late tick or a rate that does
// not divide 10^6 never accumulates into drift. Deadlines are modulo 2^32
// like hal::Clock's counter and are compared with wrap-safe differences.
#pragma once
#include <cstdint>

namespace mien::firmware {

class OutputPacer {
 public:
  // hz: output ticks per second, 1..65535.
  OutputPacer(std::uint32_t start_us, std::uint16_t hz)
      : deadline_(start_us), hz_(hz == 0 ? 1u : hz), whole_us_(1000000u / hz_), remainder_step_(1000000u % hz_) {}

  // The deadline of the current tick (µs, modulo 2^32).
  std::uint32_t deadline_us() const { return deadline_; }
  // The deadline of the tick after it.
  std::uint32_t next_deadline_us() const { return deadline_ + whole_us_ + (remainder_ + remainder_step_ >= hz_ ? 1u : 0u); }
  // Moves to the next tick.
  void advance() {
    deadline_ += whole_us_;
    remainder_ += remainder_step_;
    if (remainder_ >= hz_) {
      remainder_ -= hz_;
      ++deadline_;
    }
  }
  // µs from the current tick's deadline to now_us: < 0 early, >= 0 due.
  std::int32_t lateness_us(std::uint32_t now_us) const { return static_cast<std::int32_t>(now_us - deadline_); }
  std::uint32_t period_us() const { return whole_us_; }  // rounded down

 private:
  std::uint32_t deadline_;
  std::uint32_t hz_;
  std::uint32_t whole_us_;        // floor(10^6 / hz)
  std::uint32_t remainder_step_;  // 10^6 mod hz, in 1/hz µs
  std::uint32_t remainder_ = 0;   // in 1/hz µs, < hz
};

}  // namespace mien::firmware
