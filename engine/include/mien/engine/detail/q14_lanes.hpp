// The in-channel curve arithmetic (engine/src/engine.cpp) written so that
// every step stays in 16 bits: the loops over 40 parameters then run 8
// lanes per 128-bit register (SSE2 pmulhw/pmullw/psubusw/pmaxsw, NEON alike)
// instead of 4 lanes of 32-bit arithmetic that SSE2 has no min/max or
// 32-bit multiply for. Each function returns exactly what the int32 formula
// it replaces returns after narrowing to int16 (tests/engine/q14_lanes_test
// compares them over the whole input ranges): additions and subtractions
// agree modulo 2^16, and the products are split exactly (below).
#pragma once
#include <cstdint>

#include "mien/engine/fixed.hpp"

namespace mien::detail {

// Only where the compiler has 128-bit integer vectors (x86-64's SSE2,
// AArch64's NEON) are the 16-bit forms cheaper; a scalar core (the
// Cortex-M4) keeps the int32 forms, which take fewer instructions there.
// Both give the same values, so frames do not depend on the choice.
#if defined(__SSE2__) || defined(__ARM_NEON)
inline constexpr bool kSimdLanes = true;
#else
inline constexpr bool kSimdLanes = false;
#endif

// Before a loop over the 40 parameters in 16-bit lanes: its vectorised form
// (5 blocks of 8) unrolled, without a counter, a compare and a branch per
// block (GCC keeps the loop otherwise). A scalar core keeps the plain loop:
// the Cortex-M4's flash is short.
#if defined(__SSE2__) || defined(__ARM_NEON)
#define MIEN_LANES_UNROLL _Pragma("GCC unroll 5")
#else
#define MIEN_LANES_UNROLL
#endif

// narrow(mul_q14(a, b)) = (int16)((a·b + 2^13) >> 14) for any int16 a, b.
// With a·b = hi·2^16 + lo (hi the signed high half, lo the unsigned low
// half), (a·b + 2^13) >> 14 = 4·hi + ((lo + 2^13) >> 14), and
// (lo + 2^13) >> 14 = ((lo >> 1) + 2^12) >> 13, which cannot overflow 16 bits.
inline q14_storage mul_q14_lane(q14_storage a, q14_storage b) {
  // Each half written the way compilers recognise as one 16-bit multiply
  // (pmulhw, pmullw): the high half of the int32 product, and the product
  // of the unsigned 16-bit patterns modulo 2^16 (which is its low half).
  const auto hi = static_cast<std::uint16_t>(static_cast<std::int16_t>((a * b) >> 16));
  const auto lo = static_cast<std::uint16_t>(static_cast<std::uint32_t>(static_cast<std::uint16_t>(a)) *
                                             static_cast<std::uint16_t>(b));
  const auto round = static_cast<std::uint16_t>(static_cast<std::uint16_t>((lo >> 1) + 4096u) >> 13);
  return static_cast<q14_storage>(static_cast<std::uint16_t>((hi << 2) + round));
}

// A per-tick factor with its value range hidden from the optimiser (an
// empty asm that "may change" it): knowing a factor lies in [0, 1], GCC 12
// widens the lanes' 16-bit multiplies to 32 bits (pmuludq and shuffles,
// 3× the instructions) instead of using pmulhw. No code is emitted for it.
inline q14_storage lane_factor(q14_storage v) {
  asm("" : "+r"(v));
  return v;
}

// The per-tick factors of a transition (see transition_lane), prepared once
// per movement and tick.
struct TransitionFactors {
  q14 e_rise;          // 2^(x/Do), Q14 in [1, 4] (the int32 form's factor)
  std::uint16_t rise;  // e_rise − 1 as Q14, capped at 2 (2^15): >= every −(h − PV) of a rise
  q14_storage fall;    // e_fall, Q14 in [0, 1]
  q14_storage fall_minus_one;  // e_fall − 1, Q14 in [−1, 0]
#if defined(__SSE2__)
  std::uint16_t fall_twice;  // 2·e_fall, Q14 in [0, 2^15] (transition_x8's product)
  std::uint16_t fall_gap;    // 1 − e_fall, Q14 in [0, 1]
#endif
};

// e_rise = 2^(x/Do) >= 1 (Q14, up to 4), e_fall = 2^(−x/Dr1) in [0, 1] (Q14).
inline TransitionFactors transition_factors(q14 e_rise, q14_storage e_fall) {
  const q14 rise = e_rise - kOne;  // >= 0: exp2_q14 of a non-negative exponent is >= 1
  TransitionFactors f;
  f.e_rise = e_rise;
  f.rise = static_cast<std::uint16_t>(lane_factor(static_cast<q14_storage>(rise > 0x8000 ? 0x8000 : rise)));
  f.fall = lane_factor(e_fall);
  f.fall_minus_one = lane_factor(static_cast<q14_storage>(e_fall - kOne));
#if defined(__SSE2__)
  f.fall_twice = static_cast<std::uint16_t>(2 * e_fall);
  f.fall_gap = static_cast<std::uint16_t>(kOne - e_fall);
#endif
  return f;
}

// The transition of paper-notes §3 (engine.cpp's comment on it gives the
// derivation) for one parameter, pv = PV and excess = h − PV (Q14):
//   rise (excess < 0):  min(PV + excess + e_rise − 1, PV) = PV − max(−excess − (e_rise − 1), 0)
//                       (an unsigned saturating subtraction: −excess <= 2^15 fits uint16)
//   fall (excess >= 0): max(PV + e_fall − 1 + excess·e_fall, PV) = PV + max(e_fall − 1 + excess·e_fall, 0)
//                       (e_fall − 1 + excess·e_fall lies in [−1, 2): int16)
// Both terms without a select: with up = max(excess, 0) and down = up − excess
// = max(−excess, 0), the rise's term of down is 0 on a fall (down = 0) and
// the fall's term of up is max(e_fall − 1, 0) = 0 on a rise (up = 0,
// e_fall <= 1), so the value is PV − rise term + fall term: half the lane
// operations of computing both and selecting.
inline q14_storage transition_lane(q14_storage pv, q14_storage excess, const TransitionFactors& f) {
  const q14_storage up = excess > 0 ? excess : q14_storage{0};
  const auto down = static_cast<std::uint16_t>(static_cast<std::uint16_t>(up) - static_cast<std::uint16_t>(excess));
  const auto short_of_pv = static_cast<std::uint16_t>(down > f.rise ? down - f.rise : 0);
  const auto over = static_cast<q14_storage>(f.fall_minus_one + mul_q14_lane(up, f.fall));
  return static_cast<q14_storage>(static_cast<std::uint16_t>(static_cast<std::uint16_t>(pv) - short_of_pv +
                                                             static_cast<std::uint16_t>(over > 0 ? over : 0)));
}

#if defined(__SSE2__)
// transition_lane on 8 parameters in SSE2's own instructions, which GCC does
// not find in the form above: the rise's term max(down − (e_rise − 1), 0) and
// the fall's max(up·e_fall − (1 − e_fall), 0) as unsigned saturating
// subtractions (psubusw), and the product, up·e_fall rounded (Q14; up in
// [0, 2^15), e_fall in [0, 1]), as the unsigned high half of 2·up × 2·e_fall
// (both fit 16 bits unsigned: (4·up·e_fall + 2^15) >> 16 is (up·e_fall +
// 2^13) >> 14) plus bit 15 of its low half (pmulhuw, pmullw). The same
// values as transition_lane (tests/engine/q14_lanes_test.cpp).
using Q14x8 = q14_storage __attribute__((vector_size(16)));
using U16x8 = std::uint16_t __attribute__((vector_size(16)));
inline U16x8 saturating_sub_x8(U16x8 a, U16x8 b) {
#if __has_builtin(__builtin_ia32_psubusw128)
  return reinterpret_cast<U16x8>(__builtin_ia32_psubusw128(reinterpret_cast<Q14x8>(a), reinterpret_cast<Q14x8>(b)));
#else
  return a > b ? a - b : U16x8{};
#endif
}
inline U16x8 high_half_x8(U16x8 a, U16x8 b) {  // (a·b) >> 16, unsigned
#if __has_builtin(__builtin_ia32_pmulhuw128)
  return reinterpret_cast<U16x8>(__builtin_ia32_pmulhuw128(reinterpret_cast<Q14x8>(a), reinterpret_cast<Q14x8>(b)));
#else
  using U32x8 = std::uint32_t __attribute__((vector_size(32)));
  return __builtin_convertvector((__builtin_convertvector(a, U32x8) * __builtin_convertvector(b, U32x8)) >> 16, U16x8);
#endif
}
// The excess's two parts as transition_x8 takes them, which depend on the
// movement only (the engine keeps them with it): down = max(−excess, 0) in
// [0, 2^15] and up2 = 2·max(excess, 0) in [0, 2^16 − 2], unsigned Q14.
inline void transition_parts_x8(const q14_storage* excess, std::uint16_t* down, std::uint16_t* up2) {
  Q14x8 e;
  __builtin_memcpy(&e, excess, sizeof e);
  const Q14x8 zero{};
  const U16x8 up = reinterpret_cast<U16x8>(e > zero ? e : zero);  // max(excess, 0), in [0, 2^15)
  const U16x8 d = up - reinterpret_cast<U16x8>(e);                  // max(−excess, 0), in [0, 2^15]
  const U16x8 u2 = up + up;
  __builtin_memcpy(down, &d, sizeof d);
  __builtin_memcpy(up2, &u2, sizeof u2);
}
// transition_x8 from those parts (5 lane operations fewer than from the excess).
inline void transition_split_x8(const q14_storage* pv, const std::uint16_t* down, const std::uint16_t* up2,
                                const TransitionFactors& f, q14_storage* out) {
  U16x8 p, d, up2v;
  __builtin_memcpy(&p, pv, sizeof p);
  __builtin_memcpy(&d, down, sizeof d);
  __builtin_memcpy(&up2v, up2, sizeof up2v);
  const U16x8 rise = saturating_sub_x8(d, U16x8{} + f.rise);
  const U16x8 fall2 = U16x8{} + f.fall_twice;
  const U16x8 product = high_half_x8(up2v, fall2) + ((up2v * fall2) >> 15);
  const U16x8 fall = saturating_sub_x8(product, U16x8{} + f.fall_gap);
  const U16x8 v = p - rise + fall;
  __builtin_memcpy(out, &v, sizeof v);
}
inline void transition_x8(const q14_storage* pv, const q14_storage* excess, const TransitionFactors& f,
                          q14_storage* out) {
  alignas(16) std::uint16_t down[8], up2[8];
  transition_parts_x8(excess, down, up2);
  transition_split_x8(pv, down, up2, f, out);
}
#endif

// The int32 forms (engine.cpp's comment on the transition derives it).
inline q14_storage mul_q14_int32(q14_storage a, q14_storage b) { return static_cast<q14_storage>(mul_q14(a, b)); }
inline q14_storage transition_int32(q14_storage pv, q14_storage excess, const TransitionFactors& f) {
  const q14 rise = pv + excess + f.e_rise - kOne;
  const q14 fall = pv + f.fall - kOne + ((excess * f.fall + (1 << 13)) >> 14);
  return static_cast<q14_storage>(excess < 0 ? (rise < pv ? rise : pv) : (fall > pv ? fall : static_cast<q14>(pv)));
}

// What the engine's loops call: the form that is cheaper on this target.
inline q14_storage scale_q14(q14_storage a, q14_storage b) {
  if constexpr (kSimdLanes) return mul_q14_lane(a, b);
  else return mul_q14_int32(a, b);
}
inline q14_storage transition_q14(q14_storage pv, q14_storage excess, const TransitionFactors& f) {
  if constexpr (kSimdLanes) return transition_lane(pv, excess, f);
  else return transition_int32(pv, excess, f);
}

}  // namespace mien::detail
