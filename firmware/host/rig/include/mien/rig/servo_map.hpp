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

// Where each servo is when the link (re)arms, as the device said (its status
// report at connect) and the host remembers (the frames it sent last).
struct RearmPlan {
  // The device is still armed at a frame the host sent moments ago (a short
  // USB glitch): no failsafe was sent, every servo is where that frame put it.
  bool resume = false;
  // The device kept power since the host last armed it (armed or in
  // failsafe, not freshly powered up): held servos are still at their pulse.
  bool kept_power = false;
  // Per channel, the pulse the device outputs (qus) when known: the values
  // of the frame it last applied. Empty, 0 or 0xFFFF: unknown.
  std::vector<std::uint16_t> channel_pulses;
};

// Rate and acceleration limiter for one servo at a tick rate.
class SlewLimiter {
 public:
  SlewLimiter(const rig::Servo& servo, unsigned tick_hz);
  // Starts from a known position at rest (power-up, re-arm after a replug).
  void reset(std::uint16_t pulse_qus);
  // Starts at rest from a position that is only assumed (a servo that was
  // unpowered): a quarter of the speed and acceleration until it first
  // reaches its target, or for slow_ticks at most.
  void reset_slow(std::uint16_t pulse_qus, std::uint32_t slow_ticks);
  bool slow() const { return slow_ticks_left_ > 0; }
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
  std::uint32_t slow_ticks_left_ = 0;  // > 0: the slow re-arm ramp
};

// Every servo of a board: frame in, one pulse per servo out.
class ServoMapper {
 public:
  ServoMapper(const std::vector<rig::Servo>& servos, unsigned tick_hz);
  // Resets every limiter at rest to where its servo is (RearmPlan):
  // resumed: the pulse the device applied last; neutral failsafe: neutral;
  // hold with the device powered throughout: the held pulse; otherwise (a
  // limp servo, or hold after a power loss) the position is unknown: from
  // neutral, slowly (reset_slow for 2 s), never from the last pulse sent.
  void rearm(const RearmPlan& plan);
  // rearm() for a device that kept power, knowing only the pulses commanded last.
  void rearm_from_failsafe();
  // pulses[i] for servos[i], limited.
  void map(const Frame& frame, std::vector<std::uint16_t>& pulses_qus);
  const std::vector<rig::Servo>& servos() const { return servos_; }
  std::uint16_t position_qus(std::size_t i) const { return limiters_[i].position_qus(); }
  bool slow(std::size_t i) const { return limiters_[i].slow(); }

 private:
  std::vector<rig::Servo> servos_;
  std::vector<SlewLimiter> limiters_;
  unsigned tick_hz_;
};

}  // namespace mien::rig
