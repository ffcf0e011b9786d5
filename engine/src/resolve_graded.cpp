// The graded conflict resolution (docs/engine.md "Across channels", the
// default rule) at the emitted tick: the shared ceiling (the lowest in
// view, its recovery) and the caps on each channel's row. What the head
// sets into the lookahead ring: graded_head.cpp.
#include <type_traits>

#include "graded_kernels.hpp"

namespace mien {
namespace {

using engine_src::all_lanes;
using engine_src::ByteRow;
using engine_src::Bytes16;
using engine_src::Bytes8;
using engine_src::ceiling_q14;
using engine_src::keep_lanes;
using engine_src::Lanes16;
using engine_src::load_lanes;
using engine_src::load_row;
using engine_src::lower;
using engine_src::lower_by_ring;
using engine_src::lowest_bit;
using engine_src::splat;
using engine_src::store_lanes;
using engine_src::store_row;

constexpr q14 kFlickerStep = kOne / 10;

// The parameters of 16..31 outside the default conflicts (16, 17, 22..27):
// where none conflicts, advance_graded_ceiling takes 16..31's conflicting
// ones as one vector (18..21, 28..31).
constexpr std::uint64_t kPairGap = 0x0FC30000;

// 8 lanes of the recovery (advance_graded_ceiling): the ring's ceiling, the
// lowest in view, the shared ceiling, the recovery step, the dip's top and
// bottom (Q14), the flicker window's ticks left and the lips' reach (0/−1).
struct RecoveryLanes {
  Lanes16 ring, seen, now, step, top, bottom, settle, reach;
};

// 4 lanes from lo and 4 from hi, as one vector.
inline Lanes16 load_halves(const q14_storage* lo, const q14_storage* hi) {
  Lanes16 v;
  __builtin_memcpy(&v, lo, 8);
  __builtin_memcpy(reinterpret_cast<char*>(&v) + 8, hi, 8);
  return v;
}
inline void store_halves(q14_storage* lo, q14_storage* hi, Lanes16 v) {
  __builtin_memcpy(lo, &v, 8);
  __builtin_memcpy(hi, reinterpret_cast<const char*>(&v) + 8, 8);
}

// The shared ceiling's step at 8 lanes (advance_graded_ceiling's comment):
// r.now becomes the next ceiling, with its dip and window.
[[gnu::always_inline]] inline void recover_lanes(RecoveryLanes& r, Lanes16 window, Lanes16& rested, Lanes16& near) {
  const Lanes16 one = splat(kOne);
  const Lanes16 flicker = splat(kFlickerStep);
  const Lanes16 peak_step = splat(kOne / 64);
  const Lanes16 now = r.now, ring = r.ring;
  const Lanes16 sum = engine_src::add_saturated(now, r.step);  // now, step in [0, 1]: 2 saturates to 2^15 − 1
  const Lanes16 back = sum < one ? sum : one;
  const Lanes16 cap = r.seen > now ? r.seen : now;
  const Lanes16 up = back > cap ? cap : back;
  Lanes16 next = ring < up ? ring : up;
  Lanes16 top = r.top, bottom = r.bottom, settle = r.settle;
  const Lanes16 settling = settle > 0;
  const Lanes16 fell = next < now;
  const Lanes16 rose = next > now;
  // A fall: the bottom follows it; 0.1 or more below the peak opens the window.
  bottom = fell ? next : bottom;
  settle = (fell & (top - next >= flicker)) ? window : settle;
  // A rise: within the window not 0.1 past the bottom; free of a dip, a
  // new peak (a rise of a few Q8 steps, not the ring's rounding).
  const Lanes16 limit = bottom + splat(kFlickerStep - 1);
  // (limit > 0: where the lane is not rising in a window the bound is 2^15 − 1)
  next = engine_src::min_lanes(next, limit | (splat(0x7FFF) & ~(rose & settling)));
  const Lanes16 peak = rose & ~settling & (next - bottom > peak_step);
  top = (peak | (rose & (next > top))) ? next : top;
  bottom = peak ? next : bottom;
  settle = settle + (settling & ~(next < now));  // −1 a tick (where it did not fall: settle was settle there)
  rested &= (next == one) & (settle == 0);
  // Following the ring without a rise, and with no window closing while
  // it holds (late_speech.cpp: the speech's ramp may then join in late).
  near |= ~((next == ring) & (next <= now) & ((next < now) | (settle == 0))) & r.reach;
  r.now = next;
  r.top = top;
  r.bottom = bottom;
  r.settle = settle;
}
}  // namespace

// The recovery of advance_graded_ceiling on a scalar core, one parameter at
// a time (the same values as the lanes).
void EngineCore::recover_scalar(const LookaheadEntry& at_k, const std::uint8_t* in_view) {
  bool rest = true;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const q14 ring = at_k.ceiling[p] == 255 ? kOne : static_cast<q14>(at_k.ceiling[p]) << 6;
    const q14 view = in_view[p] == 255 ? kOne : static_cast<q14>(in_view[p]) << 6;
    const q14 now = graded_ceiling_[p];
    const q14 back = now + recovery_step_[p];
    const q14 cap = view > now ? view : now;
    const q14 up = back > cap ? cap : back;
    q14 next = ring < up ? ring : up;
    if (next < now) {
      dip_bottom_[p] = static_cast<q14_storage>(next);
      if (dip_top_[p] - next >= kFlickerStep) settle_[p] = settle_ticks_;
    } else if (next > now) {
      if (settle_[p] > 0 && next >= dip_bottom_[p] + kFlickerStep) next = dip_bottom_[p] + kFlickerStep - 1;
      if (settle_[p] == 0 && next - dip_bottom_[p] > kOne / 64) dip_top_[p] = dip_bottom_[p] = static_cast<q14_storage>(next);
      else if (next > dip_top_[p]) dip_top_[p] = static_cast<q14_storage>(next);
    }
    if (next >= now && settle_[p] > 0) --settle_[p];
    graded_ceiling_[p] = static_cast<q14_storage>(next);
    rest = rest && next == kOne && settle_[p] == 0;
  }
  graded_rest_ = rest;
}

