// The conflict resolution (paper §6 and the head of both rules, docs/engine.md
// "Across channels"): the head's block masks into the lookahead ring, the
// paper's resolver on each channel's row at the emitted tick, and the
// dispatch to the graded rule (resolve_graded.cpp).
#include "mark_blocks.hpp"
#include "resolve_lanes.hpp"

namespace mien {
namespace {

using engine_src::evaluate_piece;
using engine_src::kByteKeepMasks;
using engine_src::lowest_bit;
using engine_src::magnitude;
using engine_src::narrow;

// v[p] = 0 for every p in the set (40 parameters: 5 bytes; unrolled, the
// loop's counter and branch were half of its instructions).
inline void clear_params(q14_storage* __restrict v, std::uint64_t set) {
  MIEN_LANES_UNROLL
  for (std::size_t byte = 0; byte < kParamCount / 8; ++byte) {
    const auto& keep = kByteKeepMasks.lanes[(set >> (8 * byte)) & 0xFFu];
    for (std::size_t i = 0; i < 8; ++i) v[8 * byte + i] = static_cast<q14_storage>(v[8 * byte + i] & keep[i]);
  }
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
  for (std::size_t q = 0; q < conflict_free_.size(); ++q)
    for (std::size_t p = 0; p < kParamCount; ++p) conflict_free_[q][p] = ((conflicts_[q] >> p) & 1u) != 0 ? 0 : 0xFF;
  level_classes_.fill(0);
  for (std::size_t q = 0; q < kParamCount && !level_classes_.empty(); ++q) {
    const std::uint64_t m = conflicts_[q];
    const unsigned v = ((m & 0xFFFFu) != 0 ? 1u : 0u) | ((m & 0xFFFF0000u) != 0 ? 2u : 0u) | ((m >> 32) != 0 ? 4u : 0u);
    if (v != 0) level_classes_[v] |= std::uint64_t{1} << q;
  }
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
  capped_prev_.fill(0);
  starting_.fill(0);
  pending_.fill(0);
  recent_.fill(0);
  blocked_prev_.fill(0);
  graded_low_until_ = -1;
  graded_rest_ = true;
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
#if defined(__SSE2__) || defined(__ARM_NEON)
[[gnu::flatten]]  // its parts inlined where flash is no object (the M4 keeps them apart)
#endif
void EngineCore::mark_head(Tick h) {
  LookaheadEntry& entry = lookahead_at(h);
  const std::uint64_t lips_active = lips_activation(h, entry);
  HeadRow* row = head_row(h);  // graded: every channel's own row at h, for h and for its emission
  if (row != nullptr) {
    row->live = evaluate_head_channels(h, row->value);
    row->fresh = (1u << kChannelCount) - 1;
  }
  const bool graded = config_.resolution == Resolution::graded;
  std::array<std::uint64_t, kChannelCount> active_in{};  // for the observer
  alignas(16) std::array<q14_storage, kParamCount> strongest{};  // graded: per parameter, the largest activation
  const std::uint64_t any = mark_blocks(h, entry, lips_active, graded ? row : nullptr, strongest.data(), active_in.data());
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
