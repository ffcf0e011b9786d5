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
  for (std::size_t i = 0; i < 3; ++i) current_[i] = from_[i] = target_[i] = 0;
  has_target_ = false;
  nod_from_ = free_from_ = 0;
  nod_stage_ = 0;
  for (Tick& t : starts_) t = -kMaxMovementEndTick;
  carried_ = 0;
}

// The drift's next step from s: an interval of 2.5–5 s and a posture of
// which some parameter moves by 0.02 or more.
void HeadDriftGenerator::draw_target(Tick s) {
  const Tick interval = detail::uniform(rng_, ms(2500, config_.tick_hz), ms(5000, config_.tick_hz));
  std::int32_t largest = 0;
  for (int tries = 0; tries < 8 && largest < kLeast; ++tries) {
    largest = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      target_[i] = static_cast<std::int16_t>(detail::uniform(rng_, -kRange[i], kRange[i]));
      const std::int32_t d = target_[i] - current_[i];
      largest = d > largest ? d : (-d > largest ? -d : largest);
    }
  }
  for (std::size_t i = 0; i < 3; ++i) from_[i] = current_[i];
  from_at_ = s;
  target_at_ = s + interval;
  has_target_ = true;
}

// The drift's level at tick t: on the straight line of the step under way.
void HeadDriftGenerator::level_at(Tick t, std::int16_t* out) const {
  if (!has_target_ || target_at_ <= from_at_) {
    for (std::size_t i = 0; i < 3; ++i) out[i] = has_target_ ? target_[i] : current_[i];
    return;
  }
  const Tick x = t < from_at_ ? 0 : (t > target_at_ ? target_at_ - from_at_ : t - from_at_);
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = static_cast<std::int16_t>(from_[i] + (target_[i] - from_[i]) * x / (target_at_ - from_at_));
}

// A chain push that keeps the engine's five slots a channel: no five
// movements start within the lookahead (the one playing and four ahead).
bool HeadDriftGenerator::push(Tick start, Tick transition, const std::int16_t* values, Tick horizon) {
  if (start - starts_[0] <= config_.lookahead + 1 || !chain_.push(start, transition, values, horizon)) return false;
  for (std::size_t i = 0; i < 3; ++i) starts_[i] = starts_[i + 1];
  starts_[3] = start;
  return true;
}

// A nod on the drift's level: down to level + n.down at n.lowest, up to
// level + n.up at n.highest, back on the level at n.end, the level moving
// along the step under way all the while; from s, the drift reaches the
// level at the nod's start first (when there is time for it). False when
// it does not fit the slots or the horizon. The chain takes one movement a
// step (its queue holds two): nod_stage_ says which comes next.
bool HeadDriftGenerator::carry(const HeadNod& n, Tick s, Tick horizon) {
  const Tick slots = config_.lookahead + 1;
  const bool lead = n.start - s > (slots > ms(300, config_.tick_hz) ? slots : ms(300, config_.tick_hz));
  const Tick at[4] = {s, n.start, n.lowest, n.highest};
  Tick recent[4] = {starts_[0], starts_[1], starts_[2], starts_[3]};
  for (std::size_t k = lead ? 0 : 1; k < 4; ++k) {
    if (at[k] - recent[0] <= slots) return false;
    for (std::size_t i = 0; i < 3; ++i) recent[i] = recent[i + 1];
    recent[3] = at[k];
  }
  if (n.end + 8 > horizon) return false;
  nod_ = n;
  lead_at_ = s;
  nod_stage_ = lead ? 1 : 2;
  return true;
}

