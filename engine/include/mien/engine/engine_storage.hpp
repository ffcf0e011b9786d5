// The engine's storage types: what the core keeps of each admitted movement
// (MovementSlot), of each tick in its lookahead (LookaheadEntry) and, where
// there are 128-bit lanes, of each channel's row at the head (HeadRow); and
// the static storage an Engine<...> hands its core (detail::EngineStorage);
// and the core's private state of a speech cut, of speech behind the head
// and of the head rows.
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
inline constexpr Tick kNoTick = -0x7FFFFFFF;  // "no such tick" (EngineCore::kNone)
inline constexpr Tick kMaxTick = 0x7FFFFFFF;

// The speech cut under way (EngineCore::cut_speech).
struct CutState {
  Tick from = 0, fall = 1;
  std::uint32_t recip = 0;  // reciprocal_q31(fall)
  std::int32_t keep_from = 0;
  LipValues level{};        // Q14, the lips at from − 1
  bool active = false, level_known = false, dropped = false;
  // Speech may resume behind the head (after_cut_fit): no segment added
  // since the cut; the head at which its segments were dropped.
  bool resumable = false;
  Tick drop_head = kNoTick;
};

// Speech from rest behind the head (EngineCore::behind_admissible): the
// first tick to mark again at the next step() (kNoTick: none), and whether
// with the lips only (after_cut_lips: the blocks as marked); the latest
// end of a retired movement of another channel on a parameter in reach;
// the latest emitted tick at which a shared ceiling in reach left the
// ring's value, rose, or held still with its flicker window open; reach,
// the conflicts of the lip parameters, and the same as lanes (0 / −1).
struct BehindState {
  Tick remark_from = kNoTick, busy_until = kNoTick, unrest_at = kNoTick;
  bool lips_only = false;
  std::uint64_t reach = 0;
  std::array<q14_storage, kParamCount> reach_lanes{};
};

// Each channel's piece at the head (evaluate_head_channels): the latest
// movement started at or before the head and the tick up to which it
// stays so (the next one's start; kMaxTick for the latest); none after a
// retirement on the channel.
struct HeadPiece {
  const MovementSlot* slot = nullptr;
  Tick until = 0;
};

// The head rows (HeadRow): the ring (capacity a power of two) and whether
// the lookahead fits in it.
struct HeadRowRing {
  // (with the head rows, where there are lanes: one empty member on a
  // scalar core, not three, which took it 8 B)
  std::array<HeadPiece, kChannelCount> piece{};
  // The earliest start of a channel's second movement (retire's first
  // retirement: none before it), kMaxTick if none.
  Tick retire_at = kMaxTick;
  HeadRow* rows = nullptr;
  std::size_t capacity = 0;
  bool on = false;
  // Graded, the view by runs of L ticks (view_by_runs, L the lookahead;
  // runs begin at multiples of L): the lowest level set from the head's
  // run's first tick prefix_from (kNoTick: not known) up to the head, and
  // the first tick of the run whose rows' view_suffix are built
  // (suffix_from, kNoTick: none); the next run's first tick for each.
  std::array<std::uint8_t, kParamCount> prefix{};
  Tick prefix_from = kNoTick, next_prefix = 0, suffix_from = kNoTick, next_suffix = 0;
};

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
