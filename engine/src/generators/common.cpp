// Shared pieces of the generators: random durations and chains of moves.
#include "mien/engine/generators.hpp"
#include "mien/engine/lips.hpp"  // exp2_q16

namespace mien::detail {

std::int32_t uniform(Pcg32& rng, std::int32_t lo, std::int32_t hi) {
  if (hi <= lo) return lo;
  return lo + static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(hi - lo) + 1u));
}

Tick lognormal_ticks(Pcg32& rng, Tick median, std::int32_t sigma_log2_q16) {
  // Irwin–Hall: four uniforms of 16 bits sum to mean 2·65536, variance
  // 4/12 (in units of 65536²); (S − 2) · √3 has unit variance.
  std::int32_t sum = 0;
  for (int i = 0; i < 4; ++i) sum += static_cast<std::int32_t>(rng.next() >> 16);
  const std::int64_t z_q16 = (static_cast<std::int64_t>(sum) - 131070) * 113512 / 65536;  // √3 = 113512 / 65536
  const auto x = static_cast<std::int32_t>(z_q16 * sigma_log2_q16 / 65536);
  const std::uint32_t factor = exp2_q16(x);  // Q16, |x| <= 3.5·σ
  const std::int64_t t = (static_cast<std::int64_t>(median) * factor + 32768) >> 16;
  return t < 1 ? 1 : static_cast<Tick>(t > kMaxDurationTicks ? kMaxDurationTicks : t);
}

Tick concatenated_duration(Tick transition, std::int32_t delta, Tick cap) {
  if (transition < 1) transition = 1;
  if (cap > kMaxDurationTicks) cap = kMaxDurationTicks;
  const std::int32_t d = delta < 0 ? -delta : delta;
  if (d == 0) return transition < cap ? transition : cap;
  // log2(1 + d) as Q16: log2((kOne + d)·2^16) − 30, kOne + d < 2^16.
  const std::int32_t l = log2_q16(static_cast<std::uint32_t>(kOne + d) << 16) - (30 << 16);
  if (l <= 0) return cap;
  // Unsigned 64-bit, like reciprocal_q31: the one division libgcc already
  // brings to the Cortex-M4 image.
  const std::uint64_t dur = (static_cast<std::uint64_t>(transition) * 65536u + static_cast<std::uint64_t>(l / 2)) /
                            static_cast<std::uint64_t>(l);
  if (dur > static_cast<std::uint64_t>(cap)) return cap;
  return dur < 1 ? 1 : static_cast<Tick>(dur);
}

void Chain::reset(Channel c, const std::uint8_t* params, std::size_t n, Tick cap, Tick least_fall) {
  channel_ = c;
  least_fall_ = least_fall;
  n_ = n > 3 ? 3 : n;
  for (std::size_t i = 0; i < n_; ++i) params_[i] = params[i];
  cap_ = cap;
  pending_ = false;
  last_end_ = 0;
  queued_ = 0;
}

void Chain::enqueue(const MovementSpec& m) {
  if (queued_ < 2) queue_[queued_++] = m;
  last_end_ = m.end;
}

bool Chain::pop(MovementSpec& out) {
  if (queued_ == 0) return false;
  out = queue_[0];
  queue_[0] = queue_[1];
  --queued_;
  return true;
}

// Completes the pending movement P for a next one from next_start: P falls
// into it over its offset (the largest fall lasts `transition`), holds its
// apex until then and ends after the movement emitted before it, by `limit`.
void Chain::finish(Tick next_start, Tick transition, const std::int16_t* next_values, Tick limit) {
  MovementSpec p = next_;
  std::int32_t fall = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const std::int32_t f = values_[i] - next_values[i];
    if (f > fall) fall = f;
  }
  Tick offset = fall > 0 ? concatenated_duration(transition, fall, cap_) : 1;
  const Tick apex_end = p.start + p.onset > next_start ? p.start + p.onset : next_start;
  Tick end = apex_end + offset;
  if (end <= last_end_) end = last_end_ + 1;
  if (end > limit) end = limit;  // near a horizon: a quicker fall
  if (end <= next_start) end = next_start + 1;
  const Tick span = end - p.start - p.onset;
  if (offset > span) offset = span < 0 ? 0 : span;
  p.end = end;
  p.offset = offset;
  enqueue(p);
}

bool Chain::push(Tick start, Tick transition, const std::int16_t* values, Tick horizon) {
  if (transition > room(start, horizon) || (pending_ && start <= next_.start)) return false;
  // Ends increase along the chain and stay within the horizon: the pending
  // movement ends by horizon − 3, leaving a tick each for the new one and
  // the one that closes the chain. No room for that: close instead.
  if (pending_ && last_end_ + 1 > horizon - 3) return false;
  Tick onset = transition;  // from rest: φ+ over the onset itself (paper §4)
  if (pending_) {
    finish(start, transition, values, horizon - 3);
    std::int32_t rise = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const std::int32_t r = values[i] - values_[i];
      if (r > rise) rise = r;
    }
    // Room left after the rise for a fall of least_fall before the horizon.
    const Tick room_left = horizon - 3 - start - least_fall_;
    const Tick cap = cap_ < room_left ? cap_ : (room_left < transition ? transition : room_left);
    onset = rise > 0 ? concatenated_duration(transition, rise, cap) : 1;
  }
  next_ = MovementSpec{};
  next_.channel = channel_;
  next_.start = start;
  next_.onset = onset;
  for (std::size_t i = 0; i < n_; ++i) {
    next_.target[params_[i]] = values[i];
    values_[i] = values[i];
  }
  pending_ = true;
  return true;
}

void Chain::close(Tick start, Tick transition, Tick horizon) {
  if (!pending_) return;
  pending_ = false;
  if (start > horizon - 2) start = horizon - 2;
  if (start <= next_.start) start = next_.start + 1;
  const std::int16_t rest[3] = {0, 0, 0};
  finish(start, transition, rest, horizon - 1);
  std::int32_t rise = 0;  // from below rest: a rise paced by the onset
  for (std::size_t i = 0; i < n_; ++i)
    if (-values_[i] > rise) rise = -values_[i];
  const Tick cap = cap_ < horizon - 1 - start ? cap_ : horizon - 1 - start;
  MovementSpec z{};
  z.channel = channel_;
  z.start = start;
  z.onset = rise > 0 ? concatenated_duration(transition, rise, cap < 1 ? 1 : cap) : 1;
  z.offset = 0;
  z.end = last_end_ + 1 > start + z.onset ? last_end_ + 1 : start + z.onset;
  if (z.end <= start) z.end = start + 1;
  if (z.onset > z.end - z.start) z.onset = z.end - z.start;
  enqueue(z);
}

}  // namespace mien::detail
