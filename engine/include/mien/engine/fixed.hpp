// Fixed-point arithmetic of the engine.
//
// Values (contractions, angles, dominance-free curve values) are Q14:
// 1.0 = 16384, held in int32 for arithmetic and int16 in storage (range
// [-2, 2), resolution 6.1e-5). Time is an integer tick count.
//
// φ± come from one table of 2^x (Q30 mantissas, 257 entries, linear
// interpolation). Error bound of exp2_q14(u) for u in [-16, 2], checked in
// tests/engine/fixed_test.cpp: |exp2_q14(u)/16384 - 2^u| <= 4e-5
// (interpolation <= 1.9e-6 relative, times 4 at u = 2, plus half an LSB).
#pragma once
#include <cstdint>

namespace mien {

using q14 = std::int32_t;          // Q14 value in arithmetic
using q14_storage = std::int16_t;  // Q14 value in storage
using Tick = std::int32_t;         // ticks at the configured rate

inline constexpr q14 kOne = 1 << 14;
inline constexpr std::int32_t kRatioOne = 1 << 16;  // ratios are Q16

// round(2^31 / d), the reciprocal of a duration in ticks as Q31; 0 for d = 0.
// Computed once when a movement is admitted, so the tick path multiplies.
// Durations are limited to kMaxDurationTicks (limits.hpp): the ratio error
// is then <= d / 2^31 < 5e-4 of a unit even at the limit.
constexpr std::uint32_t reciprocal_q31(Tick d) {
  return d <= 0 ? 0u : static_cast<std::uint32_t>(((std::uint64_t{1} << 31) + static_cast<std::uint64_t>(d) / 2) /
                                                  static_cast<std::uint64_t>(d));
}

// x / d as Q16 from x (ticks, 0 <= x <= 2^21) and reciprocal_q31(d).
constexpr std::int32_t ratio_q16(Tick x, std::uint32_t recip_q31) {
  return static_cast<std::int32_t>(
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) * recip_q31 + (1u << 14)) >> 15);
}


namespace detail {
// round(2^(i/256) · 2^30), i = 0..256: Q30 mantissas of 2^x on [0, 1].
inline constexpr std::uint32_t kExp2Q30[257] = {
#include "mien/engine/exp2_table.inc"
};
}  // namespace detail

// 2^f for a fraction f (Q16, [0, 1)) as a Q30 mantissa in [2^30, 2^31]
// (inline: the tick path calls it hundreds of times).
constexpr std::uint32_t exp2_mantissa_q30(std::uint32_t f) {
  const std::uint32_t i = (f >> 8) & 0xFFu;
  const std::uint32_t frac = f & 0xFFu;
  const std::uint32_t a = detail::kExp2Q30[i];
  return a + (((detail::kExp2Q30[i + 1] - a) * frac + 128u) >> 8);
}

// 2^u, u Q16 in [-16, 2], result Q14 (bound above). Inline: the channels'
// curves and the resolver call it a dozen times a tick.
constexpr q14 exp2_q14(std::int32_t u_q16) {
  if (u_q16 > 2 * kRatioOne) u_q16 = 2 * kRatioOne;  // documented domain [-16, 2]
  const std::int32_t n = u_q16 >> 16;  // floor (arithmetic shift)
  const std::uint32_t m = exp2_mantissa_q30(static_cast<std::uint32_t>(u_q16) & 0xFFFFu);  // Q30, [1, 2]
  const std::int32_t shift = 16 - n;  // Q30 * 2^n -> Q14
  if (shift >= 32) return 0;
  return static_cast<q14>((m + (1u << (shift - 1))) >> shift);
}

// φ+(x, D) = 2^(x/D) - 1 with r = x/D as Q16, clamped to [0, 1].
constexpr q14 phi_onset(std::int32_t r_q16) {
  if (r_q16 <= 0) return 0;
  if (r_q16 >= kRatioOne) return kOne;
  return exp2_q14(r_q16) - kOne;
}
// φ−(x, D) = 2^(1 - x/D) - 1 with r = x/D as Q16, clamped to [0, 1].
constexpr q14 phi_offset(std::int32_t r_q16) { return phi_onset(kRatioOne - r_q16); }

// a * b for Q14 operands, rounded half up (arithmetic shift, C++20).
constexpr q14 mul_q14(q14 a, q14 b) { return (a * b + (1 << 13)) >> 14; }

// Seconds-free conversions for the front-end live outside the engine.

}  // namespace mien
