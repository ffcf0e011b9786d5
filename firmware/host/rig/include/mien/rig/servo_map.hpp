// Parameters to servo pulses, on the host, before anything is sent: the
// board's sources and response curve give a drive, the drive a target pulse
// inside the soft limits, and a per-servo limiter moves the commanded pulse
// towards it within the servo's maximum speed and acceleration. A board file
// can never command a pulse outside [pulse_min_us, pulse_max_us].
// Units: pulses in 0.25 µs ("qus", the HID protocol's unit); the limiter's
// state in Q8 qus (1/1024 µs) per tick and per tick².
#pragma once
#include <cstdint>
#include <vector>

#include "mien/rig/board.hpp"
#include "mien/engine/engine.hpp"

namespace mien::rig {

inline constexpr std::uint16_t kQusPerUs = 4;

// s = clamp(sum of weight x parameter, -1, 1), then the curve on |s|. Q14.
q14 servo_drive(const rig::Servo& servo, const Frame& frame);
// The pulse the drive asks for (qus), inside the soft limits: neutral at 0,
// pulse_max_us at +1 and pulse_min_us at -1 (swapped when inverted).
std::uint16_t target_pulse_qus(const rig::Servo& servo, q14 drive);
// What a failsafe report carries for the servo (hid_protocol.hpp).
std::uint16_t failsafe_value(const rig::Servo& servo);

// Rate and acceleration limiter for one servo at a tick rate.
class SlewLimiter {
 public:
  SlewLimiter(const rig::Servo& servo, unsigned tick_hz);
  // Starts from a known position at rest (power-up, re-arm after a replug).
  void reset(std::uint16_t pulse_qus);
  // One tick towards target; returns the commanded pulse (qus), always
  // within the soft limits.
  std::uint16_t step(std::uint16_t target_qus);
  std::uint16_t position_qus() const;
  std::int64_t velocity_q8() const { return velocity_; }
  std::int64_t max_velocity_q8() const { return vmax_; }
  std::int64_t max_accel_q8() const { return amax_; }

 private:
  std::int64_t position_ = 0;  // Q8 qus
  std::int64_t velocity_ = 0;  // Q8 qus per tick
  std::int64_t vmax_;          // Q8 qus per tick, >= 1
  std::int64_t amax_;          // Q8 qus per tick², >= 1
  std::int64_t low_, high_;    // soft limits, Q8 qus
};

// Every servo of a board: frame in, one pulse per servo out.
class ServoMapper {
 public:
  ServoMapper(const std::vector<rig::Servo>& servos, unsigned tick_hz);
  // Resets every limiter to the pulse the servo is at after a failsafe (its
  // neutral; for hold and limp the last commanded pulse) at rest.
  void rearm_from_failsafe();
  // pulses[i] for servos[i], limited.
  void map(const Frame& frame, std::vector<std::uint16_t>& pulses_qus);
  const std::vector<rig::Servo>& servos() const { return servos_; }
  std::uint16_t position_qus(std::size_t i) const { return limiters_[i].position_qus(); }

 private:
  std::vector<rig::Servo> servos_;
  std::vector<SlewLimiter> limiters_;
};

}  // namespace mien::rig
