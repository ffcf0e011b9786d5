#include "mien/engine/generators.hpp"

namespace mien {
namespace {

constexpr Tick ms(std::int32_t milliseconds, std::uint16_t hz) {
  const Tick t = static_cast<Tick>((milliseconds * static_cast<std::int32_t>(hz) + 500) / 1000);
  return t < 1 ? 1 : t;
}
constexpr std::int32_t kFixationSigmaLog2Q16 = 45000;  // σ = 0.48 (natural log): fixations vary ~2x
constexpr std::int32_t kMaxYawTenths = 150;            // ±15°
constexpr std::int32_t kMaxPitchTenths = 100;          // ±10°
constexpr std::int32_t kLargeTenths = 120;             // a saccade of 12° or more may bring a blink
constexpr std::uint8_t kParams[2] = {static_cast<std::uint8_t>(Param::eye_yaw), static_cast<std::uint8_t>(Param::eye_pitch)};

// Tenths of a degree to Q14 of a parameter whose 1.0 is `per_unit` degrees.
std::int16_t to_q14(std::int32_t tenths, std::int32_t per_unit) {
  return static_cast<std::int16_t>((tenths * kOne + (tenths >= 0 ? 5 : -5) * per_unit) / (10 * per_unit));
}

// √(a² + b²) for tenths of a degree (integer Newton steps).
std::int32_t hypot_tenths(std::int32_t a, std::int32_t b) {
  const std::int32_t n = a * a + b * b;
  if (n == 0) return 0;
  std::int32_t x = n > 1 ? n / 2 : 1;
  for (int i = 0; i < 20; ++i) {
    const std::int32_t y = (x + n / x) / 2;
    if (y >= x) break;
    x = y;
  }
  return x;
}

// Main sequence: 21 ms + 2.2 ms per degree (Carpenter 1988), in ticks.
Tick saccade_ticks(std::int32_t amplitude_tenths, Tick hz) {
  const Tick t = static_cast<Tick>(((210 + 22 * amplitude_tenths / 10) * hz + 5000) / 10000);
  return t < 1 ? 1 : t;
}

}  // namespace

void GazeGenerator::configure(const GeneratorConfig& config, const PlanContext& context, BlinkGenerator* blinks) {
  config_ = config;
  context_ = &context;
  blinks_ = blinks;
  rng_.reseed(config.seed, 0x67617a65ULL);  // "gaze"
  // A 0.5° saccade asks for an onset of ~6 s (concatenated_duration); 4 s
  // keeps the chain's ends near and such a step 2/3 as long.
  chain_.reset(Channel::gaze, kParams, 2, ms(4000, config.tick_hz));
  yaw_ = pitch_ = 0;
  next_saccade_ = config.idle_motion ? detail::uniform(rng_, ms(200, config.tick_hz), ms(900, config.tick_hz)) : config.end;
}

// Back to rest from the current fixation by `rest_by`, within `horizon`.
void GazeGenerator::close(Tick s, Tick rest_by, Tick horizon) {
  const Tick back = saccade_ticks(hypot_tenths(yaw_, pitch_), config_.tick_hz);
  const Tick at = rest_by - back - 1;
  chain_.close(at > s ? at : s, back, horizon);
  yaw_ = pitch_ = 0;
}

void GazeGenerator::step() {
  const Tick hz = config_.tick_hz;
  const Tick margin = ms(200, config_.tick_hz);
  const Tick s = next_saccade_;
  // Where the idle gaze must be back at rest: before the next scripted gaze
  // movement (its chain over by then), or by the last frame.
  Tick st = 0, en = 0;
  const bool scripted = context_->next_scripted(Channel::gaze, s, st, en);
  const bool yields = scripted && st - margin < config_.end - 1;
  const Tick rest_by = yields ? st - margin : config_.end - 1;
  const Tick horizon = yields ? st - margin : kMaxMovementEndTick;
  // The next fixation: mostly back near the partner's face (within 3°),
  // otherwise a look away of a few degrees in any direction.
  std::int32_t yaw, pitch;
  if (rng_.below(100) < 55) {
    yaw = detail::uniform(rng_, -30, 30);
    pitch = detail::uniform(rng_, -20, 20);
  } else {
    yaw = yaw_ + detail::uniform(rng_, -120, 120);
    pitch = pitch_ + detail::uniform(rng_, -80, 80);
  }
  yaw = yaw < -kMaxYawTenths ? -kMaxYawTenths : (yaw > kMaxYawTenths ? kMaxYawTenths : yaw);
  pitch = pitch < -kMaxPitchTenths ? -kMaxPitchTenths : (pitch > kMaxPitchTenths ? kMaxPitchTenths : pitch);
  const Tick transition = saccade_ticks(hypot_tenths(yaw - yaw_, pitch - pitch_), hz);
  const Tick back = saccade_ticks(hypot_tenths(yaw, pitch), hz);
  const Tick least = transition + ms(150, config_.tick_hz);  // the shortest fixation
  const std::int16_t values[2] = {to_q14(yaw, kEyeYawDegreesPerUnit), to_q14(pitch, kEyePitchDegreesPerUnit)};
  if (s + least + back + 1 >= rest_by || !chain_.push(s, transition, values, horizon)) {
    close(s, rest_by, horizon);
    next_saccade_ = yields ? en + margin : config_.end;
    return;
  }
  if (hypot_tenths(yaw - yaw_, pitch - pitch_) >= kLargeTenths && blinks_ != nullptr && rng_.below(100) < 60)
    blinks_->request(s);
  yaw_ = yaw;
  pitch_ = pitch;
  const Tick median = ms(context_->speaking(s) ? 1000 : 1600, config_.tick_hz);
  Tick fixation = detail::lognormal_ticks(rng_, median, kFixationSigmaLog2Q16);
  if (fixation < least) fixation = least;
  next_saccade_ = s + fixation;
  // Back at rest by rest_by: the last fixation is cut short for it.
  if (next_saccade_ > rest_by - back - 1) next_saccade_ = rest_by - back - 1 > s ? rest_by - back - 1 : s + 1;
}

bool GazeGenerator::next(MovementSpec& out) {
  for (;;) {
    if (chain_.pop(out)) return true;
    if (next_saccade_ >= config_.end) return false;
    step();
  }
}

}  // namespace mien
