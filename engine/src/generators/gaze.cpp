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
constexpr std::int32_t kAwayTenths = 40;               // a look away ends 4° or more off the partner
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
  // A pursuit step of 0.05° over 150 ms asks for an onset of ~50 s
  // (concatenated_duration, a 0.5° saccade ~6 s): 60 s honours both.
  chain_.reset(Channel::gaze, kParams, 2, ms(60000, config.tick_hz));
  yaw_ = pitch_ = 0;
  tracking_ = false;
  next_saccade_ = config.idle_motion ? detail::uniform(rng_, ms(200, config.tick_hz), ms(900, config.tick_hz)) : config.end;
}

// Back to rest from the current fixation by `rest_by`, within `horizon`.
void GazeGenerator::close(Tick s, Tick rest_by, Tick horizon) {
  const Tick back = saccade_ticks(hypot_tenths(yaw_, pitch_), config_.tick_hz);
  const Tick at = rest_by - back - 1;
  chain_.close(at > s ? at : s, back, horizon);
  yaw_ = pitch_ = 0;
}

void GazeGenerator::eyes_at(Tick t, std::int16_t* out) const {
  std::int16_t head[3]{};
  // With the engine's reflex the eyes are emitted as world directions: it
  // subtracts the head each tick.
  if (config_.vor || !context_->head_at(t, head)) head[0] = head[1] = head[2] = 0;
  // Eye = world direction − head (the simulator turns both the same way),
  // each in its own degrees per unit (limits.hpp).
  const std::int32_t yaw = to_q14(yaw_, kEyeYawDegreesPerUnit) - head[1] * kHeadYawDegreesPerUnit / kEyeYawDegreesPerUnit;
  const std::int32_t pitch =
      to_q14(pitch_, kEyePitchDegreesPerUnit) - head[0] * kHeadPitchDegreesPerUnit / kEyePitchDegreesPerUnit;
  out[0] = static_cast<std::int16_t>(yaw < -kOne ? -kOne : (yaw > kOne ? kOne : yaw));
  out[1] = static_cast<std::int16_t>(pitch < -kOne ? -kOne : (pitch > kOne ? kOne : pitch));
}

// The largest difference between two eye positions, in Q14 degrees.
std::int32_t GazeGenerator::apart(const std::int16_t* a, const std::int16_t* b) {
  const std::int32_t dy = (a[0] - b[0]) * kEyeYawDegreesPerUnit, dp = (a[1] - b[1]) * kEyePitchDegreesPerUnit;
  const std::int32_t y = dy < 0 ? -dy : dy, p = dp < 0 ? -dp : dp;
  return y > p ? y : p;
}

// Whether the eyes, moving evenly from where they are planned at tracked_
// (eyes_) to `to` at tick t, stay within 0.1° of where the head needs them
// at a quarter, half and three quarters of the way.
bool GazeGenerator::straight(Tick t, const std::int16_t* to) const {
  for (std::int32_t q = 1; q < 4; ++q) {
    std::int16_t at[2]{}, line[2]{};
    eyes_at(tracked_ + (t - tracked_) * q / 4, at);
    for (int i = 0; i < 2; ++i) line[i] = static_cast<std::int16_t>(eyes_[i] + (to[i] - eyes_[i]) * q / 4);
    if (apart(at, line) > kOne / 10) return false;
  }
  return true;
}