// Graded at k: the lowest ceiling over the ring's ticks (k, head_) into out.
// It is the lowest level set at those ticks (each ceiling there is a level
// of a tick at or after it up to the head plus a descent >= 0, and at most
// its own tick's level), so whole blocks of head ticks may stand in for
// their ticks: the ring's ceilings up to the end of k + 1's block, then a
// row a block (the last one holds the levels up to the head). Where there
// are no block rows, or the view spans more blocks than they hold, the
// ring's ceilings.
void EngineCore::lowest_in_view(Tick k, std::uint8_t* out) const {
  ByteRow view{~Bytes16{}, ~Bytes16{}, ~Bytes8{}};
  const Tick from = k + 1;
  const Tick first_block = from / static_cast<Tick>(kViewBlockTicks);
  const Tick last_block = (head_ - 1) / static_cast<Tick>(kViewBlockTicks);
  if (!detail::kSimdLanes || from >= head_ || last_block - first_block >= static_cast<Tick>(kViewBlocks) ||
      first_block == last_block) {
    store_row(out, lower_by_ring(view, lookahead_ring_, lookahead_mask_, from, head_));
    return;
  }
  if constexpr (detail::kSimdLanes) {
    const Tick next = (first_block + 1) * static_cast<Tick>(kViewBlockTicks);
    view = lower_by_ring(view, lookahead_ring_, lookahead_mask_, from, next);
    for (Tick b = first_block + 1; b <= last_block; ++b)
      view = lower(view, view_blocks_[static_cast<std::size_t>(b) % kViewBlocks].data());
  }
  store_row(out, view);
}

