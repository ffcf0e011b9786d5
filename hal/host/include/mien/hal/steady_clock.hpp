// The hosted Clock: std::chrono::steady_clock, microseconds modulo 2^32.
#pragma once
#include "mien/hal/clock.hpp"

namespace mien::hal {

class SteadyClock final : public Clock {
 public:
  // spin_us 0: a real-time thread's clock, which sleeps all the way (its
  // wake-up has no timer slack, and a spin would yield to no one: a SCHED_FIFO
  // thread's yield lets only its own priority run).
  explicit SteadyClock(std::int32_t spin_us = 1000) : spin_us_(spin_us) {}
  std::uint32_t now_us() override;
  // Sleeps to within spin_us of the deadline, then spins: a sleep alone
  // overshoots by the scheduler's slack (often 50–100 µs+ for SCHED_OTHER).
  void wait_until_us(std::uint32_t deadline_us) override;
  void set_spin_us(std::int32_t spin_us) { spin_us_ = spin_us; }

 private:
  std::int32_t spin_us_;
};

}  // namespace mien::hal
