// The engine's storage types: what the core keeps of each admitted movement
// (MovementSlot), of each tick in its lookahead (LookaheadEntry) and, where
// there are 128-bit lanes, of each channel's row at the head (HeadRow); and
// the static storage an Engine<...> hands its core (detail::EngineStorage).
// engine.hpp includes it; nothing else needs to.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "mien/engine/channel.hpp"
#include "mien/engine/detail/q14_lanes.hpp"
#include "mien/engine/fixed.hpp"
#include "mien/engine/frame.hpp"
#include "mien/engine/limits.hpp"
#include "mien/engine/lips.hpp"
#include "mien/engine/observer.hpp"
#include "mien/engine/params.hpp"
#include "mien/engine/ring.hpp"

namespace mien {

// A movement as the engine keeps it once admitted.
struct MovementSlot {
  Tick start, end, onset, offset;
  Tick prev_offset;                         // Dr of the movement before (overlap only)
  std::uint32_t recip_onset, recip_offset;  // reciprocal_q31 of Do, Dr
  std::uint32_t recip_prev_offset;          // of Dr of the movement before (the fall's curve)
  q14 rise_at_release;                      // 2^(x/Do) at x = Te − Dr − Ts (transition value there)
  q14_storage fall_at_release;              // 2^(−x/Dr_prev) at the same x
  bool overlap;             // started before the previous movement ended (Ts2 < Te1)
  // The head's activation test without curves, exact: until Te − Dr every
  // value lies between h and PV (the transition is monotone and capped) or
  // is PV (the apex), so |F| > ε is known from those two ends.
  std::uint64_t sure_active;  // |F| > ε wherever the piece is between its start and Te − Dr
  std::uint64_t ambiguous;    // overlap only: the interval [h, PV] straddles ε; evaluate
  std::array<q14_storage, kParamCount> target;  // PV, Q14
  std::array<q14_storage, kParamCount> excess;  // h − PV, h = channel curve at Ts (overlap only), Q14
#if defined(__SSE2__)
  // x86: the excess as detail::transition_x8 takes it (transition_parts_x8):
  // max(−excess, 0) and 2·max(excess, 0), unsigned Q14, once at admission.
  std::array<std::uint16_t, kParamCount> down;
  std::array<std::uint16_t, kParamCount> up2;
#endif
};

// A set of the 40 parameters in 5 bytes: bits 0..31 and 32..39 apart (the
// lookahead ring holds 64 ticks of six of them: this saves 1 KiB of RAM
// over uint64, and two loads put one back together).
class ParamSet {
 public:
  constexpr std::uint64_t get() const { return low_ | (static_cast<std::uint64_t>(high_) << 32); }
  constexpr void set(std::uint64_t m) {
    low_ = static_cast<std::uint32_t>(m);
    high_ = static_cast<std::uint8_t>(m >> 32);
  }
  constexpr bool has(std::size_t p) const { return ((get() >> p) & 1u) != 0; }

 private:
  std::uint32_t low_ = 0;
  std::uint8_t high_ = 0;
} __attribute__((packed, aligned(1)));

// What the head learnt about one tick: blocked[c] = the parameters blocked
// in channel c; and the lip blend there, computed once at the head and
// reused when the tick is emitted (it is the costliest part of a speaking tick).
struct LookaheadEntry {
  std::array<ParamSet, kChannelCount> blocked;
  // Graded resolution: per parameter, the ceiling the blocks at this tick
  // and after it set there (Q8 of 1: 0 = fully lowered, 255 = not at all):
  // the lowest over the blocks at j >= t of level_j + descent·(j − t), a
  // level being what the strongest conflicting activation in a higher
  // channel asks for. One ceiling for every channel blocked on the
  // parameter (40 bytes a tick, not 240); at most the level at this tick.
  std::array<std::uint8_t, kParamCount> ceiling;
  LipValues lips;
  bool speaking;
};

// Where there are 128-bit lanes (not on the Cortex-M4, whose RAM is short):
// every channel's own row as the head evaluated it, kept in a ring until the
// tick is emitted, so that each curve is evaluated once (at the head) and
// not again L ticks later. A movement admitted behind the head (late) clears
// its channel's bit of fresh in the ticks it reaches; those rows are
// evaluated again at the emitted tick. The M4 evaluates at both ticks.
struct HeadRow {
  ChannelValues value;  // Q14; rows of channels not in live hold no values
  std::uint32_t live;   // channels with a movement under way at the tick
  std::uint32_t fresh;  // channels whose row is the one the emitted tick needs
  // Graded: the lowest ceiling (Q8) of the ring's ticks from this one to the
  // end of its run of L ticks, once the emitted tick reaches the run (EngineCore::view_by_runs).
  std::array<std::uint8_t, kParamCount> view_suffix;
};
// The head rows an Engine<..., LookaheadCapacity, ...> holds: enough for a
// lookahead of up to 63 ticks (0.3 s up to 210 Hz), fewer where the ring is
// smaller, none on a scalar core. A longer lookahead evaluates at both ticks.
inline constexpr std::size_t kMaxHeadRowTicks = 64;
constexpr std::size_t head_row_ticks(std::size_t lookahead_capacity) {
  return !detail::kSimdLanes ? 0 : (lookahead_capacity < kMaxHeadRowTicks ? lookahead_capacity : kMaxHeadRowTicks);
}

namespace detail {
// The head rows' storage; none (no bytes) where there are none.
template <std::size_t Ticks>
struct HeadRowStorage {
  std::array<HeadRow, Ticks> rows{};
  HeadRow* data() { return rows.data(); }
};
template <>
struct HeadRowStorage<0> {
  HeadRow* data() { return nullptr; }
};

// Storage as a base constructed before EngineCore (see Engine).
template <std::size_t SlotsPerChannel, std::size_t LookaheadCapacity, std::size_t RingFrames, std::size_t Segments>
struct EngineStorage {
  std::array<MovementSlot, SlotsPerChannel * kChannelCount> slot_storage_{};
  std::array<LookaheadEntry, LookaheadCapacity> lookahead_storage_{};
  std::array<LipSegment, Segments> segment_storage_{};
  RingBuffer<Frame, RingFrames> ring_{};
  [[no_unique_address]] HeadRowStorage<head_row_ticks(LookaheadCapacity)> head_row_storage_{};
};
}  // namespace detail

}  // namespace mien
