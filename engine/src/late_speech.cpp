// Speech from rest admitted behind the head (EngineCore::segment_admissible,
// docs/engine.md "Speech from rest behind the head"), where there are
// 128-bit lanes: when it gives the frames of the same speech added in time,
// and the marking again of the ticks the head evaluated from its start on.
//
// Why the frames are the same. Added in time, at the head, the speech's
// lips from its first tick `from` on would have set blocks and graded
// levels there, and the ceilings those levels set reach back up to a
// lookahead L before `from`: the ticks emitted since from − L (and the
// head's blocks and levels in view of them) would have seen them. They
// change nothing there when (behind_admissible)
//  * no other channel holds a movement on a parameter in reach (the
//    conflicts of the lip parameters: what the lips block or lower) in the
//    2·L ticks before `from` (then every value they would have capped is 0,
//    and a cap that began earlier has fallen to 0 by from − L), and
//  * (graded) every shared ceiling in reach followed the ring's value at
//    every tick emitted from from − L on without rising, and held still
//    only with no flicker window open (a ceiling at rest does): the ring
//    with the speech's ramp is the lower of two ramps that do not rise
//    there, so added in time the ceiling would have followed it down; at
//    the next emitted tick it is the ring's value either way, fallen there
//    from the same peak (the window open or not alike).
// The ticks not emitted are marked again (remark_tick: lips, blocks,
// levels, ceilings back to the next emitted tick; the levels only fall, so
// the ring's minimum is the one marking in time gives) and the block runs'
// bookkeeping is set from the ring as marking in time leaves it by the
// next emitted tick (retrack_blocks). tests/engine/late_speech_test.cpp
// holds the frames to those of the speech added in time, bit for bit.
#include "mien/engine/engine.hpp"
#include "mark_blocks.hpp"
#include "piece.hpp"
#include "resolve_lanes.hpp"

namespace mien {

using engine_src::lowest_bit;

// The tick up to which s's curve may be off 0 on a parameter in reach
// (kNone: none), the channel's curve being s's own from its start up to
// `next`, the start of the movement after it on its channel (kMaxTick:
// none yet): up to its end where it has a target there; where it only falls
// into it from the curve before it (a release: its targets there are 0),
// the end of that fall, at 0 from its start + the movement before's
// offset Dr1 on (paper-notes §3: PV + (1 + e)·2^(−x/Dr1) − 1 <= PV for x >=
// Dr1, e = h − PV <= 1 on a muscle; + 1 tick for the factor's rounding).
// 8 lanes at a time (a retire's test, every tick on a dense plan).
Tick EngineCore::reach_until(const MovementSlot& s, Tick next) const {
  if constexpr (detail::kSimdLanes) {
    const q14_storage* reach = behind_[0].reach_lanes.data();
    engine_src::Lanes16 targeted{}, fell{};
    for (std::size_t p = 0; p < kParamCount; p += 8) {
      const engine_src::Lanes16 r = engine_src::load_lanes(reach + p);
      targeted |= engine_src::load_lanes(s.target.data() + p) & r;
      fell |= engine_src::load_lanes(s.excess.data() + p) & r;
    }
    std::uint64_t t[2], f[2];
    __builtin_memcpy(t, &targeted, sizeof t);
    __builtin_memcpy(f, &fell, sizeof f);
    const Tick end = next < s.end ? next : s.end;
    if ((t[0] | t[1]) != 0) return end;
    if ((f[0] | f[1]) != 0) return s.start + s.prev_offset + 1 < end ? s.start + s.prev_offset + 1 : end;
    return kNone;
  }
  return s.end;
}

// s, the first movement on channel c, retired: the next one started at `next`.
void EngineCore::note_retired(std::size_t c, const MovementSlot& s, Tick next) {
  if constexpr (detail::kSimdLanes) {
    Behind& b = behind_[0];
    if (c != index(Channel::speech) && s.end > b.busy_until) {
      const Tick until = reach_until(s, next);
      if (until > b.busy_until) b.busy_until = until;
    }
  }
}

// Whether every other channel's curve is at 0 on the parameters in reach
// from tick `quiet` on, as far as the movements started before `from` and
// the retired ones reach.
bool EngineCore::reach_quiet(Tick from, Tick quiet) const {
  if constexpr (detail::kSimdLanes) {
    if (behind_[0].busy_until > quiet) return false;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      if (c == index(Channel::speech)) continue;
      for (std::size_t i = 0; i < count_[c]; ++i) {
        const MovementSlot& s = slot(c, i);
        if (s.start < from && s.end > quiet && reach_until(s, i + 1 < count_[c] ? slot(c, i + 1).start : kMaxTick) > quiet)
          return false;
      }
    }
    return true;
  }
  return false;
}

bool EngineCore::behind_admissible(Tick from) const {
  if constexpr (detail::kSimdLanes) {
    if (config_.priority[0] != Channel::speech || cut_.active || from >= head_) return false;
    if (!reach_quiet(from, from - 2 * lookahead_)) return false;
    return config_.resolution != Resolution::graded || behind_[0].unrest_at < from - lookahead_;
  }
  return false;
}

