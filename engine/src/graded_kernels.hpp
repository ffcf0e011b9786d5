// Private to the engine (engine/src): the graded rule's kernels that
// graded_head.cpp and resolve_graded.cpp run on the head's levels and the ring's ceilings: the
// level of an activation, the levels lowered in byte lanes, the lowest
// ceiling of a view, the strongest activations folded.
#pragma once

#include "resolve_lanes.hpp"

// The graded tick's own parts inlined into it where flash is no object (no
// call each; the Cortex-M4 keeps them apart).
#if defined(__SSE2__) || defined(__ARM_NEON)
#define MIEN_GRADED_FLATTEN [[gnu::flatten]]
#else
#define MIEN_GRADED_FLATTEN
#endif

namespace mien::engine_src {

// Graded: the level a strong (not full) need holds a conflicting muscle at, Q8 (0.55).
constexpr q14 kStrongLevelQ8 = 140;

// The graded level, Q8, of a conflicting activation r = a/full (Q14, [0, 1]):
// max(1 − r², min(0.55, 3.5 · (1 − r))). A weak need lowers by its square
// (a funneler at 0.43, the "v" of Figure 7, leaves a smile 0.81); a strong
// one holds at 0.55 (a rounded vowel or bilabial at 0.8–0.84 leaves the
// smile above half: with the square alone it kept half its apex only 49.7 %
// of a sentence); from 0.84 on it falls linearly to 0 at full, where it
// blocks fully (a blink under surprise).
constexpr std::uint8_t graded_level_q8(q14 r) {
  const q14 square = 255 - ((mul_q14(r, r) * 255 + (kOne / 2)) >> 14);
  const q14 fall = (7 * 255 * (kOne - r) + kOne) >> 15;  // 3.5 · (1 − r), Q8, rounded
  const q14 knee = fall < kStrongLevelQ8 ? fall : kStrongLevelQ8;
  return static_cast<std::uint8_t>(square > knee ? square : knee);
}

// The same for every r, where flash is no object (cores with 128-bit lanes):
// one load instead of the products (16 KiB, built at compile time).
struct LevelTable {
  std::array<std::uint8_t, kOne + 1> q8{};
  constexpr LevelTable() {
    for (q14 r = 0; r <= kOne; ++r) q8[static_cast<std::size_t>(r)] = graded_level_q8(r);
  }
};
inline std::uint8_t graded_level_of(q14 r) {
  if constexpr (detail::kSimdLanes) {
    static constexpr LevelTable kLevels{};
    return kLevels.q8[static_cast<std::size_t>(r)];
  }
  return graded_level_q8(r);
}

// Each byte value in all 16 lanes (4 KiB, built at compile time): one load
// for a level's splat.
struct ByteSplats {
  std::array<std::array<std::uint8_t, 16>, 256> rows{};
  constexpr ByteSplats() {
    for (std::size_t v = 0; v < 256; ++v) rows[v].fill(static_cast<std::uint8_t>(v));
  }
};
inline constexpr ByteSplats kByteSplats{};

// The levels of grade_head in byte lanes: for each q in set, level l_q on
// every parameter q conflicts with (free[q]: 0 there, 0xFF elsewhere: no
// lane rises), each of a, b, c (parameters 0..15, 16..31 and 32..39, in the
// low half of c) the lowest of them; levels_of(q) gives l_q. Vectors (bits
// 1, 2, 4 for a, b, c) are those q's conflicts fall in: the others are left.
template <unsigned Vectors, typename LevelOf>
inline void lower_class(std::uint64_t set, const std::array<std::uint8_t, kParamCount>* free, LevelOf& levels_of,
                        Bytes16& a, Bytes16& b, Bytes16& c) {
  for (std::uint64_t m = set; m != 0; m &= m - 1) {
    const std::size_t q = lowest_bit(m);
    Bytes16 l;
    __builtin_memcpy(&l, kByteSplats.rows[levels_of(q)].data(), 16);
    const std::uint8_t* row = free[q].data();
    if constexpr ((Vectors & 1u) != 0) {
      Bytes16 x;
      __builtin_memcpy(&x, row, 16);
      x |= l;
      a = x < a ? x : a;
    }
    if constexpr ((Vectors & 2u) != 0) {
      Bytes16 x;
      __builtin_memcpy(&x, row + 16, 16);
      x |= l;
      b = x < b ? x : b;
    }
    if constexpr ((Vectors & 4u) != 0) {
      const Bytes16 x = engine_src::load_low8(row + 32) | l;
      c = x < c ? x : c;
    }
  }
}
// lower_class over the classes of any (classes[v]: the parameters whose
// conflicts fall in the vectors v), into level (40 bytes).
template <typename LevelOf>
void lower_levels(std::uint64_t any, const std::array<std::uint8_t, kParamCount>* free, const std::uint64_t* classes,
                  LevelOf levels_of, std::uint8_t* level) {
  Bytes16 a, b, c = engine_src::load_low8(level + 32);
  __builtin_memcpy(&a, level, 16);
  __builtin_memcpy(&b, level + 16, 16);
  lower_class<1>(any & classes[1], free, levels_of, a, b, c);
  lower_class<2>(any & classes[2], free, levels_of, a, b, c);
  lower_class<3>(any & classes[3], free, levels_of, a, b, c);
  lower_class<4>(any & classes[4], free, levels_of, a, b, c);
  lower_class<5>(any & classes[5], free, levels_of, a, b, c);
  lower_class<6>(any & classes[6], free, levels_of, a, b, c);
  lower_class<7>(any & classes[7], free, levels_of, a, b, c);
  __builtin_memcpy(level, &a, 16);
  __builtin_memcpy(level + 16, &b, 16);
  __builtin_memcpy(level + 32, &c, 8);
}

inline ByteRow lower(ByteRow view, const std::uint8_t* row) {
  const ByteRow c = load_row(row);
  return ByteRow{c.a < view.a ? c.a : view.a, c.b < view.b ? c.b : view.b, c.c < view.c ? c.c : view.c};
}

// view lowered to the ring's ceilings over the ticks [from, to): the ring's
// slots as at most two runs of consecutive entries (a pointer step each
// instead of an index masked and scaled).
inline ByteRow lower_by_ring(ByteRow view, const LookaheadEntry* ring, std::size_t mask, Tick from, Tick to) {
  for (Tick t = from; t < to;) {
    const std::size_t first = static_cast<std::size_t>(t) & mask;
    const std::size_t left = static_cast<std::size_t>(to - t);
    const std::size_t run = left < mask + 1 - first ? left : mask + 1 - first;
    const LookaheadEntry* e = ring + first;
    for (const LookaheadEntry* end = e + run; e != end; ++e) view = lower(view, e->ceiling.data());
    t += static_cast<Tick>(run);
  }
  return view;
}

// The activated values of a row (those in active) folded into strongest
// (40 lanes, Q14). Only the activated parameters count (the blend's tails do
// not block); conflicting parameters are muscles, >= 0.
inline void fold_strongest(const q14_storage* row, std::uint64_t active, bool blended, q14_storage* strongest) {
  if constexpr (!detail::kSimdLanes) {  // a scalar core: the set bits only (lane code costs flash there)
    for (std::uint64_t m = active; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      strongest[p] = row[p] > strongest[p] ? row[p] : strongest[p];
    }
    return;
  }
  // A movement's row is within ε where not activated (by the test, or a
  // transition's bounds), below any activated value > ε: only the blend's
  // row (its tails) needs the mask.
  if (!blended) {
    MIEN_LANES_UNROLL
    for (std::size_t b = 0; b < kParamCount / 8; ++b) {
      const Lanes16 a = load_lanes(row + 8 * b);
      const Lanes16 top = load_lanes(strongest + 8 * b);
      store_lanes(strongest + 8 * b, a > top ? a : top);
    }
    return;
  }
  MIEN_LANES_UNROLL
  for (std::size_t b = 0; b < kParamCount / 8; ++b) {
    const Lanes16 a = load_lanes(row + 8 * b) & ~keep_lanes(active, b);
    const Lanes16 top = load_lanes(strongest + 8 * b);
    store_lanes(strongest + 8 * b, a > top ? a : top);
  }
}

}  // namespace mien::engine_src