// Graded, at the emitted tick whose view (from − 1, head) begins a run of L
// ticks (the lookahead; runs begin at multiples of L): each of the run's
// rows (all at the head or behind it) the lowest ceiling from it to the
// run's end, as the ring holds them now, if build (else none known).
void EngineCore::start_view_run(Tick from, bool build) {
  if constexpr (detail::kSimdLanes) {
    HeadRowRing& r = head_rows_[0];
    r.next_suffix = from + lookahead_;
    r.suffix_from = build ? from : kNone;
    if (!build) return;
    ByteRow low{~Bytes16{}, ~Bytes16{}, ~Bytes8{}};
    const std::size_t rows_mask = r.capacity - 1;
    for (Tick t = from + lookahead_ - 1; t >= from; --t) {
      const auto i = static_cast<std::size_t>(t);  // t > 0
      low = lower(low, lookahead_ring_[i & lookahead_mask_].ceiling.data());
      store_row(r.rows[i & rows_mask].view_suffix.data(), low);
    }
  }
}

// Graded at k: lowest_in_view's row from the runs (van Herk / Gil-Werman):
// the view (k, head) spans the end of one run from k + 1, whose rows hold
// their lowest ceilings to its end, and the start of the next up to the
// head, whose lowest level is the prefix. Each such ceiling is at least the
// lowest level set in the view (a level of its tick or a later one, plus a
// descent >= 0) and at most its own tick's level, so the two rows give the
// lowest level in view, as lowest_in_view does. False where a run is not
// known (a lookahead longer than the head rows, the first run, at rest when
// a run began, or levels lowered behind the head since).
bool EngineCore::view_by_runs(Tick k, std::uint8_t* out) const {
  if constexpr (detail::kSimdLanes) {
    // (suffix_from is kNone where the head rows are off; from < head: L > 0 there)
    const HeadRowRing& r = head_rows_[0];
    const Tick from = k + 1;
    if (r.suffix_from == kNone) return false;  // (before the difference: from − kNone overflows)
    const Tick into = from - r.suffix_from;     // from's place in the run, >= 0
    if (into >= lookahead_) return false;
    const std::uint8_t* suffix = r.rows[static_cast<std::size_t>(from) & (r.capacity - 1)].view_suffix.data();
    if (into == 0) {
      store_row(out, load_row(suffix));
      return true;
    }
    if (r.prefix_from != r.suffix_from + lookahead_) return false;  // the head's run
    store_row(out, lower(load_row(suffix), r.prefix.data()));
    return true;
  }
  return false;
}

