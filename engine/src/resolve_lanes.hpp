// Private to the engine (engine/src): the lane helpers of the resolver,
// shared by resolve.cpp (the paper's rule and the head) and
// resolve_graded.cpp (the graded rule).
#pragma once

#include <cstdint>

#include "piece.hpp"

namespace mien::engine_src {

// For each byte value, 8 int16 lanes: 0 where the bit is set, all ones where
// it is not. Clearing the blocked parameters of a row is then 5 lookups and
// an AND the compiler vectorises, instead of a loop over the set bits
// (4 KiB of flash, built at compile time).
struct ByteKeepMasks {
  std::array<std::array<std::int16_t, 8>, 256> lanes{};
  constexpr ByteKeepMasks() {
    for (std::size_t b = 0; b < 256; ++b)
      for (std::size_t i = 0; i < 8; ++i) lanes[b][i] = ((b >> i) & 1u) != 0 ? std::int16_t{0} : std::int16_t{-1};
  }
};
inline constexpr ByteKeepMasks kByteKeepMasks{};

// Explicit vectors (GCC/clang vector extensions): 8 int16 lanes, 16 and 8
// bytes. SSE2 / NEON run them as one instruction each; a scalar core (the
// Cortex-M4) gets them lowered lane by lane, the same values.
using Lanes16 = std::int16_t __attribute__((vector_size(16)));
using Bytes16 = std::uint8_t __attribute__((vector_size(16)));
using Bytes8 = std::uint8_t __attribute__((vector_size(8)));
using Mask8 = std::int8_t __attribute__((vector_size(8)));
static_assert(kParamCount == 40);  // 5 blocks of 8 lanes; 16 + 16 + 8 bytes

inline Lanes16 load_lanes(const q14_storage* p) {
  Lanes16 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store_lanes(q14_storage* p, Lanes16 v) { __builtin_memcpy(p, &v, sizeof v); }
inline Lanes16 splat(std::int16_t x) { return Lanes16{x, x, x, x, x, x, x, x}; }
// All ones in the lanes of block b (parameters 8b..8b+7) not in set.
inline Lanes16 keep_lanes(std::uint64_t set, std::size_t b) {
  return load_lanes(kByteKeepMasks.lanes[(set >> (8 * b)) & 0xFFu].data());
}
// 8 bytes widened to 8 int16 lanes (0..255): interleaved with zeros
// (punpcklbw; GCC 12's __builtin_convertvector of 8 bytes loads them twice
// and shuffles). The targets with lanes are little-endian.
// 8 bytes into the low half of 16, the high half 0 (movq; a memcpy into a
// zeroed vector went through the stack).
inline Bytes16 load_low8(const std::uint8_t* p) {
  using Words2 = std::uint64_t __attribute__((vector_size(16)));
  std::uint64_t x;
  __builtin_memcpy(&x, p, sizeof x);
  const Words2 v = {x, 0};
  Bytes16 out;
  __builtin_memcpy(&out, &v, sizeof out);
  return out;
}
inline Lanes16 widen_bytes8(const std::uint8_t* p) {
  const Bytes16 v = load_low8(p);
  const Bytes16 w = __builtin_shufflevector(v, Bytes16{}, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  Lanes16 out;
  __builtin_memcpy(&out, &w, sizeof out);
  return out;
}
// A ring ceiling (Q8, 255 = none) as Q14 in 8 lanes: 255 is 1, else c << 6
// ((c + 1) >> 8 is 1 for 255 only: no select).
inline Lanes16 ceiling_q14(const std::uint8_t* p) {
  const Lanes16 c = widen_bytes8(p);
  return (c + ((c + 1) >> 8)) << 6;
}
inline Lanes16 min_lanes(Lanes16 a, Lanes16 b) { return a < b ? a : b; }
// Every lane of a mask (0 or −1 lanes) set.
inline bool all_lanes(Lanes16 mask) {
  std::uint64_t halves[2];
  __builtin_memcpy(halves, &mask, sizeof halves);
  return (halves[0] & halves[1]) == ~std::uint64_t{0};
}
// a + b saturated at 2^15 − 1 (paddsw on x86; a and b >= 0 here).
inline Lanes16 add_saturated(Lanes16 a, Lanes16 b) {
#if defined(__SSE2__) && __has_builtin(__builtin_ia32_paddsw128)
  return __builtin_ia32_paddsw128(a, b);
#else
  const Lanes16 room = splat(0x7FFF) - a;
  return a + (b < room ? b : room);
#endif
}

// The parameters of a row (40 lanes, Q14) whose value is above eps
// (0 < eps < 1), as bits: the activated ones (|F| > eps) among the muscles,
// whose curves are >= 0 (their targets and the values they start from are),
// so among the conflicting parameters. On x86 two blocks' lane masks packed
// to 16 bytes and their sign bits taken (packsswb, pmovmskb); elsewhere each
// block's 8 masks narrowed to bytes, one bit a byte gathered by a multiply
// (no carries: the bits are distinct).
inline std::uint64_t above_bits(const q14_storage* v, q14 eps) {
  const Lanes16 above = splat(static_cast<std::int16_t>(eps));
  const auto test = [&](std::size_t b) { return load_lanes(v + 8 * b) > above; };
#if defined(__SSE2__)
  const auto bits16 = [](Lanes16 lo, Lanes16 hi) {
    return std::uint64_t{static_cast<std::uint16_t>(__builtin_ia32_pmovmskb128(__builtin_ia32_packsswb128(lo, hi)))};
  };
  return bits16(test(0), test(1)) | bits16(test(2), test(3)) << 16 | bits16(test(4), Lanes16{}) << 32;
#else
  std::uint64_t out = 0;
  MIEN_LANES_UNROLL
  for (std::size_t b = 0; b < kParamCount / 8; ++b) {
    const Mask8 m = __builtin_convertvector(test(b), Mask8);
    std::uint64_t w;
    __builtin_memcpy(&w, &m, sizeof w);
    out |= (((w & 0x8040201008040201u) * 0x0101010101010101u) >> 56) << (8 * b);
  }
  return out;
#endif
}

// a + b saturated at 255 in each byte (paddusb on x86; GCC 12 does not find
// it in the compare-and-select form, which NEON and a scalar core get).
inline Bytes16 add_saturated(Bytes16 a, Bytes16 b) {
#if defined(__SSE2__) && __has_builtin(__builtin_ia32_paddusb128)
  using Chars16 = char __attribute__((vector_size(16)));
  return reinterpret_cast<Bytes16>(__builtin_ia32_paddusb128(reinterpret_cast<Chars16>(a), reinterpret_cast<Chars16>(b)));
#else
  const Bytes16 room = ~a;
  return a + (b < room ? b : room);
#endif
}

// 40 bytes as 16 + 16 + 8 lanes.
struct ByteRow {
  Bytes16 a, b;
  Bytes8 c;
};
inline ByteRow load_row(const std::uint8_t* p) {
  ByteRow r;
  __builtin_memcpy(&r.a, p, 16);
  __builtin_memcpy(&r.b, p + 16, 16);
  __builtin_memcpy(&r.c, p + 32, 8);
  return r;
}
inline void store_row(std::uint8_t* p, const ByteRow& r) {
  __builtin_memcpy(p, &r.a, 16);
  __builtin_memcpy(p + 16, &r.b, 16);
  __builtin_memcpy(p + 32, &r.c, 8);
}

}  // namespace mien::engine_src
