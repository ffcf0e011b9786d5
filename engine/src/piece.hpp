// Private to the engine (engine/src): the helpers and the in-channel curve
// that engine.cpp (the channels at the emitted tick) and resolve.cpp (the
// activations at the head) both evaluate.
#pragma once

#include "mien/engine/detail/q14_lanes.hpp"
#include "mien/engine/engine.hpp"

namespace mien::engine_src {

inline std::size_t lowest_bit(std::uint64_t m) { return static_cast<std::size_t>(__builtin_ctzll(m)); }
inline q14 magnitude(q14 v) { return v < 0 ? -v : v; }

// The union of the conflicts of a channel's activated set, kept per rank in
// (memo_active, memo_union): from one tick to the next the set mostly stays
// the same (mark_blocks, graded_head_rows).
inline std::uint64_t conflicts_of(std::uint64_t active, std::uint64_t& memo_active, std::uint64_t& memo_union,
                                  const std::uint64_t* conflicts) {
  if (active != memo_active) {
    std::uint64_t u = 0;
    for (std::uint64_t m = active; m != 0; m &= m - 1) u |= conflicts[lowest_bit(m)];
    memo_active = active;
    memo_union = u;
  }
  return memo_union;
}

// The in-channel transition of paper-notes §3 for one parameter, from the
// curve's value h at Ts2 toward PV, given the excess e = h − PV,
// e_rise = 2^(x/Do2) and e_fall = 2^(−x/Dr1) at x = t − Ts2 (all Q14):
//   rise (e < 0):  h + φ+(x, Do2)        = PV + e + e_rise − 1,            capped at PV
//   fall (e >= 0): PV + φ−(x + x0, Dr1)  = PV + (1 + e)·e_fall − 1
//                                        = PV + e_fall − 1 + e·e_fall,     floored at PV
// (x0 = Dr1·(1 − log2(1 + e)) folds into the factor 1 + e.) Branch-free,
// the one product int16 × int16; detail::transition_lane computes it in
// 16-bit lanes (tests/engine/q14_lanes_test.cpp checks it against this
// int32 form over the whole input ranges).

// The factors below for durations up to kFactorTableTicks, where there are
// 128-bit lanes (flash is no object there): 2^(x/D) − 1 and 2^(−x/D) for
// x = 0..2D (beyond 2D both are clamped), Q14, built at compile time from
// the same exp2_q14(ratio_q16(x, reciprocal_q31(D))), so one load gives the
// same value as the interpolation (a dense tick evaluates 12 of them).
// Row D starts at D² − 1 (rows 1..D−1 hold 2d + 1 entries each); 16.5 KiB.
inline constexpr Tick kFactorTableTicks = 64;
struct FactorTable {
  static constexpr std::size_t kSize = kFactorTableTicks * kFactorTableTicks - 1 + 2 * kFactorTableTicks + 1;
  std::array<std::uint16_t, kSize> rise{};  // 2^(x/D) − 1, Q14 in [0, 3]
  std::array<q14_storage, kSize> fall{};    // 2^(−x/D), Q14 in [0, 1]
  constexpr FactorTable() {
    for (Tick d = 1; d <= kFactorTableTicks; ++d) {
      const std::uint32_t recip = reciprocal_q31(d);
      for (Tick x = 0; x <= 2 * d; ++x) {
        const auto i = static_cast<std::size_t>(d * d - 1 + x);
        rise[i] = static_cast<std::uint16_t>(exp2_q14(ratio_q16(x, recip)) - kOne);
        fall[i] = static_cast<q14_storage>(exp2_q14(-ratio_q16(x, recip)));
      }
    }
  }
};
inline constexpr std::size_t factor_index(Tick x, Tick d) { return static_cast<std::size_t>(d * d - 1 + x); }
inline const FactorTable& factor_table() {  // one copy for both factors
  static constexpr FactorTable kFactors{};
  return kFactors;
}

// 2^(x/Do); beyond x = 2·Do every rise (at most 2, signed) has ended, and a
// step (Do = 0) is done at once: 4 stands for "already there". x >= 0.
inline q14 rise_factor(Tick x, Tick onset, std::uint32_t recip) {
  if (onset == 0) return 4 * kOne;
  if (x > 2 * onset) x = 2 * onset;
  if constexpr (detail::kSimdLanes) {
    if (onset <= kFactorTableTicks) return factor_table().rise[factor_index(x, onset)] + kOne;
  }
  return exp2_q14(ratio_q16(x, recip));
}

// 2^(−x/Dr1); beyond x = 2·Dr1 the factor (1 + h − PV)/4 < 1 and every fall
// has reached PV; Dr1 = 0 drops at once. x >= 0.
inline q14_storage fall_factor(Tick x, Tick prev_offset, std::uint32_t recip) {
  if (prev_offset == 0) return 0;
  if (x > 2 * prev_offset) x = 2 * prev_offset;
  if constexpr (detail::kSimdLanes) {
    if (prev_offset <= kFactorTableTicks) return factor_table().fall[factor_index(x, prev_offset)];
  }
  return static_cast<q14_storage>(exp2_q14(-ratio_q16(x, recip)));  // <= 1
}

// φ+(x, Do) = 2^(x/Do) − 1 of an onset at 0 <= x < Do (phi_onset's r < 1
// there: the table's rise row).
inline q14 onset_factor(Tick x, Tick onset, std::uint32_t recip) {
  if constexpr (detail::kSimdLanes)
    if (onset <= kFactorTableTicks) return factor_table().rise[factor_index(x, onset)];
  return phi_onset(ratio_q16(x, recip));
}

// Curve values stay within [-1, 1] (transitions are capped at PV, releases
// scale a value that is), so they are kept as int16 Q14: half the scratch,
// and SSE2 handles 8 of them per instruction on x86.
inline q14_storage narrow(q14 v) { return static_cast<q14_storage>(v); }

// The transition of the first Count parameters (a multiple of 8) into out:
// 8 at a time in SSE2's instructions on x86 (detail::transition_split_x8
// on the slot's parts of the excess), the
// lane form GCC vectorises on NEON, the int32 form on a scalar core (inlined:
// out of line on the Cortex-M4 it cost flash).
template <std::size_t Count>
[[gnu::always_inline]] inline void transition_row(const MovementSlot& s, const detail::TransitionFactors& f,
                                                  q14_storage* __restrict out) {
  static_assert(Count % 8 == 0);
#if defined(__SSE2__)
  MIEN_LANES_UNROLL
  for (std::size_t p = 0; p < Count; p += 8)
    detail::transition_split_x8(s.target.data() + p, s.down.data() + p, s.up2.data() + p, f, out + p);
#else
  const q14_storage* __restrict target = s.target.data();
  const q14_storage* __restrict excess = s.excess.data();
  MIEN_LANES_UNROLL
  for (std::size_t p = 0; p < Count; ++p) out[p] = detail::transition_q14(target[p], excess[p], f);
#endif
}

// F_p(t) of the channel while s is its latest movement (s.start <= t), for
// all 40 parameters: paper-notes §2 for a movement that follows a finished
// one, §3 for one that overlaps its predecessor, including the release from
// wherever the curve is at Te − Dr (PV unless a long fall has not arrived).
// Count < 40 evaluates only the first Count parameters (the head's
// activation test needs only those that conflict).
template <std::size_t Count = kParamCount>
void evaluate_piece(const MovementSlot& s, Tick t, q14_storage* __restrict out) {
  const Tick x = t - s.start;
  if (t >= s.end || (x == 0 && !s.overlap)) {  // t <= Ts after a finished movement, or t >= Te
    for (std::size_t p = 0; p < Count; ++p) out[p] = 0;
    return;
  }
  // The loops use detail/q14_lanes.hpp: the transition and narrow(mul_q14()),
  // in 16-bit lanes where the target has 128-bit vectors (8 per register).
  const q14_storage* __restrict target = s.target.data();
  const Tick release = s.end - s.offset;
  if (t > release) {
    const q14_storage e = detail::lane_factor(static_cast<q14_storage>(phi_offset(ratio_q16(t - release, s.recip_offset))));  // [0, 1]
    if (s.overlap) {
      const detail::TransitionFactors f = detail::transition_factors(s.rise_at_release, s.fall_at_release);
#if defined(__SSE2__)
      transition_row<Count>(s, f, out);
      MIEN_LANES_UNROLL
      for (std::size_t p = 0; p < Count; ++p) out[p] = detail::scale_q14(out[p], e);
#else
      const q14_storage* __restrict excess = s.excess.data();
      MIEN_LANES_UNROLL
      for (std::size_t p = 0; p < Count; ++p)
        out[p] = detail::scale_q14(detail::transition_q14(target[p], excess[p], f), e);
#endif
    } else {
      for (std::size_t p = 0; p < Count; ++p) out[p] = detail::scale_q14(target[p], e);
    }
  } else if (!s.overlap) {
    if (x >= s.onset) {  // the apex: PV itself (mul_q14(PV, 1) = PV)
      for (std::size_t p = 0; p < Count; ++p) out[p] = target[p];
      return;
    }
    const q14_storage e = detail::lane_factor(static_cast<q14_storage>(onset_factor(x, s.onset, s.recip_onset)));  // [0, 1]
    for (std::size_t p = 0; p < Count; ++p) out[p] = detail::scale_q14(target[p], e);
  } else {
    // At x = 0 both factors are 1 and the curve is h, except after a step
    // (Do2 = 0 or Dr1 = 0), which only takes effect from the next tick.
    const q14 e_rise = x == 0 ? kOne : rise_factor(x, s.onset, s.recip_onset);
    const q14_storage e_fall = x == 0 ? q14_storage{kOne} : fall_factor(x, s.prev_offset, s.recip_prev_offset);
    const detail::TransitionFactors f = detail::transition_factors(e_rise, e_fall);
    transition_row<Count>(s, f, out);
  }
}

}  // namespace mien::engine_src
