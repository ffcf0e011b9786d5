// Private to the engine (engine/src): the head's marking of one tick, which
// mark_head (resolve.cpp) runs at the head and remark_tick (late_speech.cpp)
// again behind it, and its fold over the head rows (graded_head_rows); inline in both (a call of its own cost the dense tick
// 35-47 instructions).
#pragma once

#include "piece.hpp"
#include "resolve_lanes.hpp"

namespace mien {

// Graded at the head where the rows are evaluated already (HeadRow): mark_head's
// loop over the channels by priority, each one's blocks (the conflicts of
// what the channels above it activate) into entry, its activated conflicting
// parameters (the test on its row, and the blend's for speech) into
// active_in and, folded into strongest (40 lanes, Q14), their values: the
// same sets and values as graded_activation on each channel, the strongest
// values kept in 5 vectors across the channels. Returns the union of the sets.
inline std::uint64_t EngineCore::graded_head_rows(const HeadRow& head, LookaheadEntry& entry, std::uint64_t lips_active,
                                           q14_storage* strongest, std::uint64_t* active_in) {
  if constexpr (!detail::kSimdLanes) return 0;  // no head rows there: graded_activation
  engine_src::Lanes16 top[kParamCount / 8] = {};
  // The activated values of a row folded into top: a movement's row is within
  // ε where not activated (below any activated value > ε), so unmasked; the
  // blend's row (its tails) masked by the set.
  const auto fold = [&top](const q14_storage* row, std::uint64_t active, bool blended) {
    MIEN_LANES_UNROLL
    for (std::size_t b = 0; b < kParamCount / 8; ++b) {
      engine_src::Lanes16 a = engine_src::load_lanes(row + 8 * b);
      if (blended) a &= ~engine_src::keep_lanes(active, b);
      top[b] = a > top[b] ? a : top[b];
    }
  };
  std::uint64_t blocked_below = 0, any = 0;
  for (std::size_t r = 0; r < kChannelCount; ++r) {
    const std::size_t c = index(config_.priority[r]);
    entry.blocked[c].set(blocked_below);
    if (r == kChannelCount - 1) break;
    const bool live = ((head.live >> c) & 1u) != 0;
    const q14_storage* row = head.value[c].data();
    // Conflicting parameters are muscles: activated where above ε.
    std::uint64_t active = live ? engine_src::above_bits(row, config_.threshold) & conflicting_mask_ : 0;
    if (c == index(Channel::speech)) {
      active |= lips_active & conflicting_mask_;
      if (entry.speaking) {  // movements and blend by max
        alignas(16) std::array<q14_storage, kParamCount> scratch;
        if (live) __builtin_memcpy(scratch.data(), row, sizeof scratch);
        else scratch.fill(0);
        LipChannel::apply(entry.lips, scratch.data());
        if (active != 0) fold(scratch.data(), active, true);
      } else if (active != 0) {
        fold(row, active, false);
      }
    } else if (active != 0) {
      fold(row, active, false);
    }
    active_in[c] = active;
    any |= active;
    blocked_below |= engine_src::conflicts_of(active, memo_active_[r], memo_conflicts_[r], conflicts_.data());
  }
  for (std::size_t b = 0; b < kParamCount / 8; ++b) engine_src::store_lanes(strongest + 8 * b, top[b]);
  return any;
}

// The blocks at t into entry, channel by channel by priority (the conflicts
// of what the channels above each one activate); the activated conflicting
// parameters of each channel into active_in, and their union returned;
// graded, their strongest values into strongest (40 lanes, Q14). rows:
// graded with every channel's row at t evaluated (graded_head_rows' fold);
// else each channel's test or curve (the same sets and values).
inline std::uint64_t EngineCore::mark_blocks(Tick t, LookaheadEntry& entry, std::uint64_t lips_active, const HeadRow* rows,
                                             q14_storage* strongest, std::uint64_t* active_in) {
  if (rows != nullptr) return graded_head_rows(*rows, entry, lips_active, strongest, active_in);
  const bool graded = config_.resolution == Resolution::graded;
  std::uint64_t blocked_below = 0;  // conflicts of everything activated in higher channels
  std::uint64_t any = 0;
  for (std::size_t r = 0; r < kChannelCount; ++r) {
    const std::size_t c = index(config_.priority[r]);
    entry.blocked[c].set(blocked_below);
    if (r == kChannelCount - 1) break;
    // The speech channel is the max of its movements and the blend: active
    // where either is (both are >= 0 on the lip parameters).
    std::uint64_t active = 0;
    if (graded) {
      active = graded_activation(c, t, entry, lips_active, strongest);
    } else {
      active = head_activation(c, t);
      if (c == index(Channel::speech)) active |= lips_active & conflicting_mask_;
    }
    active_in[c] = active;
    any |= active;
    blocked_below |= engine_src::conflicts_of(active, memo_active_[r], memo_conflicts_[r], conflicts_.data());
  }
  return any;
}

}  // namespace mien
