#include "mien/hal/steady_clock.hpp"

#include <chrono>
#include <cstdint>
#include <thread>

namespace mien::hal {

std::uint32_t SteadyClock::now_us() {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
      std::chrono::steady_clock::now().time_since_epoch());
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(us.count()));
}

void SteadyClock::wait_until_us(std::uint32_t deadline_us) {
  for (;;) {
    const std::int32_t left = static_cast<std::int32_t>(deadline_us - now_us());
    if (left <= 0) return;
    if (left > spin_us_) std::this_thread::sleep_for(std::chrono::microseconds(left - spin_us_));
    else std::this_thread::yield();
  }
}

}  // namespace mien::hal
