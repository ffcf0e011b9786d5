#include "mien/engine/lips.hpp"

namespace mien {
namespace {

constexpr std::uint32_t kLog2Q30[257] = {
#include "log2_table.inc"
};

constexpr std::int32_t kExponentOne = 16;           // c = 1.0 in Q4
constexpr std::int32_t kLog2OfLog2E = 34657;        // log2(log2 e) = 0.52882 as Q16
constexpr std::uint64_t kLog2EQ24 = 24204407;       // log2 e as Q24
// Dominance is exp(−θ·τ^c) − 2^−12, and 0 from where that is negative
// (y >= 12): part of the model's definition, it gives each segment a finite
// reach and fades its weight to 0 continuously at the edge of that reach.
constexpr std::int32_t kNegligibleY = 12 << 16;
constexpr std::uint32_t kFloorQ28 = 1u << 16;  // 2^−12 as Q28
// A viseme "uses" a lip parameter when its target is at least 0.1 (Q14):
// SS's nearly closed jaw (0.07) does not need the jaw open.
constexpr std::uint64_t kNeedTarget = 1638;

// The largest y (Q16) soft_exp2_near() takes: its shift is then at most 31.
constexpr std::int32_t kNearY = (29 << 16) - 1;

// (2^−y − 2^−12)⁺ as Q28, y the exponent of 2 as Q16 in [0, kNearY].
inline std::uint32_t soft_exp2_near(std::int32_t y) {
  // 2^−y as Q28 keeps 16 significant bits down to the cut (y < 12): small
  // dominances still weigh right where every segment is far from its apex.
  // With u = −y, 2^u = 2^frac(u) · 2^floor(u): the Q30 mantissa of
  // frac(u) = 1 − frac(y) (0 where y is whole: 2^30 itself, the table's
  // first entry) shifted by 2 − floor(u), the same value as
  // 2^(1−frac(y))·2^(−floor(y)−1) and, where y is whole, 2^(−y) exactly,
  // without a branch. From y >= 12 on the shifted mantissa is at most
  // 2^16 = the floor (the table rises to 2^31), so the result is 0 there.
  const std::int32_t u = -y;
  const std::uint32_t e = exp2_mantissa_q30(static_cast<std::uint32_t>(u) & 0xFFFFu) >> (2 - (u >> 16));
  return e > kFloorQ28 ? e - kFloorQ28 : 0;
}

// The same for any y >= 0 (Q16): 0 from 12 on.
inline std::uint32_t soft_exp2(std::int64_t y) {
  return soft_exp2_near(static_cast<std::int32_t>(y < kNearY ? y : kNearY));
}

// soft_exp2(0): a segment's falloff over its apex interval (τ = 0), any rate.
constexpr std::uint32_t kApexFalloff = (1u << 28) - kFloorQ28;

// α (Q8) applied to soft_exp2: Q28.
inline std::uint64_t with_magnitude(std::uint32_t e, std::uint32_t magnitude_q8) {
  return (static_cast<std::uint64_t>(e) * magnitude_q8) >> 8;
}

// y (Q16) per Q8 tick of distance, times 256, for a rate θ (Q4, per second)
// with c = 1: y = τ_q8 · rate >> 8, rate = θ · log2 e · 65536 / hz.
inline std::int32_t linear_rate(std::uint32_t theta_q4, std::uint16_t tick_hz) {
  return static_cast<std::int32_t>((theta_q4 * kLog2EQ24 + (static_cast<std::uint64_t>(tick_hz) << 11)) /
                                   (static_cast<std::uint64_t>(tick_hz) << 12));
}
constexpr std::int32_t kMaxRadius = 2 * 256 * 1000; // 2 s at 1000 Hz, Q8 ticks (ceiling)

}  // namespace

namespace {
constexpr std::uint64_t kLipMasks[kLipParamCount] = {
    bit(Param::orbicularis_oris_funneler),
    bit(Param::orbicularis_oris_pressor),
    bit(Param::masseter),
    bit(Param::depressor_labii_l) | bit(Param::depressor_labii_r),
    bit(Param::levator_labii_superioris_l) | bit(Param::levator_labii_superioris_r),
};

// The (lip parameter, muscle) pairs of kLipMasks, for apply(): 7 fixed
// pairs instead of a bit loop per lip parameter.
struct LipTargets {
  std::uint8_t count = 0;
  std::array<std::uint8_t, 2 * kLipParamCount> lip{};
  std::array<std::uint8_t, 2 * kLipParamCount> param{};
  constexpr LipTargets() {
    for (std::size_t g = 0; g < kLipParamCount; ++g)
      for (std::size_t p = 0; p < kParamCount; ++p)
        if (((kLipMasks[g] >> p) & 1u) != 0) {
          lip[count] = static_cast<std::uint8_t>(g);
          param[count] = static_cast<std::uint8_t>(p);
          ++count;
        }
  }
};
constexpr LipTargets kLipTargets{};
}  // namespace

const std::uint64_t kLipParamMask[kLipParamCount] = {kLipMasks[0], kLipMasks[1], kLipMasks[2], kLipMasks[3],
                                                     kLipMasks[4]};

std::int32_t log2_q16(std::uint32_t x) {
  if (x == 0) return -(32 << 16);
  const int n = 31 - __builtin_clz(x);
  const std::uint32_t m = x << (31 - n);  // Q31 mantissa in [2^31, 2^32)
  const std::uint32_t i = (m >> 23) & 0xFFu;
  const std::uint32_t frac = (m >> 15) & 0xFFu;
  const std::uint32_t a = kLog2Q30[i];
  const std::uint32_t f = a + (((kLog2Q30[i + 1] - a) * frac + 128u) >> 8);  // Q30
  return (n << 16) + static_cast<std::int32_t>((f + (1u << 13)) >> 14);
}

std::uint32_t exp2_q16(std::int32_t u) {
  if (u > (14 << 16)) u = 14 << 16;
  const std::int32_t n = u >> 16;
  const std::uint32_t m = exp2_mantissa_q30(static_cast<std::uint32_t>(u) & 0xFFFFu);  // Q30
  const std::int32_t shift = 14 - n;
  if (shift >= 32) return 0;
  if (shift <= 0) return m;  // n = 14: Q30 · 2^14 as Q16 is m itself
  return (m + (1u << (shift - 1))) >> shift;
}

Status LipChannel::configure(const VisemeTable& table, std::uint16_t tick_hz, LipSegment* storage,
                             std::size_t capacity) {
  // A power of two: the ring's index is a mask, not a division.
  if (tick_hz == 0 || capacity == 0 || (capacity & (capacity - 1)) != 0) return Status::invalid_config;
  table_ = &table;
  storage_ = storage;
  capacity_ = capacity;
  first_ = 0;
  here_hint_ = 0;
  count_ = 0;
  last_end_ = 0;
  run_start_ = -1;
  run_opens_silent_ = false;
  gate8_ = -1;
  log2_q8_tick_per_second_ = (8 << 16) + log2_q16(tick_hz);
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    const VisemeShape& shape = table.viseme[v];
    if (shape.exponent < 8 || shape.exponent > 64) return Status::invalid_config;
    // apex_ms → Q8 ticks: ms · hz · 256 / 1000, halved.
    half_apex_[v] = static_cast<std::int32_t>((static_cast<std::uint32_t>(shape.apex_ms) * tick_hz * 128u + 500u) / 1000u);
    for (std::size_t g = 0; g < kLipParamCount; ++g) {
      const Dominance& d = shape.param[g];
      if (d.magnitude == 0 || d.rate_before == 0 || d.rate_after == 0 || d.target < 0 || d.target > kOne)
        return Status::invalid_config;
      for (std::size_t side = 0; side < 2; ++side) {
        const std::uint32_t theta_q4 = side == 0 ? d.rate_before : d.rate_after;
        if (shape.exponent == kExponentOne) {
          rate_[v][g][side] = linear_rate(theta_q4, tick_hz);
        } else {
          // log2(θ · log2 e), Q16.
          rate_[v][g][side] = log2_q16(theta_q4) - (4 << 16) + kLog2OfLog2E;
        }
      }
    }
  }
  // Reaches: the smallest τ at which a dominance is 0 (they fall
  // monotonically with τ), per viseme, lip parameter and side; a viseme's
  // reach is the largest of its own, the channel's radius the largest of all.
  const auto reach_of = [&](auto negligible) {
    std::int32_t hi = 256;
    while (!negligible(hi)) {
      hi *= 2;
      if (hi > kMaxRadius) return std::int32_t{-1};  // rates too low: reach beyond 2 s
    }
    std::int32_t lo = 0;
    while (hi - lo > 1) {
      const std::int32_t mid = lo + (hi - lo) / 2;
      (negligible(mid) ? hi : lo) = mid;
    }
    return hi;
  };
  if (table.rest_magnitude == 0 || table.rest_rate == 0 || table.hold_margin_ms == 0) return Status::invalid_config;
  hold_margin_ = static_cast<std::int32_t>((static_cast<std::uint32_t>(table.hold_margin_ms) * tick_hz * 256u + 500u) / 1000u);
  rest_rate_ = linear_rate(table.rest_rate, tick_hz);
  rest_reach_ = reach_of([&](std::int32_t d) { return rest_dominance(d) == 0; });
  if (rest_reach_ < 0) return Status::invalid_config;
  radius_ = 2 * rest_reach_;  // rest_depth() looks back that far
  window_ = 0;
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    reach_[v] = 0;
    for (std::size_t g = 0; g < kLipParamCount; ++g)
      for (std::size_t side = 0; side < 2; ++side) {
        const std::int32_t r = reach_of([&](std::int32_t tau) { return dominance(v, g, side == 0, tau) == 0; });
        if (r < 0) return Status::invalid_config;
        if (r > reach_[v]) reach_[v] = r;
      }
    for (std::size_t side = 0; side < 2; ++side) {
      SideRates& sr = side_rates_[v][side];
      sr.count = 0;
      // The blend's linear loop takes y = τ·rate >> 8 to soft_exp2_near()
      // uncapped (τ < reach_[v]); a table whose rates span too much for
      // that (y beyond 29 within the viseme's reach) takes falloff().
      std::int64_t widest = 0;
      for (std::size_t g = 0; g < kLipParamCount; ++g) {
        std::uint8_t k = 0;
        while (k < sr.count && sr.rate[k] != rate_[v][g][side]) ++k;
        if (k == sr.count) sr.rate[sr.count++] = rate_[v][g][side];
        sr.of_param[g] = k;
        const std::int64_t y = (static_cast<std::int64_t>(reach_[v]) * rate_[v][g][side]) >> 8;
        if (y > widest) widest = y;
      }
      sr.linear = table.viseme[v].exponent == kExponentOne && widest <= kNearY;
    }
    for (std::size_t g = 0; g < kLipParamCount; ++g) {
      const Dominance& d = table.viseme[v].param[g];
      terms_[v].magnitude[g] = d.magnitude;
      terms_[v].target[g] = static_cast<Term>(d.target);
      terms_[v].need_mask[g] = static_cast<std::uint64_t>(d.target) >= kNeedTarget ? static_cast<Term>(~Term{0}) : Term{0};
    }
    if (reach_[v] + half_apex_[v] > window_) window_ = reach_[v] + half_apex_[v];
  }
  if (window_ > radius_) radius_ = window_;
  return Status::ok;
}

