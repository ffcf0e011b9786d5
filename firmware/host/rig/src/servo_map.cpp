#include "mien/rig/servo_map.hpp"

#include <algorithm>

#include "mien/hal/hid_protocol.hpp"

namespace mien::rig {
namespace {

std::int64_t isqrt(std::int64_t v) {
  if (v <= 0) return 0;
  auto x = static_cast<std::uint64_t>(v);
  std::uint64_t r = 0, bit = std::uint64_t{1} << 62;
  while (bit > x) bit >>= 2;
  while (bit != 0) {
    if (x >= r + bit) {
      x -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<std::int64_t>(r);
}

q14 apply_curve(rig::Curve c, q14 s) {  // s in [0, 1], Q14
  switch (c) {
    case rig::Curve::linear: return s;
    case rig::Curve::ease_in: return mul_q14(s, s);
    case rig::Curve::ease_out: {
      const q14 u = kOne - s;
      return kOne - mul_q14(u, u);
    }
    case rig::Curve::smoothstep: {
      const q14 s2 = mul_q14(s, s);
      return 3 * s2 - 2 * mul_q14(s2, s);
    }
  }
  return s;
}

}  // namespace

q14 servo_drive(const rig::Servo& servo, const Frame& frame) {
  std::int64_t sum = 0;  // Q28
  for (const auto& src : servo.sources) sum += static_cast<std::int64_t>(src.weight) * frame.value[src.param];
  q14 s = static_cast<q14>(std::clamp<std::int64_t>((sum + (1 << 13)) >> 14, -kOne, kOne));
  const bool negative = s < 0;
  s = apply_curve(servo.curve, negative ? -s : s);
  return negative ? -s : s;
}

std::uint16_t target_pulse_qus(const rig::Servo& servo, q14 drive) {
  if (servo.invert) drive = -drive;
  const std::int64_t neutral = std::int64_t{servo.pulse_neutral_us} * kQusPerUs;
  const std::int64_t span = drive >= 0 ? std::int64_t{servo.pulse_max_us} * kQusPerUs - neutral
                                       : neutral - std::int64_t{servo.pulse_min_us} * kQusPerUs;
  const std::int64_t p = neutral + (drive * span + (drive >= 0 ? (1 << 13) : -(1 << 13))) / kOne;
  return static_cast<std::uint16_t>(
      std::clamp<std::int64_t>(p, std::int64_t{servo.pulse_min_us} * kQusPerUs, std::int64_t{servo.pulse_max_us} * kQusPerUs));
}

std::uint16_t failsafe_value(const rig::Servo& servo) {
  switch (servo.failsafe) {
    case rig::Failsafe::hold: return hal::hidp::kFailsafeHold;
    case rig::Failsafe::limp: return hal::hidp::kFailsafeLimp;
    case rig::Failsafe::neutral: return static_cast<std::uint16_t>(servo.pulse_neutral_us * kQusPerUs);
  }
  return hal::hidp::kFailsafeLimp;
}

SlewLimiter::SlewLimiter(const rig::Servo& servo, unsigned tick_hz) {
  const auto hz = static_cast<std::int64_t>(tick_hz);
  // µs/s -> Q8 qus per tick: x 4 x 256 / hz; µs/s² -> per tick²: / hz².
  vmax_ = std::max<std::int64_t>(1, std::int64_t{servo.max_speed_us_per_s} * kQusPerUs * 256 / hz);
  amax_ = std::max<std::int64_t>(1, std::int64_t{servo.max_accel_us_per_s2} * kQusPerUs * 256 / (hz * hz));
  low_ = std::int64_t{servo.pulse_min_us} * kQusPerUs * 256;
  high_ = std::int64_t{servo.pulse_max_us} * kQusPerUs * 256;
  position_ = std::int64_t{servo.pulse_neutral_us} * kQusPerUs * 256;
}

void SlewLimiter::reset(std::uint16_t pulse_qus) {
  position_ = std::clamp<std::int64_t>(std::int64_t{pulse_qus} * 256, low_, high_);
  velocity_ = 0;
  slow_ticks_left_ = 0;
}

void SlewLimiter::reset_slow(std::uint16_t pulse_qus, std::uint32_t slow_ticks) {
  reset(pulse_qus);
  slow_ticks_left_ = slow_ticks;
}

std::uint16_t SlewLimiter::position_qus() const { return static_cast<std::uint16_t>((position_ + 128) >> 8); }

std::uint16_t SlewLimiter::step(std::uint16_t target_qus) {
  const std::int64_t target = std::clamp<std::int64_t>(std::int64_t{target_qus} * 256, low_, high_);
  const std::int64_t d = target - position_;
  const std::int64_t dist = d < 0 ? -d : d;
  // The slow re-arm ramp: a quarter of both limits (at least 1 Q8 qus).
  const bool slow = slow_ticks_left_ > 0;
  const std::int64_t vmax = slow ? std::max<std::int64_t>(1, vmax_ / 4) : vmax_;
  const std::int64_t amax = slow ? std::max<std::int64_t>(1, amax_ / 4) : amax_;
  // The fastest speed that can still stop at the target, braking at amax
  // per tick: v + (v - a) + ... <= d, i.e. v <= (sqrt(a² + 8ad) - a) / 2.
  const std::int64_t brake = (isqrt(amax * amax + 8 * amax * dist) - amax) / 2;
  const std::int64_t allowed = std::min(vmax, brake);
  const std::int64_t wanted = d < 0 ? -allowed : allowed;
  const std::int64_t dv = std::clamp(wanted - velocity_, -amax, amax);
  velocity_ += dv;
  const std::int64_t speed = velocity_ < 0 ? -velocity_ : velocity_;
  if (slow) --slow_ticks_left_;
  if (dist <= speed && speed <= amax && (d == 0 || (d < 0) == (velocity_ < 0))) {
    slow_ticks_left_ = 0;  // arrived: the position is known from here on
    position_ = target;  // arrives this tick, slow enough to stop
    velocity_ = 0;
  } else {
    position_ += velocity_;
  }
  if (position_ < low_ || position_ > high_) {  // never outside the soft limits
    position_ = std::clamp(position_, low_, high_);
    velocity_ = 0;
  }
  return position_qus();
}

ServoMapper::ServoMapper(const std::vector<rig::Servo>& servos, unsigned tick_hz) : servos_(servos), tick_hz_(tick_hz) {
  limiters_.reserve(servos.size());
  for (const auto& s : servos) limiters_.emplace_back(s, tick_hz);
}

void ServoMapper::rearm(const RearmPlan& plan) {
  for (std::size_t i = 0; i < servos_.size(); ++i) {
    const rig::Servo& s = servos_[i];
    const std::uint16_t neutral = static_cast<std::uint16_t>(s.pulse_neutral_us * kQusPerUs);
    const std::uint16_t known = s.channel < plan.channel_pulses.size() ? plan.channel_pulses[s.channel] : 0;
    const bool have = known != hal::hidp::kNoPulse && known != hal::hidp::kNoChange;
    if (plan.resume && have) limiters_[i].reset(known);
    else if (s.failsafe == rig::Failsafe::neutral) limiters_[i].reset(neutral);
    else if (s.failsafe == rig::Failsafe::hold && plan.kept_power && have) limiters_[i].reset(known);
    else limiters_[i].reset_slow(neutral, 2 * tick_hz_);  // where it is, nobody knows
  }
}

void ServoMapper::rearm_from_failsafe() {
  RearmPlan plan;
  plan.kept_power = true;
  for (std::size_t i = 0; i < servos_.size(); ++i) {
    if (plan.channel_pulses.size() <= servos_[i].channel) plan.channel_pulses.resize(servos_[i].channel + 1u, 0);
    plan.channel_pulses[servos_[i].channel] = limiters_[i].position_qus();
  }
  rearm(plan);
}

void ServoMapper::map(const Frame& frame, std::vector<std::uint16_t>& pulses_qus) {
  pulses_qus.resize(servos_.size());
  for (std::size_t i = 0; i < servos_.size(); ++i)
    pulses_qus[i] = limiters_[i].step(target_pulse_qus(servos_[i], servo_drive(servos_[i], frame)));
}

}  // namespace mien::rig