// The nod's next movement (nod_stage_ 1: the lead, 2: down, 3: up, 4: back
// on the level). False if the chain has no room for it.
bool HeadDriftGenerator::continue_nod(Tick horizon) {
  const Tick at[4] = {lead_at_, nod_.start, nod_.lowest, nod_.highest};
  const Tick reach[4] = {nod_.start - 2, nod_.lowest, nod_.highest, nod_.end};
  const std::int16_t offset[4] = {0, nod_.down, nod_.up, 0};
  const std::size_t k = static_cast<std::size_t>(nod_stage_ - 1);
  std::int16_t v[3]{};
  level_at(reach[k], v);
  const std::int32_t pitch = v[0] + offset[k];
  v[0] = static_cast<std::int16_t>(pitch < -kOne ? -kOne : (pitch > kOne ? kOne : pitch));
  if (!push(at[k], reach[k] - at[k], v, horizon)) {
    nod_stage_ = 0;
    return false;
  }
  if (k < 3) {
    ++nod_stage_;
    next_move_ = at[k + 1];
    return true;
  }
  nod_stage_ = 0;
  for (std::size_t i = 0; i < 3; ++i) current_[i] = from_[i] = v[i];
  from_at_ = nod_.end;
  if (nod_.end >= target_at_) has_target_ = false;
  next_move_ = nod_.end;
  ++carried_;
  return true;
}

void HeadDriftGenerator::step() {
  const Tick margin = ms(150, config_.tick_hz);
  const Tick back = ms(600, config_.tick_hz);  // the return to rest
  HeadNod n{};
  bool nod = context_->next_nod(nod_from_, n);
  // At rest (before the first drift, after a yield) a nod opens the chain.
  if (nod && !chain_.pending() && n.start >= free_from_ && n.start < next_move_) next_move_ = n.start;
  const Tick s = next_move_;
  Tick st = 0, en = 0;
  const bool scripted = context_->next_scripted(Channel::head, s, st, en);
  const bool yields = scripted && st - margin < config_.end - 1;
  const Tick rest_by = yields ? st - margin : config_.end - 1;
  const Tick horizon = yields ? st - margin : kMaxMovementEndTick;
  bool broken = false;
  if (nod_stage_ != 0) {  // a nod under way
    if (continue_nod(horizon)) return;
    broken = true;
    nod = false;
  }
  while (nod && n.start < s) nod = context_->next_nod(nod_from_ = n.start + 1, n);  // passed: no room for it
  // Continuous drift: each posture is reached just as the next one starts
  // (two ticks before), so the head is always on its way somewhere.
  if (!has_target_) draw_target(s);
  const bool last = target_at_ + back >= rest_by;
  if (nod && n.start < (last ? rest_by : target_at_) && n.end <= (yields ? horizon - 8 : rest_by)) {
    nod_from_ = n.start + 1;
    const Tick was_at = target_at_;
    const std::int16_t was[3] = {target_[0], target_[1], target_[2]};
    if (last) {  // the drift's last step: its level goes back to rest by rest_by
      for (std::size_t i = 0; i < 3; ++i) target_[i] = 0;
      target_at_ = n.end > rest_by - 8 ? n.end : rest_by - 8;
    } else if (n.end + back > target_at_) {
      target_at_ = n.end + back;  // time after the nod to reach the posture
    }
    if (carry(n, s, horizon)) {
      if (!continue_nod(horizon)) {
        broken = true;  // no room after all: back to rest
      } else {
        return;
      }
    }
    target_at_ = was_at;  // the drift as it was
    for (std::size_t i = 0; i < 3; ++i) target_[i] = was[i];
  }
  Tick interval = target_at_ - s;
  if (s + interval + back >= rest_by) interval = rest_by - back - s;
  if (!broken && s - starts_[0] <= config_.lookahead + 1 && interval >= ms(600, config_.tick_hz)) {
    next_move_ = starts_[0] + config_.lookahead + 2;  // the slots are full: a little later
    return;
  }
  if (broken || interval < ms(600, config_.tick_hz) || !push(s, interval - 2, target_, horizon)) {
    // Back at rest just before the horizon: before a scripted head movement
    // the fall is paced by the room left, quicker than asked, and small.
    const Tick at = broken ? s : rest_by - back - 1;
    const Tick left = rest_by - s - 1;
    chain_.close(at > s ? at : s, broken || at > s ? back : (left > 1 ? left : 1), horizon);
    for (auto& v : current_) v = 0;
    has_target_ = false;
    next_move_ = yields ? en + margin : config_.end;
    free_from_ = next_move_;
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) current_[i] = target_[i];
  has_target_ = false;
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