inline std::uint32_t LipChannel::falloff(std::size_t v, std::int32_t rate, std::int32_t tau) const {
  std::int64_t y;  // exponent of 2, Q16
  if (tau <= 0) {
    y = 0;
  } else if (table_->viseme[v].exponent == kExponentOne) {
    y = static_cast<std::int64_t>((static_cast<std::uint64_t>(tau) * static_cast<std::uint32_t>(rate)) >> 8);
  } else {
    // y = θ·log2 e · τ_s^c = 2^(log2(θ·log2 e) + c·(log2 τ_q8 − log2(256·hz)))
    const std::int32_t log_tau_s = log2_q16(static_cast<std::uint32_t>(tau)) - log2_q8_tick_per_second_;
    const std::int32_t log_y = rate + (table_->viseme[v].exponent * log_tau_s) / kExponentOne;
    y = log_y > (5 << 16) ? kNegligibleY : exp2_q16(log_y);
  }
  return soft_exp2(y);
}

inline std::uint64_t LipChannel::dominance(std::size_t v, std::size_t g, bool before, std::int32_t tau) const {
  return with_magnitude(falloff(v, rate_[v][g][before ? 0 : 1], tau), table_->viseme[v].param[g].magnitude);
}

// c != 1: falloff() per distinct rate, out of line so that the blend's
// linear loop (every default viseme) stays apart from it: merged, the two
// took a test of the exponent and of τ per rate.
[[gnu::noinline]] void LipChannel::general_falloffs(std::size_t v, const SideRates& sr, std::int32_t tau,
                                                    std::uint32_t* e) const {
  for (std::size_t k = 0; k < sr.count; ++k) e[k] = falloff(v, sr.rate[k], tau);
}

