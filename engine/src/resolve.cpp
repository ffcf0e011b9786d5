// The conflict resolution (paper §6 and the graded rule, docs/engine.md
// "Across channels"): the head's block masks and levels into the lookahead
// ring, and the resolver on each channel's row at the emitted tick.
#include "piece.hpp"

namespace mien {
namespace {

using engine_src::evaluate_piece;
using engine_src::lowest_bit;
using engine_src::magnitude;
using engine_src::narrow;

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
constexpr ByteKeepMasks kByteKeepMasks{};

// v[p] = 0 for every p in the set (40 parameters: 5 bytes).
inline void clear_params(q14_storage* __restrict v, std::uint64_t set) {
  for (std::size_t byte = 0; byte < kParamCount / 8; ++byte) {
    const auto& keep = kByteKeepMasks.lanes[(set >> (8 * byte)) & 0xFFu];
    for (std::size_t i = 0; i < 8; ++i) v[8 * byte + i] = static_cast<q14_storage>(v[8 * byte + i] & keep[i]);
  }
}

constexpr q14 kFlickerStep = kOne / 10;
// Graded: the level a strong (not full) need holds a conflicting muscle at, Q8 (0.55).
constexpr q14 kStrongLevelQ8 = 140;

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
inline Bytes8 load_bytes8(const std::uint8_t* p) {
  Bytes8 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
// A ring ceiling (Q8, 255 = none) as Q14 in 8 lanes: 255 is 1, else c << 6.
inline Lanes16 ceiling_q14(const std::uint8_t* p) {
  const Lanes16 c = __builtin_convertvector(load_bytes8(p), Lanes16);
  return c == splat(255) ? splat(kOne) : c << 6;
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

}  // namespace

// Per-parameter rates (reciprocals, graded descent and recovery) from
// config_, and every resolver state reset.
void EngineCore::configure_resolution() {
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const Tick on = config_.dmin_onset[p];
    const Tick off = config_.dmin_offset[p];
    recip_dmin_onset_[p] = reciprocal_q31(on);
    recip_dmin_offset_[p] = reciprocal_q31(off);
    // Graded: the ceiling falls by at most 1/Dmin− a tick (Q8, rounded up so
    // that a full descent fits in Dmin−, so in the lookahead) and recovers by
    // 1/(release/4 · Dmin+) a tick (Q14, rounded up).
    descent_q8_[p] = static_cast<std::uint8_t>(off == 0 ? 255 : (255 + off - 1) / off);
    const std::int64_t release = (static_cast<std::int64_t>(on) * config_.graded_release + 3) / 4;
    recovery_step_[p] = static_cast<q14_storage>(release <= 1 ? kOne : (kOne + release - 1) / release);
    recovery_ticks_[p] = static_cast<Tick>((kOne + recovery_step_[p] - 1) / recovery_step_[p]);
  }
  // a/full for the levels without a division: 2^30/full rounded up (full in
  // (0, 1], Q14), so that a level is never above the exact one.
  const auto full = static_cast<std::uint64_t>(config_.full_activation);
  full_recip_ = static_cast<std::uint32_t>(((std::uint64_t{1} << 30) + full - 1) / full);
  memo_active_.fill(0);
  memo_conflicts_.fill(0);
  // The flicker window: 0.25 s (a rise and a fall of 0.1 within it is a flicker).
  settle_ticks_ = static_cast<std::uint8_t>(config_.tick_hz / 4 > 255 ? 255 : config_.tick_hz / 4);
  for (auto& row : last_block_) row.fill(kNone);
  for (auto& row : next_block_) row.fill(kNone);
  graded_ceiling_.fill(kOne);
  settle_.fill(0);
  dip_top_.fill(kOne);
  dip_bottom_.fill(kOne);
  head_prev_.fill(0);
  ahead_.fill(0);
  pending_.fill(0);
  recent_.fill(0);
  blocked_prev_.fill(0);
}

std::uint64_t EngineCore::head_activation(std::size_t c, Tick h) const {
  const MovementSlot* s = piece_at(c, h);
  if (s == nullptr || h >= s->end) return 0;
  const Tick x = h - s->start;
  if (x == 0 && !s->overlap) return 0;
  const bool curve = h > s->end - s->offset || (!s->overlap && x < s->onset);  // release or onset
  std::uint64_t active = curve ? 0 : s->sure_active;
  const std::uint64_t test = (curve ? conflicting_mask_ : s->ambiguous) & conflicting_mask_;
  if (test != 0) {
    std::array<q14_storage, kParamCount> v;
    if (conflicting_below_32_) evaluate_piece<32>(*s, h, v.data());
    else evaluate_piece(*s, h, v.data());
    for (std::uint64_t m = test; m != 0; m &= m - 1) {
      const std::size_t q = lowest_bit(m);
      if (magnitude(v[q]) > config_.threshold) active |= std::uint64_t{1} << q;
    }
  }
  return active & conflicting_mask_;
}

void EngineCore::find_next_block(std::size_t c, std::size_t p, Tick after) {
  for (Tick j = after + 1; j < head_; ++j) {
    if (lookahead_at(j).blocked[c].has(p)) {
      next_block_[c][p] = j;
      return;
    }
  }
  next_block_[c][p] = kNone;
  pending_[c] &= ~(std::uint64_t{1} << p);
}

// Head tick h: which parameters are blocked in which channel, into the
// lookahead ring. Only activations matter here, mostly known without a curve
// (head_activation); the lowest channel blocks nobody and is not looked at.
// Graded also needs the activated values: each higher channel's row at h is
// evaluated once (graded_activation), and its conflicts' levels set
// (grade_head).
void EngineCore::mark_head(Tick h) {
  LookaheadEntry& entry = lookahead_at(h);
  const std::uint64_t lips_active = lips_activation(h, entry);
  const bool graded = config_.resolution == Resolution::graded;
  std::uint64_t blocked_below = 0;  // conflicts of everything activated in higher channels
  std::array<std::uint64_t, kChannelCount> active_in{};  // for the observer
  alignas(16) std::array<q14_storage, kParamCount> strongest{};  // graded: per parameter, the largest activation
  std::uint64_t any = 0;
  for (std::size_t r = 0; r < kChannelCount; ++r) {
    const std::size_t c = index(config_.priority[r]);
    entry.blocked[c].set(blocked_below);
    if (r == kChannelCount - 1) break;
    // The speech channel is the max of its movements and the blend: active
    // where either is (both are >= 0 on the lip parameters).
    std::uint64_t active = 0;
    if (graded) {
      active = graded_activation(c, h, entry, lips_active, strongest.data());
    } else {
      active = head_activation(c, h);
      if (c == index(Channel::speech)) active |= lips_active & conflicting_mask_;
    }
    active_in[c] = active;
    any |= active;
    // The union of the conflicts of a set, kept per rank: from one tick to
    // the next a channel's activated set mostly stays the same.
    if (active != memo_active_[r]) {
      std::uint64_t u = 0;
      for (std::uint64_t m = active; m != 0; m &= m - 1) u |= conflicts_[lowest_bit(m)];
      memo_active_[r] = active;
      memo_conflicts_[r] = u;
    }
    blocked_below |= memo_conflicts_[r];
  }
  if (graded) {
    grade_head(h, strongest.data(), any, entry);
    if (observer_ != nullptr) observer_->on_head(h, active_in, entry);
    for (std::size_t c = 0; c < kChannelCount; ++c) {  // block runs of c ending at h − 1
      const std::uint64_t now = entry.blocked[c].get();
      const std::uint64_t ended = head_prev_[c] & ~now;
      for (std::uint64_t m = ended; m != 0; m &= m - 1) next_block_[c][lowest_bit(m)] = h - 1;
      ahead_[c] |= ended;
      head_prev_[c] = now;
    }
    return;
  }
  if (observer_ != nullptr) observer_->on_head(h, active_in, entry);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const std::uint64_t fresh = entry.blocked[c].get() & ~pending_[c];  // no earlier block still ahead
    for (std::uint64_t m = fresh; m != 0; m &= m - 1) next_block_[c][lowest_bit(m)] = h;
    pending_[c] |= fresh;
  }
}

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
  if (s != nullptr && h < s->end && (h > s->start || s->overlap)) {
    const bool release = h > s->end - s->offset;
    const bool onset = !s->overlap && h - s->start < s->onset;
    if (!release && !onset && !s->overlap) {  // the apex: every sure_active bit, nothing ambiguous
      row = s->target.data();
      active = s->sure_active;
    } else {
      if (conflicting_below_32_) {
        evaluate_piece<32>(*s, h, scratch.data());
        for (std::size_t p = 32; p < kParamCount; ++p) scratch[p] = 0;
      } else {
        evaluate_piece(*s, h, scratch.data());
      }
      row = scratch.data();
      const bool curve = release || onset;
      active = curve ? 0 : s->sure_active;
      for (std::uint64_t m = (curve ? conflicting_mask_ : s->ambiguous) & conflicting_mask_; m != 0; m &= m - 1) {
        const std::size_t q = lowest_bit(m);
        if (magnitude(scratch[q]) > config_.threshold) active |= std::uint64_t{1} << q;
      }
    }
    active &= conflicting_mask_;
  }
  if (c == index(Channel::speech)) {
    active |= lips_active & conflicting_mask_;
    if (entry.speaking) {  // movements and blend by max
      if (row == nullptr) scratch.fill(0);
      else if (row != scratch.data()) __builtin_memcpy(scratch.data(), row, sizeof scratch);
      LipChannel::apply(entry.lips, scratch.data());
      row = scratch.data();
    }
  }
  if (row == nullptr || active == 0) return active;
  // Only the activated parameters count (the blend's tails do not block);
  // conflicting parameters are muscles, >= 0.
  if constexpr (!detail::kSimdLanes) {  // a scalar core: the set bits only (lane code costs flash there)
    for (std::uint64_t m = active; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      strongest[p] = row[p] > strongest[p] ? row[p] : strongest[p];
    }
    return active;
  }
  for (std::size_t b = 0; b < kParamCount / 8; ++b) {
    const Lanes16 a = load_lanes(row + 8 * b) & ~keep_lanes(active, b);
    const Lanes16 top = load_lanes(strongest + 8 * b);
    store_lanes(strongest + 8 * b, a > top ? a : top);
  }
  return active;
}