// Speech resuming behind the head after a cut (segment_fit): no segment
// added since the cut, speech the highest channel, its first tick `from`
// at the tick after the next emitted one E only, so that the ticks marked
// again (and the frames) are the same wherever the head was when it came:
// before that it waits. Either from the cut's from up to the head at which
// its segments were dropped (the ticks the head marked without them are
// all marked again: what they held down stays so), or later, where no
// other channel's curve is off 0 on a parameter in reach from E − 1 on
// (what came back after the drop is at rest: the blocks and levels the new
// speech sets from E on cap nothing that moves, and no ramp of theirs
// that in time would have begun before E shows). Graded, also where one
// is (a smile the interrupt kept, coming back): its lips only behind the
// head, its blocks and levels from the head on, as for speech added at the
// head, so what they lower yields over a whole lookahead from E while the
// lips already move (graded shows a conflicting muscle partly under the
// lips anyway; the paper's rule never shows both: there it is refused).
EngineCore::SegmentFit EngineCore::after_cut_fit(Tick from) const {
  if constexpr (detail::kSimdLanes) {
    if (config_.priority[0] != Channel::speech || !cut_.resumable || from < cut_.from) return SegmentFit::late;
    if (from > next_emit_tick() + 1) return SegmentFit::waits;
    if (!cut_.dropped) return SegmentFit::late;
    if (from <= cut_.drop_head || reach_quiet(from, from - 2)) return SegmentFit::after_cut;
    return config_.resolution == Resolution::graded ? SegmentFit::after_cut_lips : SegmentFit::late;
  }
  return SegmentFit::late;
}

void EngineCore::remark_behind() {
  if constexpr (detail::kSimdLanes) {
    Behind& b = behind_[0];
    const Tick from = b.remark_from;
    b.remark_from = kNone;
    const bool lips_only = b.lips_only;  // after_cut_lips: the blocks and levels as marked
    b.lips_only = false;
    for (Tick t = from; t < head_; ++t) {
      if (lips_only) lips_activation(t, lookahead_at(t));
      else remark_tick(t);
      // After a cut's drop (after_cut_fit) the head blends its fall by max
      // (cut_after_head): so here too, in the ticks the fall reaches.
      if (cut_.dropped && t < cut_.from + cut_.fall) cut_after_head(t, lookahead_at(t));
    }
    if (!lips_only) retrack_blocks();
  }
}

// Tick t (evaluated, not emitted) marked again as mark_head marks it, with
// the speech now held: its lips, every channel's blocks, and (graded) its
// levels, lowered into the ceilings there and back to the next emitted tick.
void EngineCore::remark_tick(Tick t) {
  if constexpr (!detail::kSimdLanes) return;  // never called there (behind_admissible)
  LookaheadEntry& entry = lookahead_at(t);
  const std::uint64_t lips_active = lips_activation(t, entry);
  const HeadRow* row = head_row(t);
  const bool graded = config_.resolution == Resolution::graded;
  alignas(16) std::array<q14_storage, kParamCount> strongest{};
  std::array<std::uint64_t, kChannelCount> active_in{};
  // The head rows' fold where every channel's row there is fresh; else each
  // channel's curve (mark_blocks: the same sets and values).
  const bool rows = graded && row != nullptr && row->fresh == (1u << kChannelCount) - 1;
  const std::uint64_t any = mark_blocks(t, entry, lips_active, rows ? row : nullptr, strongest.data(), active_in.data());
  if (!graded) return;
  alignas(16) std::array<std::uint8_t, kParamCount> level;
  graded_levels(strongest.data(), any, level.data());
  // The levels only fall with the speech (activations only add): the
  // ceiling there is the lower of the one marked and the new level.
  for (std::size_t p = 0; p < kParamCount; ++p) entry.ceiling[p] = level[p] < entry.ceiling[p] ? level[p] : entry.ceiling[p];
  if constexpr (detail::kSimdLanes) {
    std::uint8_t* block = view_blocks_[static_cast<std::size_t>(t) / kViewBlockTicks % kViewBlocks].data();
    for (std::size_t p = 0; p < kParamCount; ++p) block[p] = level[p] < block[p] ? level[p] : block[p];
  }
  if (any == 0) return;
  if (t > graded_low_until_) graded_low_until_ = t;
  const Tick emit = next_emit_tick();
  walk_back(t, level.data(), t - lookahead_ > emit ? t - lookahead_ : emit);
}

// The block runs' bookkeeping from the ring's masks as marking them in time
// leaves it at the next emitted tick E: graded, per channel the head's
// blocks and, where a block run ended at E or later, its last tick (ahead_;
// an earlier end is dropped at E); the paper's rule, the earliest block at
// E or later (pending_), which is what it looks up there.
void EngineCore::retrack_blocks() {
  if constexpr (!detail::kSimdLanes) return;  // never called there (behind_admissible)
  const Tick emit = next_emit_tick();
  const bool graded = config_.resolution == Resolution::graded;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (graded) {
      head_prev_[c] = lookahead_at(head_ - 1).blocked[c].get();
      ahead_[c] = 0;
      for (Tick t = emit + 1; t < head_; ++t) {
        const std::uint64_t ended = lookahead_at(t - 1).blocked[c].get() & ~lookahead_at(t).blocked[c].get();
        for (std::uint64_t m = ended; m != 0; m &= m - 1) next_block_[c][lowest_bit(m)] = t - 1;
        ahead_[c] |= ended;
      }
      continue;
    }
    pending_[c] = 0;
    for (Tick t = emit; t < head_; ++t) {
      const std::uint64_t fresh = lookahead_at(t).blocked[c].get() & ~pending_[c];
      for (std::uint64_t m = fresh; m != 0; m &= m - 1) next_block_[c][lowest_bit(m)] = t;
      pending_[c] |= fresh;
    }
  }
}

}  // namespace mien