inline std::uint64_t LipChannel::rest_dominance(std::int64_t depth) const {
  if (depth >= (std::int64_t{1} << 31)) return 0;
  const std::int64_t y = depth <= 0 ? 0 : static_cast<std::int64_t>((static_cast<std::uint64_t>(depth) *
                                                                      static_cast<std::uint32_t>(rest_rate_)) >> 8);
  return with_magnitude(soft_exp2(y), table_->rest_magnitude);
}

Status LipChannel::add(const LipSegment& s) {
  if (table_ == nullptr) return Status::not_configured;
  if (s.start < 0 || s.end <= s.start || s.end > lip_time(kMaxLipTick) || static_cast<std::size_t>(s.viseme) >= kVisemeCount)
    return Status::invalid_movement;
  if (count_ > 0 && s.start < last_end_) return Status::out_of_order;
  if (count_ == capacity_) return Status::capacity_exceeded;
  if (run_start_ < 0 || s.start != last_end_) {  // a gap: s opens a run of its own
    run_start_ = s.start;
    run_opens_silent_ = s.viseme == Viseme::sil;
  }
  storage_[(first_ + count_) & (capacity_ - 1)] = s;
  ++count_;
  last_end_ = s.end;
  return Status::ok;
}

std::size_t LipChannel::first_ending_after(std::int64_t t8) const {
  // Segments are in time order and do not overlap: their ends increase too.
  std::size_t lo = 0, hi = count_;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (at(mid).end > t8) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

inline std::size_t LipChannel::here_at(std::int64_t t8) const {
  // From the last call's segment: the head advances a tick at a time, and
  // a tick passes a phone or two. Up to 4 steps on, then the answer is
  // checked (the first ending after t8: the one before it ends at or
  // before t8); anything else (a retired hint, a jump in time) searches.
  std::size_t i = (here_hint_ - first_) & (capacity_ - 1);
  if (i <= count_) {
    for (int k = 0; k < 4 && i < count_ && at(i).end <= t8; ++k) ++i;
    if ((i == count_ || at(i).end > t8) && (i == 0 || at(i - 1).end <= t8)) {
      here_hint_ = (first_ + i) & (capacity_ - 1);
      return i;
    }
  }
  i = first_ending_after(t8);
  here_hint_ = (first_ + i) & (capacity_ - 1);
  return i;
}

std::int64_t LipChannel::rest_depth(std::int64_t t8, std::size_t i) const {
  // Depth of t into the run of contiguous segments around it (0 outside
  // every run). A run that opens with a sound instead of a silence (an
  // utterance at time 0, whose lead-in silence was cut there) counts its
  // depth from the start at 2/3 speed: the rest face then fades at 2/3 of
  // its rate there, taking the place of the missing lead-in, so the lips
  // ramp from rest at most ~0.15 a tick at 100 Hz (docs/speech.md). A run's
  // start retired from the store lies over radius_ >= 2·rest_reach_ back
  // (more than the 1.5·rest_reach_ the slower depth needs), and its
  // end within rest_reach_ ahead is admitted already (lip_horizon), so the
  // held segments decide the rest exactly. The walks stop where the rest's
  // D is 0 whatever the run's first segment: from there on the exact depth
  // does not matter.
  if (i == count_ || at(i).start > t8) return 0;
  if (at(i).start >= run_start_) {
    // In the last run added (speech as it is spoken: nearly every tick):
    // its start and end are known without a walk. Its exact depth gives
    // the rest the same D as the walks below, which stop early only where
    // the depth is at least rest_reach_ either way (or the same); its true
    // start counts even where it is retired already.
    std::int64_t from_start = t8 - run_start_;
    if (!run_opens_silent_) from_start = from_start * 2 / 3;
    const std::int64_t to_end = last_end_ - t8;
    return from_start < to_end ? from_start : to_end;
  }
  // The walks with the ring, their bounds and the edges reached in locals
  // (at a phone per tick they take dozens of steps: the worst ticks'). The
  // end first: the depth is min(from the start, to the end), and the walk
  // back only needs to show the start at or beyond 1.5·min(rest_reach_, to
  // the end) (the 2/3 speed then still reaches that far): beyond it the
  // depth is the distance to the end, or at least rest_reach_, where the
  // rest's D is 0, either way what the whole walk gives.
  const LipSegment* const ring = storage_;
  const std::size_t base = first_, mask = capacity_ - 1;
  const std::int64_t ahead = t8 + rest_reach_;
  std::size_t last = i;
  std::int32_t last_end = ring[(base + i) & mask].end;
  while (last + 1 < count_ && last_end < ahead) {
    const LipSegment& after = ring[(base + last + 1) & mask];
    if (after.start != last_end) break;
    ++last;
    last_end = after.end;
  }
  const std::int64_t to_end = last_end - t8;  // > 0: segment i ends after t8
  const std::int64_t needed = to_end < rest_reach_ ? to_end : rest_reach_;
  const std::int64_t back = t8 - (3 * needed + 1) / 2;
  std::size_t first = i;
  std::int32_t first_start = ring[(base + i) & mask].start;
  while (first > 0 && first_start > back) {
    const LipSegment& before = ring[(base + first - 1) & mask];
    if (before.end != first_start) break;
    --first;
    first_start = before.start;
  }
  std::int64_t from_start = t8 - first_start;
  if (at(first).viseme != Viseme::sil) from_start = from_start * 2 / 3;
  return from_start < to_end ? from_start : to_end;
}

// The first segment of t8's window (here: the first ending after t8). Only
// the segments within window_ of t can have a dominance above the cut there
// (their apex lies within half_apex_ of their extent, their D is exactly 0
// from reach_ on): the window starts at the first segment ending after
// t − window_ and ends before the first starting at t + window_ or later,
// and holds at most kLipBlendSide segments on each side of `here`. Its first
// segment by a walk back from `here` (ends increase): at most kLipBlendSide
// steps, fewer than a search over every segment held.
inline std::size_t LipChannel::window_first(std::int64_t t8, std::size_t here) const {
  const std::int64_t window_start = t8 - window_;
  const std::size_t lowest = here > kLipBlendSide ? here - kLipBlendSide : 0;
  std::size_t j = here;
  while (j > lowest && at(j - 1).end > window_start) --j;
  return j;
}

// Segment s's D at t8 into the sums: its distance to the apex interval, one
// 2^−y per distinct rate of that side, then every lip parameter without a
// branch. Inlined into evaluate()'s loop, where the sums are locals (an
// out-of-line call made them memory that may alias the terms: +200 a tick).
[[gnu::always_inline]] inline void LipChannel::add_segment(const LipSegment& s, std::int64_t t8, BlendSums& sum_d, BlendSums& sum_dt,
                                                         BlendSums& sum_need) const {
  const std::size_t v = static_cast<std::size_t>(s.viseme);
  // end > start (add() refuses others): half the length as a shift.
  const auto half_length = static_cast<std::int32_t>(static_cast<std::uint32_t>(s.end - s.start) >> 1);
  const std::int64_t centre = s.start + half_length;
  const std::int32_t hold = half_length - hold_margin_;
  const std::int32_t half = hold > half_apex_[v] ? hold : half_apex_[v];
  const bool before = t8 < centre - half;
  const std::int64_t tau64 = before ? centre - half - t8 : (t8 > centre + half ? t8 - centre - half : 0);
  if (tau64 >= reach_[v]) return;
  const auto tau = static_cast<std::int32_t>(tau64);
  const SideRates& sr = side_rates_[v][before ? 0 : 1];
  // Each 2^−y (Q28) below 2^28: 32 bits (64-bit stores of the apex's
  // constant took a VFP register on the Cortex-M4).
  std::array<std::uint32_t, kLipParamCount> e;
  if (tau == 0) {
    // In the apex interval every rate gives 2^0 − 2^−12.
    for (std::size_t k = 0; k < sr.count; ++k) e[k] = kApexFalloff;
  } else if (sr.linear) {
    // falloff()'s linear case, its test taken once per segment instead of once per rate.
    const auto tau_u = static_cast<std::uint64_t>(tau);
    MIEN_LANES_UNROLL  // count <= 5; unrolled on hosts only (the Cortex-M4's flash is short)
    for (std::size_t k = 0; k < sr.count; ++k)
      e[k] = soft_exp2_near(static_cast<std::int32_t>((tau_u * static_cast<std::uint32_t>(sr.rate[k])) >> 8));
  } else {
    general_falloffs(v, sr, tau, e.data());
  }
  // D = α·e >> 8, halved for a reduced segment: one shift of 9 (the floor
  // of a floor by 2^8 then 2 is the floor by 2^9). Past a rate's reach e is
  // 0 and so are its parameters' terms.
  const unsigned shift = s.reduced ? 9u : 8u;
  const ParamTerms& pt = terms_[v];
#pragma GCC unroll 5
  for (std::size_t g = 0; g < kLipParamCount; ++g) {
    const std::uint64_t d = (static_cast<std::uint64_t>(e[sr.of_param[g]]) * pt.magnitude[g]) >> shift;
    sum_d[g] += d;
    sum_dt[g] += d * pt.target[g];
    if constexpr (detail::kSimdLanes) {
      sum_need[g] += d & pt.need_mask[g];
    } else {
      sum_need[g] += pt.need_mask[g] != 0 ? d : 0;  // a 16-bit mask must not cut d
    }
  }
}

bool LipChannel::evaluate(Tick t, LipValues& out, std::uint8_t* needed) const {
  out.fill(0);
  if (needed != nullptr) *needed = 0;
  if (count_ == 0) return false;  // no speech held: no D anywhere
  const std::int64_t t8 = lip_time(t);
  const std::size_t here = here_at(t8);
  const std::int64_t depth = rest_depth(t8, here);
  // Three arrays, not one struct: zeroing the struct took a VFP register on the Cortex-M4.
  BlendSums sum_d{}, sum_dt{}, sum_need{};
  const std::size_t past = here + kLipBlendSide + 1 < count_ ? here + kLipBlendSide + 1 : count_;
  // The ring, its mask and the window's end in locals: the loop's bounds
  // are then registers, not members reloaded after every store to the sums.
  const LipSegment* const ring = storage_;
  const std::size_t base = first_, mask = capacity_ - 1;
  // Before a gate (speech from rest) the segments from it on are not there.
  const std::int64_t window_end = t8 < gate8_ && gate8_ < t8 + window_ ? gate8_ : t8 + window_;
  for (std::size_t j = window_first(t8, here); j < past; ++j) {
    const LipSegment& s = ring[(base + j) & mask];
    if (s.start >= window_end) break;
    add_segment(s, t8, sum_d, sum_dt, sum_need);
  }
  // Every D is >= 0: some segment has a D above 0 where a sum is.
  bool any = false;
#pragma GCC unroll 5
  for (std::size_t g = 0; g < kLipParamCount; ++g) any |= sum_d[g] != 0;
  if (!any) return false;
  const std::uint64_t rest = rest_dominance(depth);
  std::uint8_t need = 0;
#pragma GCC unroll 5
  for (std::size_t g = 0; g < kLipParamCount; ++g) {
    const std::uint64_t total = sum_d[g] + rest;
    out[g] = total > 0 ? static_cast<q14_storage>((sum_dt[g] + total / 2) / total) : q14_storage{0};  // Q14
    if (2 * sum_need[g] > total) need = static_cast<std::uint8_t>(need | (1u << g));
  }
  if (needed != nullptr) *needed = need;
  return true;
}

void LipChannel::apply(const LipValues& lips, q14_storage* out) {
  // Unrolled where flash is plenty: the 7 pairs are constants, so each is a
  // load, a max and a store (the loop took 50 instructions a tick of its
  // own, twice a tick under the graded resolution).
#if defined(__SSE2__) || defined(__ARM_NEON)
#pragma GCC unroll 16
#endif
  for (std::size_t i = 0; i < kLipTargets.count; ++i) {
    const q14_storage v = lips[kLipTargets.lip[i]];
    q14_storage& o = out[kLipTargets.param[i]];
    o = v > o ? v : o;
  }
}

void LipChannel::retire(Tick t) {
  const std::int64_t t8 = lip_time(t);
  while (count_ > 0 && static_cast<std::int64_t>(at(0).end) + radius_ <= t8) {
    first_ = (first_ + 1) & (capacity_ - 1);
    --count_;
  }
}

Result<std::int32_t> lip_radius(const VisemeTable& table, std::uint16_t tick_hz) {
  // configure() is the one computation of the radius; one segment is the
  // smallest storage it takes.
  LipSegment storage[1];
  LipChannel channel;
  if (const Status s = channel.configure(table, tick_hz, storage, 1); !ok(s)) return s;
  return channel.radius();
}

}  // namespace mien