// One pursuit step of the fixation under way: the eyes move evenly to
// where the head will need them, over the longest stretch (100 ms to
// 600 ms) on which moving evenly keeps them within 0.1° of that, so a step
// starts and ends where the head changes pace. A step starts more than a
// third of the lookahead after the one before: at most three steps start
// within a lookahead, leaving the channel's other two slots for the
// saccade and the movement still falling (a quarter overfills the five
// slots: the engine refuses the plan). False when the fixation has no step
// left (its next saccade is due).
bool GazeGenerator::track() {
  const Tick longest = ms(600, config_.tick_hz), half = config_.lookahead / 3 + 1;
  const Tick shortest = ms(100, config_.tick_hz) > half ? ms(100, config_.tick_hz) : half;
  const Tick room = chain_.room(tracked_, horizon_);
  if (shortest > longest) {  // a long lookahead holds every step: no room for pursuit
    tracking_ = false;
    return false;
  }
  std::int16_t e[2]{}, chosen_e[2]{};
  Tick chosen = 0;
  for (Tick t = tracked_ + shortest; t < next_saccade_ && t - tracked_ <= longest && t - tracked_ <= room; ++t) {
    eyes_at(t, e);
    const bool even = straight(t, e);
    if (even || chosen == 0) {
      chosen = t;
      chosen_e[0] = e[0];
      chosen_e[1] = e[1];
    }
    if (!even) break;
  }
  if (chosen == 0) {
    tracking_ = false;
    return false;
  }
  if (apart(chosen_e, eyes_) >= kOne * 2 / 100) {  // 0.02°: less is no movement
    if (!chain_.push(tracked_, chosen - tracked_, chosen_e, horizon_)) {
      tracking_ = false;
      return false;
    }
    eyes_[0] = chosen_e[0];
    eyes_[1] = chosen_e[1];
  }
  tracked_ = chosen;
  return true;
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
  // The next fixation: on the partner's face (within 3°) 75 % of the
  // fixations while listening and 40 % while speaking (Argyle & Cook 1976;
  // Lee, Badler & Badler 2002), otherwise a look away, 4° or more off it.
  std::int32_t yaw = 0, pitch = 0;
  if (rng_.below(100) < (context_->speaking(s) ? 40u : 75u)) {
    yaw = detail::uniform(rng_, -30, 30);
    pitch = detail::uniform(rng_, -20, 20);
  } else {
    for (int tries = 0; tries < 8 && hypot_tenths(yaw, pitch) < kAwayTenths; ++tries) {
      yaw = yaw_ + detail::uniform(rng_, -120, 120);
      pitch = pitch_ + detail::uniform(rng_, -80, 80);
      yaw = yaw < -kMaxYawTenths ? -kMaxYawTenths : (yaw > kMaxYawTenths ? kMaxYawTenths : yaw);
      pitch = pitch < -kMaxPitchTenths ? -kMaxPitchTenths : (pitch > kMaxPitchTenths ? kMaxPitchTenths : pitch);
    }
    if (hypot_tenths(yaw, pitch) < kAwayTenths) yaw = yaw_ < 0 ? kAwayTenths : -kAwayTenths;
  }
  const Tick transition = saccade_ticks(hypot_tenths(yaw - yaw_, pitch - pitch_), hz);
  const Tick back = saccade_ticks(hypot_tenths(yaw, pitch), hz);
  const Tick least = transition + ms(150, config_.tick_hz);  // the shortest fixation
  const std::int32_t was_yaw = yaw_, was_pitch = pitch_;
  yaw_ = yaw;
  pitch_ = pitch;
  std::int16_t values[2]{};
  eyes_at(s + transition, values);  // where the eyes must be as they land
  tracking_ = false;
  if (s + least + back + 1 >= rest_by || !chain_.push(s, transition, values, horizon)) {
    yaw_ = was_yaw;  // close() returns from where the eyes are
    pitch_ = was_pitch;
    close(s, rest_by, horizon);
    next_saccade_ = yields ? en + margin : config_.end;
    return;
  }
  if (hypot_tenths(yaw - was_yaw, pitch - was_pitch) >= kLargeTenths && blinks_ != nullptr && rng_.below(100) < 60)
    blinks_->request(s);
  std::int16_t head[3]{};
  tracking_ = !config_.vor && context_->head_at(s, head);
  tracked_ = s + transition;
  horizon_ = horizon;
  eyes_[0] = values[0];
  eyes_[1] = values[1];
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
    if (tracking_ && track()) continue;
    if (next_saccade_ >= config_.end) return false;
    step();
  }
}

}  // namespace mien
