#include "mien/engine/generators.hpp"

namespace mien {
namespace {

constexpr Tick ms(std::int32_t milliseconds, std::uint16_t hz) {
  const Tick t = static_cast<Tick>((milliseconds * static_cast<std::int32_t>(hz) + 500) / 1000);
  return t < 1 ? 1 : t;
}
// Log-normal spread of the intervals: σ = 0.6 in natural-log units
// (0.866 in log2), which gives the right skew of Bentivoglio et al.'s data.
constexpr std::int32_t kIntervalSigmaLog2Q16 = 56756;

}  // namespace

void BlinkGenerator::configure(const GeneratorConfig& config, const PlanContext& context) {
  config_ = config;
  context_ = &context;
  rng_.reseed(config.seed, 0x626c696e6b73ULL);  // "blinks": a stream of its own
  close_ = ms(100, config.tick_hz);
  hold_ = ms(50, config.tick_hz);
  open_ = ms(200, config.tick_hz);
  refractory_ = ms(300, config.tick_hz);
  // Medians of the start-to-start interval: means of 3.5 s (17 a minute at
  // rest) and 2.3 s (26 a minute in conversation) divided by e^(σ²/2).
  median_listening_ = ms(2950, config.tick_hz);
  median_speaking_ = ms(1920, config.tick_hz);
  mean_listening_ = ms(3500, config.tick_hz);
  mean_speaking_ = ms(2300, config.tick_hz);
  earliest_ = 0;
  requested_ = -1;
  candidate_ = config.blinks ? schedule(0) : config.end;
}

// A start-to-start interval from a blink at `from`: log-normal, drawn again
// (up to 8 times) when shorter than the blink plus the refractory period,
// so no one interval value piles up at that floor.
Tick BlinkGenerator::draw_interval(Tick from) {
  const Tick median = context_->speaking(from) ? median_speaking_ : median_listening_;
  const Tick least = close_ + hold_ + open_ + refractory_;
  Tick gap = 0;
  for (int tries = 0; tries < 8 && gap < least; ++tries) gap = detail::lognormal_ticks(rng_, median, kIntervalSigmaLog2Q16);
  return from + (gap > least ? gap : least);
}

// The next random blink after one at `from`. Scripted manipulator movements
// (BLINK tags, the sentence-end blinks of auto_signals) are blinks of the
// same budget: each one between (or against) takes a random blink's place,
// moving the candidate one mean interval later, so the total rate stays the
// literature's (Bentivoglio et al. 1997) however many the script has.
Tick BlinkGenerator::schedule(Tick from) {
  const Tick length = close_ + hold_ + open_;
  Tick t = draw_interval(from);
  Tick q = from, st = 0, en = 0;
  while (t < config_.end && context_->next_scripted(Channel::manipulator, q, st, en) && st < t + length + refractory_) {
    t += context_->speaking(st) ? mean_speaking_ : mean_listening_;
    if (t < en + refractory_) t = en + refractory_ + (t - from) % (refractory_ + 1);  // clear of it, not at a floor
    q = en;  // ends increase along a channel: this terminates
  }
  return t;
}

Tick BlinkGenerator::fit(Tick t) const {
  if (t < earliest_) t = earliest_;
  const Tick length = close_ + hold_ + open_;
  Tick start = 0, end = 0;
  // Each step moves t past a scripted movement's end: it terminates.
  while (t < config_.end && context_->next_scripted(Channel::manipulator, t - refractory_, start, end)) {
    if (start >= t + length + refractory_) break;  // clear of it
    t = end + refractory_;
  }
  return t;
}

void BlinkGenerator::request(Tick t) {
  if (!config_.blinks || t < earliest_) return;
  if (requested_ < 0 || t < requested_) requested_ = t;
}

Tick BlinkGenerator::peek_start() const {
  if (!config_.blinks) return config_.end;
  Tick start = candidate_;
  if (requested_ >= 0 && requested_ < candidate_) {
    const Tick r = fit(requested_);
    start = r < candidate_ ? r : candidate_;
  }
  // The last frame (config.end − 1) shows open eyes: a blink ends by then.
  return start + close_ + hold_ + open_ >= config_.end ? config_.end : start;
}

bool BlinkGenerator::next(MovementSpec& out) {
  const Tick start = peek_start();
  if (start >= config_.end) return false;
  out = MovementSpec{};
  out.channel = Channel::manipulator;
  out.start = start;
  out.end = start + close_ + hold_ + open_;
  out.onset = close_;
  out.offset = open_;
  out.target[index(Param::orbicularis_oculi_palpebralis_l)] = kOne;
  out.target[index(Param::orbicularis_oculi_palpebralis_r)] = kOne;
  earliest_ = out.end + refractory_;
  if (requested_ >= 0 && requested_ < earliest_) requested_ = -1;  // taken, or too close to this one
  candidate_ = schedule(start);
  return true;
}

}  // namespace mien