// The lip blend at h into entry, and the lip parameters it activates. The
// blend activates a lip parameter (and blocks what conflicts with it in
// lower channels) only where the sounds that use it drive the blend, not in
// the tails of their dominance: an emotion's lower face yields around those
// sounds and shows the rest of the time (docs/engine.md).
std::uint64_t EngineCore::lips_activation(Tick h, LookaheadEntry& entry) const {
  std::uint8_t needed = 0;
  entry.speaking = lips_.evaluate(h, entry.lips, &needed);
  std::uint64_t lips_active = 0;
  for (std::uint32_t m = needed; m != 0; m &= m - 1) {
    const std::size_t g = lowest_bit(m);
    if (magnitude(entry.lips[g]) > config_.threshold) lips_active |= kLipParamMask[g];
  }
  return lips_active;
}

// Ψ← starts where a block ends: T← = k − 1 for what was blocked at k − 1.
// Kept for every channel, live or not (a channel with nothing under way keeps
// its recent_ bits; they are cleared lazily once it is live again).
void EngineCore::track_block_ends(std::size_t c, Tick k, std::uint64_t blocked) {
  const std::uint64_t released = blocked_prev_[c] & ~blocked;
  for (std::uint64_t m = released; m != 0; m &= m - 1) last_block_[c][lowest_bit(m)] = k - 1;
  recent_[c] |= released;
  blocked_prev_[c] = blocked;
}