// Graded at k: the shared ceiling. It is the ring's where that is lower;
// else it comes back by the recovery step a tick, but not past the lowest
// ceiling in view (k, head], so that it never rises only to fall again for
// a block it can already see, and, within the flicker window after a fall
// of 0.1 or more, not 0.1 past the bottom of that fall: no ceiling rises and
// falls (or falls and rises) by 0.1 within 0.25 s. Per parameter, in 8 int16
// lanes (Q14; the ceilings <= 1 and 0.1 past a bottom fit).
void EngineCore::advance_graded_ceiling(Tick k, const LookaheadEntry& at_k) {
  // At rest (every ceiling 1, no window open) with nothing lowered in
  // [k, head): every value would stay as it is.
  const bool rest = graded_rest_ && graded_low_until_ < k;
  if constexpr (detail::kSimdLanes)
    if (head_rows_[0].on && k + 1 == head_rows_[0].next_suffix) start_view_run(k + 1, !rest);
  if (rest) return;
  alignas(16) std::array<std::uint8_t, kParamCount> in_view;
  if (!view_by_runs(k, in_view.data())) lowest_in_view(k, in_view.data());
  if constexpr (!detail::kSimdLanes) {
    recover_scalar(at_k, in_view.data());
    return;
  }
  alignas(8) std::uint8_t pair_bytes[8];
  // Two halves of 4 lanes (p.., q..) where the vector is not 8 parameters in
  // a row: the conflicting parameters of 16..31 (18..21, 28..31 with the
  // default conflicts; the others' ceilings stay 1 with no window open).
  const auto load = [&](auto split, std::size_t p, std::size_t q) {
    const auto q14s = [&](const q14_storage* a) { return split ? load_halves(a + p, a + q) : load_lanes(a + p); };
    const auto bytes = [&](const std::uint8_t* a) {
      if (!split) return a + p;
      __builtin_memcpy(pair_bytes, a + p, 4);
      __builtin_memcpy(pair_bytes + 4, a + q, 4);
      return static_cast<const std::uint8_t*>(pair_bytes);
    };
    RecoveryLanes r;
    r.ring = ceiling_q14(bytes(at_k.ceiling.data()));
    r.seen = ceiling_q14(bytes(in_view.data()));
    r.settle = engine_src::widen_bytes8(bytes(settle_.data()));
    r.now = q14s(graded_ceiling_.data());
    r.step = q14s(recovery_step_.data());
    r.top = q14s(dip_top_.data());
    r.bottom = q14s(dip_bottom_.data());
    r.reach = q14s(behind_[0].reach_lanes.data());
    return r;
  };
  const auto store = [&](auto split, std::size_t p, std::size_t q, const RecoveryLanes& r) {
    const auto q14s = [&](q14_storage* a, Lanes16 v) { split ? store_halves(a + p, a + q, v) : store_lanes(a + p, v); };
    q14s(graded_ceiling_.data(), r.now);
    q14s(dip_top_.data(), r.top);
    q14s(dip_bottom_.data(), r.bottom);
    const Bytes8 settle8 = __builtin_convertvector(r.settle, Bytes8);
    if (split) {
      __builtin_memcpy(settle_.data() + p, &settle8, 4);
      __builtin_memcpy(settle_.data() + q, reinterpret_cast<const std::uint8_t*>(&settle8) + 4, 4);
    } else {
      __builtin_memcpy(settle_.data() + p, &settle8, 8);
    }
  };
  const Lanes16 window = splat(settle_ticks_);
  Lanes16 rested = ~Lanes16{};  // lanes of a ceiling at 1 with no window open
  Lanes16 near{};               // lanes among the lips' reach not following the ring at rest (behind_admissible)
  const auto run = [&](auto split, std::size_t p, std::size_t q) {
    RecoveryLanes r = load(split, p, q);
    recover_lanes(r, window, rested, near);
    store(split, p, q, r);
  };
  run(std::false_type{}, 0, 4);
  run(std::false_type{}, 8, 12);
  if ((conflicting_mask_ & kPairGap) == 0) {
    run(std::true_type{}, 18, 28);
  } else {
    run(std::false_type{}, 16, 20);
    run(std::false_type{}, 24, 28);
  }
  // The last block (5 signed parameters, 3 muscles) is mostly steady: where the ring is the
  // ceiling, the view no lower and no window open, nothing moves (next = now) or is near.
  RecoveryLanes last = load(std::false_type{}, 32, 36);
  if (all_lanes((last.ring == last.now) & (last.seen >= last.now) & (last.settle == 0))) {
    rested &= last.now == splat(kOne);
  } else {
    recover_lanes(last, window, rested, near);
    store(std::false_type{}, 32, 36, last);
  }
  std::uint64_t halves[2];
  __builtin_memcpy(halves, &rested, sizeof halves);
  graded_rest_ = (halves[0] & halves[1]) == ~std::uint64_t{0};
  __builtin_memcpy(halves, &near, sizeof halves);
  if ((halves[0] | halves[1]) != 0) behind_[0].unrest_at = k;
}

// Graded at k: channel c's caps that begin where the shared ceiling is
// already below c's value. The ceiling is shared by every channel blocked on
// a parameter, so c's own or a lower channel's activation may have lowered
// it for the channels under c (a smile's ceiling under its own
// triangularis, the jaw's under speech's own pressor); capping c there at
// once was a jump (the soak: a zygomatic minor 1 -> 0.28, a masseter 0.30 ->
// 0 in one tick). There the cap falls from 1 at the descent a tick from the
// tick it began (kept in last_block_, free until c's first block there is
// emitted) and is the ceiling once that is higher: the block that began it
// is a lookahead (>= Dmin−) away, so the fall is at or under the ring's ramp
// to that block's level. Returns the parameters capped here.
std::uint64_t EngineCore::begin_caps(std::size_t c, Tick k, std::uint64_t capped, q14_storage* v) {
  const std::uint64_t fresh = capped & ~capped_prev_[c];
  capped_prev_[c] = capped;
  for (std::uint64_t m = fresh; m != 0; m &= m - 1) {
    const std::size_t p = lowest_bit(m);
    if (graded_ceiling_[p] >= v[p]) continue;
    starting_[c] |= std::uint64_t{1} << p;
    last_block_[c][p] = k;
  }
  starting_[c] &= capped & ~recent_[c];
  for (std::uint64_t m = starting_[c]; m != 0; m &= m - 1) {
    const std::size_t p = lowest_bit(m);
    const std::int32_t fall = (k - last_block_[c][p] + 1) * (static_cast<std::int32_t>(descent_q8_[p]) << 6);
    const q14 cap = fall >= kOne ? 0 : kOne - fall;
    if (cap <= graded_ceiling_[p]) {  // the ceiling's from here
      starting_[c] &= ~(std::uint64_t{1} << p);
      continue;
    }
    v[p] = v[p] < cap ? v[p] : static_cast<q14_storage>(cap);
  }
  return starting_[c];
}

