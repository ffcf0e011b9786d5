// The servo rigs of the link tests (tests/firmware/host/rig: the Maestro and
// PCA9685 links): servos fast enough to reach any target within one tick at
// the boards' 50 Hz, each driven by one engine parameter at full weight.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "mien/rig/board.hpp"

namespace mien::test {

// pulse_min_us..pulse_max_us around a neutral of 1500 µs.
inline rig::Servo link_test_servo(const char* name, std::uint8_t channel, rig::Failsafe failsafe, std::size_t param,
                                  std::uint16_t pulse_min_us, std::uint16_t pulse_max_us) {
  rig::Servo s;
  s.name = name;
  s.channel = channel;
  s.pulse_min_us = pulse_min_us;
  s.pulse_max_us = pulse_max_us;
  s.pulse_neutral_us = 1500;
  s.max_speed_us_per_s = 4000;
  s.max_accel_us_per_s2 = 100000;
  s.failsafe = failsafe;
  s.sources = {rig::Source{param, kOne}};
  return s;
}

// A board named "test" on transport at 50 Hz.
inline rig::BoardConfig link_test_board(rig::Transport transport, std::vector<rig::Servo> servos) {
  rig::BoardConfig b;
  b.name = "test";
  b.transport = transport;
  b.tick_hz = 50;
  b.servos = std::move(servos);
  return b;
}

}  // namespace mien::test