// The resolver (paper §6) on channel c's row v at k: aF = 0 where blocked,
// else min(F, Ψ←, Ψ→). Ψ is computed only where a block is near (recent_ /
// pending_ masks); everywhere else aF = F.
void EngineCore::resolve_channel(std::size_t c, Tick k, std::uint64_t blocked, q14_storage* v) {
  if (blocked != 0) clear_params(v, blocked);
  for (std::uint64_t m = (recent_[c] | pending_[c]) & ~blocked; m != 0; m &= m - 1) {
    const std::size_t p = lowest_bit(m);
    const std::uint64_t b = std::uint64_t{1} << p;
    q14 psi = kOne;
    if ((recent_[c] & b) != 0) {
      const Tick since = k - last_block_[c][p];
      if (since < config_.dmin_onset[p]) psi = phi_onset(ratio_q16(since, recip_dmin_onset_[p]));  // Ψ←
      else recent_[c] &= ~b;
    }
    if ((pending_[c] & b) != 0) {
      // next_block_ goes stale while p stays blocked; look again once it is free.
      if (next_block_[c][p] <= k) find_next_block(c, p, k);  // may find none: kNone, not pending
      if ((pending_[c] & b) != 0) {
        const Tick ahead = next_block_[c][p] - k;
        if (ahead < config_.dmin_offset[p]) {
          const q14 psi_ahead = phi_onset(ratio_q16(ahead, recip_dmin_offset_[p]));  // Ψ→ = φ−(Dmin− − d, Dmin−)
          if (psi_ahead < psi) psi = psi_ahead;
        }
      }
    }
    if (magnitude(v[p]) > psi) v[p] = narrow(v[p] < 0 ? -psi : psi);
  }
}