// Graded at k: channel c is capped by the shared ceiling where c itself is
// blocked at k, has a block between k and the head, or had one within a
// recovery's length.
MIEN_GRADED_FLATTEN void EngineCore::resolve_graded(Tick k, const LookaheadEntry& at_k, ChannelValues& vals, std::uint32_t live) {
  advance_graded_ceiling(k, at_k);
  const LookaheadEntry& at_h = lookahead_at(head_ - 1);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const std::uint64_t blocked = at_k.blocked[c].get();
    const std::uint64_t released = blocked_prev_[c] & ~blocked;
    for (std::uint64_t m = released; m != 0; m &= m - 1) last_block_[c][lowest_bit(m)] = k - 1;
    recent_[c] |= released;
    blocked_prev_[c] = blocked;
    // A recovery's length after its block, the cap ends once the ceiling
    // is back above the channel's value (a flicker window can hold the
    // ceiling back longer: ending the cap below it was a jump, the soak's
    // masseter 0.17 -> 1 in one tick).
    const bool is_live = ((live >> c) & 1u) != 0;
    for (std::uint64_t m = recent_[c] & ~blocked; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      if (k - last_block_[c][p] > recovery_ticks_[p] && (!is_live || graded_ceiling_[p] >= vals[c][p]))
        recent_[c] &= ~(std::uint64_t{1} << p);
    }
    for (std::uint64_t m = ahead_[c]; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      if (next_block_[c][p] < k) ahead_[c] &= ~(std::uint64_t{1} << p);
    }
    std::uint64_t capped = blocked | at_h.blocked[c].get() | ahead_[c] | recent_[c];
    // At rest every ceiling is 1: no muscle is above it.
    if (!is_live || capped == 0 || graded_rest_) {
      capped_prev_[c] = capped;
      starting_[c] &= capped;  // a start kept while c is not live goes on from its tick
      continue;
    }
    q14_storage* v = vals[c].data();
    if (((capped & ~capped_prev_[c]) | starting_[c]) != 0) capped &= ~begin_caps(c, k, capped, v);
    else capped_prev_[c] = capped;  // no cap begins, none is under way
    if constexpr (!detail::kSimdLanes) {
      for (std::uint64_t m = capped; m != 0; m &= m - 1) {
        const std::size_t p = lowest_bit(m);  // conflicting parameters are muscles (>= 0)
        v[p] = v[p] < graded_ceiling_[p] ? v[p] : graded_ceiling_[p];
      }
      continue;
    }
    MIEN_LANES_UNROLL
    for (std::size_t b = 0; b < kParamCount / 8; ++b) {
      // Conflicting parameters are muscles (>= 0); elsewhere the cap is 2^15 − 1
      // (the ceiling, in [0, 1], OR 2^15 − 1 is 2^15 − 1).
      const Lanes16 cap = load_lanes(graded_ceiling_.data() + 8 * b) | (splat(0x7FFF) & keep_lanes(capped, b));
      const Lanes16 row = load_lanes(v + 8 * b);
      store_lanes(v + 8 * b, row < cap ? row : cap);
    }
  }
}

}  // namespace mien
