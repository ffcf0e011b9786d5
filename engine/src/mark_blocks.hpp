// Private to the engine (engine/src): the head's marking of one tick, which
// mark_head (resolve.cpp) runs at the head and remark_tick (late_speech.cpp)
// again behind it; inline in both (a call of its own cost the dense tick
// 35-47 instructions).
#pragma once

#include "piece.hpp"

namespace mien {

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
