// The output ticks' deadlines: tick k is due at start + k·10^6/hz µs,
// computed exactly (whole µs plus a remainder in 1/hz µs, Bresenham style)
// instead of by adding a rounded period, so a late tick or a rate that does
// not divide 10^6 never accumulates into drift. Deadlines are modulo 2^32
// like hal::Clock's counter and are compared with wrap-safe differences.
#pragma once
#include <cstdint>

#include "mien/firmware/exact_step.hpp"

namespace mien::firmware {

class OutputPacer {
 public:
  // hz: output ticks per second, 1..65535.
  OutputPacer(std::uint32_t start_us, std::uint16_t hz) : deadline_(start_us, 1000000u, hz) {}

  // The deadline of the current tick (µs, modulo 2^32).
  std::uint32_t deadline_us() const { return deadline_.value(); }
  // The deadline of the tick after it.
  std::uint32_t next_deadline_us() const { return deadline_.next(); }
  // Moves to the next tick.
  void advance() { deadline_.advance(); }
  // µs from the current tick's deadline to now_us: < 0 early, >= 0 due.
  std::int32_t lateness_us(std::uint32_t now_us) const { return static_cast<std::int32_t>(now_us - deadline_.value()); }
  std::uint32_t period_us() const { return deadline_.whole(); }  // rounded down

 private:
  ExactStep<std::uint32_t> deadline_;  // µs, 10^6/hz per tick
};

}  // namespace mien::firmware