// Graded: the level of every parameter a higher channel blocks at h, from
// the strongest conflicting activation above it (strongest, over the set
// any), into entry.ceiling; then the ceiling it sets on the earlier ticks
// still in the ring, level + descent × distance, walking back only while it
// lowers one: every ceiling in the ring rises by at most the descent a tick
// toward the past (each is such a ramp), so the first tick it lowers nowhere
// ends the walk.
void EngineCore::grade_head(Tick h, const q14_storage* strongest, std::uint64_t any, LookaheadEntry& entry) {
  alignas(16) std::array<std::uint8_t, kParamCount> level;
  level.fill(255);
  const q14 full = config_.full_activation;
  for (std::uint64_t m = any; m != 0; m &= m - 1) {
    const std::size_t q = lowest_bit(m);
    const q14 a = strongest[q];
    // The level, Q8: max(1 − (a/full)², min(0.55, 3.5 · (1 − a/full))). A
    // weak need lowers by its square (a funneler at 0.43, the "v" of Figure
    // 7, leaves a smile 0.81); a strong one holds at 0.55 (a rounded vowel or
    // bilabial at 0.8–0.84 leaves the smile above half: with the square alone
    // it kept half its apex only 49.7 % of a sentence); from 0.84 on it falls
    // linearly to 0 at full, where it blocks fully (a blink under surprise).
    // a/full = a · (2^30/full) / 2^16 (full_recip_, set by configure).
    const q14 r = a >= full ? kOne : static_cast<q14>((static_cast<std::uint64_t>(a) * full_recip_) >> 16);
    const q14 square = 255 - ((mul_q14(r, r) * 255 + (kOne / 2)) >> 14);
    const q14 fall = (7 * 255 * (kOne - r) + kOne) >> 15;  // 3.5 · (1 − r), Q8, rounded
    const q14 knee = fall < kStrongLevelQ8 ? fall : kStrongLevelQ8;
    const std::uint8_t l = static_cast<std::uint8_t>(square > knee ? square : knee);
    for (std::uint64_t n = conflicts_[q]; n != 0; n &= n - 1) {
      const std::size_t p = lowest_bit(n);
      level[p] = l < level[p] ? l : level[p];
    }
  }
  // The jaw always yields fully: its conflicts are articulation (lips that
  // close or touch the teeth need the jaw closed). Conflicts are symmetric:
  // the jaw is blocked by any activated parameter among its own conflicts.
  if ((conflicts_[index(Param::masseter)] & any) != 0) level[index(Param::masseter)] = 0;
  entry.ceiling = level;
  if (any == 0) return;
  if constexpr (!detail::kSimdLanes) {
    walk_back_scalar(h, level.data());
    return;
  }
  // The walk in byte lanes: ramp + descent saturating at 255, the entry's
  // ceiling lowered to it where higher.
  ByteRow ramp = load_row(level.data());
  const ByteRow descent = load_row(descent_q8_.data());
  for (Tick t = h - 1; t >= 0 && t >= h - lookahead_; --t) {
    std::uint8_t* e = lookahead_at(t).ceiling.data();
    const ByteRow now = load_row(e);
    Bytes16 sum = ramp.a + descent.a;
    ramp.a = sum < ramp.a ? ~Bytes16{} : sum;
    sum = ramp.b + descent.b;
    ramp.b = sum < ramp.b ? ~Bytes16{} : sum;
    const Bytes8 sum8 = ramp.c + descent.c;
    ramp.c = sum8 < ramp.c ? ~Bytes8{} : sum8;
    const auto lower_a = ramp.a < now.a;
    const auto lower_b = ramp.b < now.b;
    const Mask8 lower_c = ramp.c < now.c;
    store_row(e, ByteRow{lower_a ? ramp.a : now.a, lower_b ? ramp.b : now.b, lower_c ? ramp.c : now.c});
    std::uint64_t lowered[2];
    std::uint64_t lowered_c;
    const auto lower_ab = lower_a | lower_b;
    __builtin_memcpy(lowered, &lower_ab, 16);
    __builtin_memcpy(&lowered_c, &lower_c, 8);
    if ((lowered[0] | lowered[1] | lowered_c) == 0) break;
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

// The recovery of advance_graded_ceiling on a scalar core, one parameter at
// a time (the same values as the lanes).
void EngineCore::recover_scalar(const LookaheadEntry& at_k, const std::uint8_t* in_view) {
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
  }
}

// Graded at k: the shared ceiling. It is the ring's where that is lower;
// else it comes back by the recovery step a tick, but not past the lowest
// ceiling in view (k, head], so that it never rises only to fall again for
// a block it can already see, and, within the flicker window after a fall
// of 0.1 or more, not 0.1 past the bottom of that fall: no ceiling rises and
// falls (or falls and rises) by 0.1 within 0.25 s. Per parameter, in 8 int16
// lanes (Q14; the ceilings <= 1 and 0.1 past a bottom fit).
void EngineCore::advance_graded_ceiling(Tick k, const LookaheadEntry& at_k) {
  ByteRow view{~Bytes16{}, ~Bytes16{}, ~Bytes8{}};
  for (Tick t = k + 1; t < head_; ++t) {
    const ByteRow c = load_row(lookahead_at(t).ceiling.data());
    view.a = c.a < view.a ? c.a : view.a;
    view.b = c.b < view.b ? c.b : view.b;
    view.c = c.c < view.c ? c.c : view.c;
  }
  alignas(16) std::array<std::uint8_t, kParamCount> in_view;
  store_row(in_view.data(), view);
  if constexpr (!detail::kSimdLanes) {
    recover_scalar(at_k, in_view.data());
    return;
  }
  const Lanes16 one = splat(kOne);
  const Lanes16 flicker = splat(kFlickerStep);
  const Lanes16 peak_step = splat(kOne / 64);
  const Lanes16 window = splat(settle_ticks_);
  for (std::size_t b = 0; b < kParamCount / 8; ++b) {
    const std::size_t p = 8 * b;
    const Lanes16 ring = ceiling_q14(at_k.ceiling.data() + p);
    const Lanes16 seen = ceiling_q14(in_view.data() + p);
    const Lanes16 now = load_lanes(graded_ceiling_.data() + p);
    const Lanes16 step = load_lanes(recovery_step_.data() + p);
    const Lanes16 room = one - now;  // back = min(now + step, 1): no lane overflows
    const Lanes16 back = now + (step < room ? step : room);
    const Lanes16 cap = seen > now ? seen : now;
    const Lanes16 up = back > cap ? cap : back;
    Lanes16 next = ring < up ? ring : up;
    Lanes16 top = load_lanes(dip_top_.data() + p);
    Lanes16 bottom = load_lanes(dip_bottom_.data() + p);
    Lanes16 settle = __builtin_convertvector(load_bytes8(settle_.data() + p), Lanes16);
    const Lanes16 settling = settle > 0;
    const Lanes16 fell = next < now;
    const Lanes16 rose = next > now;
    // A fall: the bottom follows it; 0.1 or more below the peak opens the window.
    bottom = fell ? next : bottom;
    settle = (fell & (top - next >= flicker)) ? window : settle;
    // A rise: within the window not 0.1 past the bottom; free of a dip, a
    // new peak (a rise of a few Q8 steps, not the ring's rounding).
    const Lanes16 limit = bottom + splat(kFlickerStep - 1);
    next = (rose & settling & (next > limit)) ? limit : next;
    const Lanes16 peak = rose & ~settling & (next - bottom > peak_step);
    top = (peak | (rose & (next > top))) ? next : top;
    bottom = peak ? next : bottom;
    settle = settle + ((next >= now) & (settle > 0));  // −1 a tick
    store_lanes(graded_ceiling_.data() + p, next);
    store_lanes(dip_top_.data() + p, top);
    store_lanes(dip_bottom_.data() + p, bottom);
    const Bytes8 settle8 = __builtin_convertvector(settle, Bytes8);
    __builtin_memcpy(settle_.data() + p, &settle8, 8);
  }
}

// Graded at k: channel c is capped by the shared ceiling where c itself is
// blocked at k, has a block between k and the head, or had one within a
// recovery's length.
void EngineCore::resolve_graded(Tick k, const LookaheadEntry& at_k, ChannelValues& vals, std::uint32_t live) {
  advance_graded_ceiling(k, at_k);
  const LookaheadEntry& at_h = lookahead_at(head_ - 1);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const std::uint64_t blocked = at_k.blocked[c].get();
    const std::uint64_t released = blocked_prev_[c] & ~blocked;
    for (std::uint64_t m = released; m != 0; m &= m - 1) last_block_[c][lowest_bit(m)] = k - 1;
    recent_[c] |= released;
    blocked_prev_[c] = blocked;
    for (std::uint64_t m = recent_[c] & ~blocked; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      if (k - last_block_[c][p] > recovery_ticks_[p]) recent_[c] &= ~(std::uint64_t{1} << p);
    }
    for (std::uint64_t m = ahead_[c]; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      if (next_block_[c][p] < k) ahead_[c] &= ~(std::uint64_t{1} << p);
    }
    const std::uint64_t capped = blocked | at_h.blocked[c].get() | ahead_[c] | recent_[c];
    if (((live >> c) & 1u) == 0 || capped == 0) continue;
    q14_storage* v = vals[c].data();
    if constexpr (!detail::kSimdLanes) {
      for (std::uint64_t m = capped; m != 0; m &= m - 1) {
        const std::size_t p = lowest_bit(m);  // conflicting parameters are muscles (>= 0)
        v[p] = v[p] < graded_ceiling_[p] ? v[p] : graded_ceiling_[p];
      }
      continue;
    }
    for (std::size_t b = 0; b < kParamCount / 8; ++b) {
      // Conflicting parameters are muscles (>= 0); elsewhere the cap is 2^15 − 1.
      const Lanes16 keep = keep_lanes(capped, b);
      const Lanes16 cap = (load_lanes(graded_ceiling_.data() + 8 * b) & ~keep) | (splat(0x7FFF) & keep);
      const Lanes16 row = load_lanes(v + 8 * b);
      store_lanes(v + 8 * b, row < cap ? row : cap);
    }
  }
}

// The resolver at k on every live channel's row, by the configured rule.
void EngineCore::resolve(Tick k, const LookaheadEntry& at_k, ChannelValues& vals, std::uint32_t live) {
  if (config_.resolution == Resolution::graded) {
    resolve_graded(k, at_k, vals, live);
    return;
  }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const std::uint64_t blocked = at_k.blocked[c].get();
    track_block_ends(c, k, blocked);
    if (((live >> c) & 1u) != 0) resolve_channel(c, k, blocked, vals[c].data());
  }
}

}  // namespace mien
