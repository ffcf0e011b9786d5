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
void EngineCore::mark_head(Tick h) {
  LookaheadEntry& entry = lookahead_at(h);
  const std::uint64_t lips_active = lips_activation(h, entry);
  std::uint64_t blocked_below = 0;  // conflicts of everything activated in higher channels
  std::array<std::uint64_t, kChannelCount> active_in{};  // for the observer
  for (std::size_t r = 0; r < kChannelCount; ++r) {
    const std::size_t c = index(config_.priority[r]);
    entry.blocked[c].set(blocked_below);
    if (r == kChannelCount - 1) break;
    // The speech channel is the max of its movements and the blend: active
    // where either is (both are >= 0 on the lip parameters).
    std::uint64_t active = head_activation(c, h);
    if (c == index(Channel::speech)) active |= lips_active & conflicting_mask_;
    active_in[c] = active;
    for (std::uint64_t m = active; m != 0; m &= m - 1) blocked_below |= conflicts_[lowest_bit(m)];
  }
  if (config_.resolution == Resolution::graded) {
    grade_head(h, active_in, entry);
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
// the strongest conflicting activation above it, into entry.ceiling; then
// the ceiling it sets on the earlier ticks still in the ring, level +
// descent × distance, walking back only while it lowers one: every ceiling
// in the ring rises by at most the descent a tick toward the past (each is
// such a ramp), so the first tick it lowers nowhere ends the walk.
void EngineCore::grade_head(Tick h, const std::array<std::uint64_t, kChannelCount>& active_in, LookaheadEntry& entry) {
  std::array<q14_storage, kParamCount> strongest{};  // per parameter, the largest activation over channels
  std::uint64_t any = 0;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (active_in[c] == 0) continue;
    any |= active_in[c];
    std::array<q14_storage, kParamCount> v{};  // the channel's own value at h (speech: movements and blend by max)
    const MovementSlot* s = piece_at(c, h);
    if (s != nullptr && h < s->end) evaluate_piece(*s, h, v.data());
    if (c == index(Channel::speech) && entry.speaking) LipChannel::apply(entry.lips, v.data());
    // Only the activated parameters count (the blend's tails do not block);
    // conflicting parameters are muscles, >= 0.
    for (std::size_t byte = 0; byte < kParamCount / 8; ++byte) {
      const auto& keep = kByteKeepMasks.lanes[(active_in[c] >> (8 * byte)) & 0xFFu];
      for (std::size_t i = 0; i < 8; ++i) {
        const std::size_t p = 8 * byte + i;
        const auto a = static_cast<q14_storage>(v[p] & ~keep[i]);
        strongest[p] = a > strongest[p] ? a : strongest[p];
      }
    }
  }
  std::array<std::uint8_t, kParamCount> level;
  level.fill(255);
  const q14 full = config_.full_activation;
  for (std::uint64_t m = any; m != 0; m &= m - 1) {
    const std::size_t q = lowest_bit(m);
    const q14 a = strongest[q];
    // 1 − (a/full)² as Q8: a weak need barely lowers, a full one fully.
    const q14 r = a >= full ? kOne : static_cast<q14>((static_cast<std::int64_t>(a) << 14) / full);
    const std::uint8_t l = static_cast<std::uint8_t>(255 - ((mul_q14(r, r) * 255 + (kOne / 2)) >> 14));
    for (std::uint64_t n = conflicts_[q]; n != 0; n &= n - 1) {
      const std::size_t p = lowest_bit(n);
      // The jaw always yields fully: its conflicts are articulation (lips
      // that close or touch the teeth need the jaw closed).
      const std::uint8_t here = p == index(Param::masseter) ? std::uint8_t{0} : l;
      level[p] = here < level[p] ? here : level[p];
    }
  }
  entry.ceiling = level;
  if (any == 0) return;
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

// Graded at k: the shared ceiling. It is the ring's where that is lower;
// else it comes back by the recovery step a tick, but not past the lowest
// ceiling in view (k, head], so that it never rises only to fall again for
// a block it can already see, and, within the flicker window after a fall
// of 0.1 or more, not 0.1 past the bottom of that fall: no ceiling rises and
// falls (or falls and rises) by 0.1 within 0.25 s.
void EngineCore::advance_graded_ceiling(Tick k, const LookaheadEntry& at_k) {
  // 40 bytes as 16 + 16 + 8 lanes (SSE2 on x86; scalar where there are no vectors).
  using Lanes16 = std::uint8_t __attribute__((vector_size(16)));
  using Lanes8 = std::uint8_t __attribute__((vector_size(8)));
  static_assert(kParamCount == 40);
  Lanes16 v0 = {}, v1 = {};
  Lanes8 v2 = {};
  v0 = ~v0, v1 = ~v1, v2 = ~v2;  // 255
  for (Tick t = k + 1; t < head_; ++t) {
    const std::uint8_t* c = lookahead_at(t).ceiling.data();
    Lanes16 a0, a1;
    Lanes8 a2;
    __builtin_memcpy(&a0, c, 16);
    __builtin_memcpy(&a1, c + 16, 16);
    __builtin_memcpy(&a2, c + 32, 8);
    v0 = a0 < v0 ? a0 : v0;
    v1 = a1 < v1 ? a1 : v1;
    v2 = a2 < v2 ? a2 : v2;
  }
  std::array<std::uint8_t, kParamCount> in_view;
  __builtin_memcpy(in_view.data(), &v0, 16);
  __builtin_memcpy(in_view.data() + 16, &v1, 16);
  __builtin_memcpy(in_view.data() + 32, &v2, 8);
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
      // A new peak once free of a dip (a rise of a few Q8 steps, not the ring's rounding).
      if (settle_[p] == 0 && next - dip_bottom_[p] > kOne / 64) dip_top_[p] = dip_bottom_[p] = static_cast<q14_storage>(next);
      else if (next > dip_top_[p]) dip_top_[p] = static_cast<q14_storage>(next);
    }
    if (next >= now && settle_[p] > 0) --settle_[p];
    graded_ceiling_[p] = static_cast<q14_storage>(next);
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
    q14_storage* __restrict v = vals[c].data();
    const q14_storage* __restrict ceiling = graded_ceiling_.data();
    for (std::size_t byte = 0; byte < kParamCount / 8; ++byte) {
      const auto& keep = kByteKeepMasks.lanes[(capped >> (8 * byte)) & 0xFFu];
      for (std::size_t i = 0; i < 8; ++i) {
        const std::size_t p = 8 * byte + i;
        // Conflicting parameters are muscles (>= 0); elsewhere the cap is 2^15 − 1.
        const auto cap = static_cast<q14_storage>((ceiling[p] & ~keep[i]) | (0x7FFF & keep[i]));
        v[p] = v[p] < cap ? v[p] : cap;
      }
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
