#include "mien/engine/generators.hpp"

namespace mien {
namespace {

constexpr Tick ms(std::int32_t milliseconds, std::uint16_t hz) {
  const Tick t = static_cast<Tick>((milliseconds * static_cast<std::int32_t>(hz) + 500) / 1000);
  return t < 1 ? 1 : t;
}
constexpr std::uint8_t kParams[3] = {static_cast<std::uint8_t>(Param::head_pitch), static_cast<std::uint8_t>(Param::head_yaw),
                                     static_cast<std::uint8_t>(Param::head_roll)};
// Largest drift per parameter, Q14: pitch 0.05, yaw 0.08, roll 0.03.
constexpr std::int32_t kRange[3] = {819, 1311, 492};
// Each new posture moves some parameter by at least 0.02 (Q14).
constexpr std::int32_t kLeast = 328;

}  // namespace

void HeadDriftGenerator::configure(const GeneratorConfig& config, const PlanContext& context) {
  config_ = config;
  context_ = &context;
  rng_.reseed(config.seed, 0x68656164ULL);  // "head"
  // A drift of 0.02 over 5 s asks for an onset of ~175 s
  // (concatenated_duration): the cap keeps that, ends stay within range.
  // Near a scripted head movement a fall keeps 0.5 s: ln2·1.16 / 0.5 s, at
  // most 0.016 of a parameter per tick at 100 Hz.
  chain_.reset(Channel::head, kParams, 3, ms(200000, config.tick_hz), ms(500, config.tick_hz));
  next_move_ = config.idle_motion ? detail::uniform(rng_, 0, ms(1500, config.tick_hz)) : config.end;
}

void HeadDriftGenerator::step() {
  const Tick margin = ms(150, config_.tick_hz);
  const Tick back = ms(600, config_.tick_hz);  // the return to rest
  const Tick s = next_move_;
  Tick st = 0, en = 0;
  const bool scripted = context_->next_scripted(Channel::head, s, st, en);
  const bool yields = scripted && st - margin < config_.end - 1;
  const Tick rest_by = yields ? st - margin : config_.end - 1;
  const Tick horizon = yields ? st - margin : kMaxMovementEndTick;
  // Continuous drift: each posture is reached just as the next one starts
  // (two ticks before), so the head is always on its way somewhere.
  Tick interval = detail::uniform(rng_, ms(2500, config_.tick_hz), ms(5000, config_.tick_hz));
  if (s + interval + back >= rest_by) interval = rest_by - back - s;
  std::int16_t values[3]{};
  std::int32_t largest = 0;
  for (int tries = 0; tries < 8 && largest < kLeast; ++tries) {
    largest = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      values[i] = static_cast<std::int16_t>(detail::uniform(rng_, -kRange[i], kRange[i]));
      const std::int32_t d = values[i] - current_[i];
      largest = d > largest ? d : (-d > largest ? -d : largest);
    }
  }
  if (interval < ms(600, config_.tick_hz) || !chain_.push(s, interval - 2, values, horizon)) {
    // Back at rest just before the horizon: before a scripted head movement
    // the fall is paced by the room left, quicker than asked, and small.
    const Tick at = rest_by - back - 1;
    chain_.close(at > s ? at : s, back, horizon);
    for (auto& v : current_) v = 0;
    next_move_ = yields ? en + margin : config_.end;
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) current_[i] = values[i];
  next_move_ = s + interval;
}

bool HeadDriftGenerator::next(MovementSpec& out) {
  for (;;) {
    if (chain_.pop(out)) return true;
    if (next_move_ >= config_.end) return false;
    step();
  }
}

}  // namespace mien
