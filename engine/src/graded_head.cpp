// The graded conflict resolution at the head (docs/engine.md "Across
// channels", the default rule): each channel's activated conflicting
// values, the levels they set, and the ceilings those set on the earlier
// ticks still in the lookahead ring (the walk back). The ceiling at the
// emitted tick and the caps: resolve_graded.cpp.
#include "graded_kernels.hpp"

namespace mien {
namespace {

using engine_src::Bytes16;
using engine_src::evaluate_piece;
using engine_src::fold_strongest;
using engine_src::graded_level_of;
using engine_src::load_row;
using engine_src::lower;
using engine_src::lower_levels;
using engine_src::lowest_bit;
using engine_src::magnitude;
using engine_src::store_row;

}  // namespace

// Graded at the head: channel c's activated conflicting parameters (the same
// test as head_activation, plus the blend's for speech) and, folded into
// strongest (40 lanes, Q14), their values. The row is evaluated at most once:
// at an apex it is PV itself; a transition or a curve is evaluated over the
// conflicting parameters only.
std::uint64_t EngineCore::graded_activation(std::size_t c, Tick h, const LookaheadEntry& entry,
                                            std::uint64_t lips_active, q14_storage* strongest) const {
  alignas(16) std::array<q14_storage, kParamCount> scratch;
  const q14_storage* row = nullptr;
  std::uint64_t active = 0;
  const MovementSlot* s = piece_at(c, h);
  // The piece's row at h into scratch (only the conflicting parameters'
  // part when they all lie below 32).
  const auto evaluate_row = [&] {
    if (conflicting_below_32_) {
      evaluate_piece<32>(*s, h, scratch.data());
      for (std::size_t p = 32; p < kParamCount; ++p) scratch[p] = 0;
    } else {
      evaluate_piece(*s, h, scratch.data());
    }
    return scratch.data();
  };
  if (s != nullptr && h < s->end && (h > s->start || s->overlap)) {
    const bool release = h > s->end - s->offset;
    const bool onset = !s->overlap && h - s->start < s->onset;
    if (!release && !onset && !s->overlap) {  // the apex: every sure_active bit, nothing ambiguous
      row = s->target.data();
      active = s->sure_active;
    } else if (release || onset) {  // a curve: every conflicting parameter is tested
      row = evaluate_row();
      for (std::uint64_t m = conflicting_mask_; m != 0; m &= m - 1) {
        const std::size_t q = lowest_bit(m);
        if (magnitude(scratch[q]) > config_.threshold) active |= std::uint64_t{1} << q;
      }
    } else if (const std::uint64_t maybe = (s->sure_active | s->ambiguous) & conflicting_mask_; maybe != 0) {
      // A transition, evaluated only if a conflicting parameter may be
      // activated (the rest stays within ε, below any activated blend value
      // it might be maxed with, and counts nowhere).
      row = evaluate_row();
      active = s->sure_active;
      for (std::uint64_t m = s->ambiguous & conflicting_mask_; m != 0; m &= m - 1) {
        const std::size_t q = lowest_bit(m);
        if (magnitude(scratch[q]) > config_.threshold) active |= std::uint64_t{1} << q;
      }
    }
    active &= conflicting_mask_;
  }
  bool blended = false;  // the row holds the lip blend's tails (not activated, maybe above ε)
  if (c == index(Channel::speech)) {
    active |= lips_active & conflicting_mask_;
    blended = entry.speaking;
    if (entry.speaking) {  // movements and blend by max
      if (row == nullptr) scratch.fill(0);
      else if (row != scratch.data()) __builtin_memcpy(scratch.data(), row, sizeof scratch);
      LipChannel::apply(entry.lips, scratch.data());
      row = scratch.data();
    }
  }
  if (row != nullptr && active != 0) fold_strongest(row, active, blended, strongest);
  return active;
}

// Graded: the level of every parameter a higher channel blocks at h, from
// the strongest conflicting activation above it (strongest, over the set
// any), into entry.ceiling; then the ceiling it sets on the earlier ticks
// still in the ring, level + descent × distance, walking back only while it
// lowers one: every ceiling in the ring rises by at most the descent a tick
// toward the past (each is such a ramp), so the first tick it lowers nowhere
// ends the walk.
void EngineCore::graded_levels(const q14_storage* strongest, std::uint64_t any, std::uint8_t* level) const {
  for (std::size_t p = 0; p < kParamCount; ++p) level[p] = 255;
  const q14 full = config_.full_activation;
  const auto level_of = [&](std::size_t q) {
    const q14 a = strongest[q];
    // a/full = a · (2^30/full) / 2^16 (full_recip_, set by configure).
    const q14 r = a >= full ? kOne : static_cast<q14>((static_cast<std::uint64_t>(a) * full_recip_) >> 16);
    return graded_level_of(r);
  };
  if constexpr (detail::kSimdLanes) {
    // full = 1 (the default): r = a, without the product.
    const auto level_at_one = [&](std::size_t q) { return graded_level_of(strongest[q] < kOne ? strongest[q] : kOne); };
    if (full == kOne) lower_levels(any, conflict_free_.data(), level_classes_.data(), level_at_one, level);
    else lower_levels(any, conflict_free_.data(), level_classes_.data(), level_of, level);
  } else {
    for (std::uint64_t m = any; m != 0; m &= m - 1) {
      const std::size_t q = lowest_bit(m);
      const std::uint8_t l = level_of(q);
      for (std::uint64_t n = conflicts_[q]; n != 0; n &= n - 1) {
        const std::size_t p = lowest_bit(n);
        level[p] = l < level[p] ? l : level[p];
      }
    }
  }
  // The jaw always yields fully: its conflicts are articulation (lips that
  // close or touch the teeth need the jaw closed). Conflicts are symmetric:
  // the jaw is blocked by any activated parameter among its own conflicts.
  if ((conflicts_[index(Param::masseter)] & any) != 0) level[index(Param::masseter)] = 0;
}

MIEN_GRADED_FLATTEN void EngineCore::grade_head(Tick h, const q14_storage* strongest, std::uint64_t any, LookaheadEntry& entry) {
  alignas(16) std::array<std::uint8_t, kParamCount> level;
  graded_levels(strongest, any, level.data());
  entry.ceiling = level;
  if constexpr (detail::kSimdLanes) {  // the block's lowest level
    const auto tick = static_cast<std::size_t>(h);  // h >= 0
    std::uint8_t* block = view_blocks_[tick / kViewBlockTicks % kViewBlocks].data();
    if (tick % kViewBlockTicks == 0) {
      store_row(block, load_row(level.data()));
    } else {
      store_row(block, lower(load_row(level.data()), block));
    }
  }
  if constexpr (detail::kSimdLanes) {  // the lowest level of the head's run (view_by_runs)
    HeadRowRing& r = head_rows_[0];
    if (h == r.next_prefix) {
      r.prefix = level;
      r.prefix_from = h;
      r.next_prefix = h + (lookahead_ > 0 ? lookahead_ : 1);
    } else {
      store_row(r.prefix.data(), lower(load_row(level.data()), r.prefix.data()));
    }
  }
  if (any == 0) return;
  graded_low_until_ = h;  // h and the ticks before it may be below 255
  if constexpr (!detail::kSimdLanes) {
    walk_back_scalar(h, level.data());
    return;
  }
  walk_back(h, level.data(), h - lookahead_ > 0 ? h - lookahead_ : 0);
}

// The walk in byte lanes: ramp + descent saturating at 255, the entry's
// ceiling lowered to it where higher, from h − 1 down to stop; it ends at
// the first tick left as it was (every entry is such a ramp). Parameters
// 32..39 in the low half of a third vector (its high half 0 throughout).
void EngineCore::walk_back(Tick h, const std::uint8_t* level, Tick stop) {
  if constexpr (!detail::kSimdLanes) return;  // walk_back_scalar there (lane code costs flash)
  const auto load8 = engine_src::load_low8;
  Bytes16 ramp_a, ramp_b, ramp_c = load8(level + 32);
  Bytes16 descent_a, descent_b, descent_c = load8(descent_q8_.data() + 32);
  __builtin_memcpy(&ramp_a, level, 16);
  __builtin_memcpy(&ramp_b, level + 16, 16);
  __builtin_memcpy(&descent_a, descent_q8_.data(), 16);
  __builtin_memcpy(&descent_b, descent_q8_.data() + 16, 16);
  // The ring's slots stepped back by pointer (wrapping at its start).
  LookaheadEntry* slot = &lookahead_at(h);
  for (Tick t = h - 1; t >= stop; --t) {
    slot = slot == lookahead_ring_ ? lookahead_ring_ + lookahead_mask_ : slot - 1;
    std::uint8_t* e = slot->ceiling.data();
    Bytes16 now_a, now_b;
    __builtin_memcpy(&now_a, e, 16);
    __builtin_memcpy(&now_b, e + 16, 16);
    const Bytes16 now_c = load8(e + 32);
    ramp_a = engine_src::add_saturated(ramp_a, descent_a);
    ramp_b = engine_src::add_saturated(ramp_b, descent_b);
    ramp_c = engine_src::add_saturated(ramp_c, descent_c);
    const Bytes16 new_a = ramp_a < now_a ? ramp_a : now_a;
    const Bytes16 new_b = ramp_b < now_b ? ramp_b : now_b;
    const Bytes16 new_c = ramp_c < now_c ? ramp_c : now_c;
    __builtin_memcpy(e, &new_a, 16);
    __builtin_memcpy(e + 16, &new_b, 16);
    __builtin_memcpy(e + 32, &new_c, 8);
    const auto same = (new_a == now_a) & (new_b == now_b) & (new_c == now_c);
    std::uint64_t halves[2];
    __builtin_memcpy(halves, &same, 16);
    if ((halves[0] & halves[1]) == ~std::uint64_t{0}) break;
  }
}

// The walk of grade_head on a scalar core, one parameter at a time.
void EngineCore::walk_back_scalar(Tick h, const std::uint8_t* level) {
  std::array<std::uint16_t, kParamCount> ramp;
  for (std::size_t p = 0; p < kParamCount; ++p) ramp[p] = level[p];
  for (Tick t = h - 1; t >= 0 && t >= h - lookahead_; --t) {
    LookaheadEntry& e = lookahead_at(t);
    std::uint8_t lowered = 0;
    for (std::size_t p = 0; p < kParamCount; ++p) {
      const std::uint16_t r = static_cast<std::uint16_t>(ramp[p] + descent_q8_[p]);
      ramp[p] = r > 255 ? std::uint16_t{255} : r;
      const std::uint8_t now = e.ceiling[p];
      lowered |= static_cast<std::uint8_t>(ramp[p] < now);
      e.ceiling[p] = ramp[p] < now ? static_cast<std::uint8_t>(ramp[p]) : now;
    }
    if (lowered == 0) break;
  }
}

}  // namespace mien
