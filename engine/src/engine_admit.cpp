// The engine's admission: its configuration, and each movement and lip
// segment as the plan feeds them (in time, or behind the head where
// nothing it could block has been evaluated). The tick itself: engine.cpp.
#include "mien/engine/engine.hpp"

#include "piece.hpp"

namespace mien {
namespace {

using engine_src::evaluate_piece;
using engine_src::fall_factor;
using engine_src::lowest_bit;
using engine_src::rise_factor;

// Each parameter's lowest value (Q14): 0 for a muscle, −1 for a signed one.
struct ParamFloors {
  std::array<q14_storage, kParamCount> lo{};
  constexpr ParamFloors() {
    for (std::size_t p = 0; p < kParamCount; ++p) lo[p] = static_cast<q14_storage>(is_signed(p) ? -kOne : 0);
  }
};
constexpr ParamFloors kParamFloors{};

// Every target within its parameter's range, tested branch-free over all 40
// (the loop vectorises; a movement's admission is a tick's largest single cost).
inline bool targets_in_range(const q14_storage* __restrict target) {
  int bad = 0;
  for (std::size_t p = 0; p < kParamCount; ++p)
    bad |= static_cast<int>(target[p] > kOne) | static_cast<int>(target[p] < kParamFloors.lo[p]);
  return bad == 0;
}

// 8 parameters in 16-bit lanes (SSE2 / NEON; element by element on a
// scalar core, which takes store_targets_scalar instead).
using Lanes16x8 = std::int16_t __attribute__((vector_size(16)));
using Unsigned16x8 = std::uint16_t __attribute__((vector_size(16)));  // where a lane wraps (modulo 2^16)

inline Lanes16x8 load8(const q14_storage* v) {
  Lanes16x8 x;
  __builtin_memcpy(&x, v, sizeof x);
  return x;
}

// Two masks of 8 lanes (0 or −1) as 16 bits: lane i of a at bit i, of b at
// bit 8 + i (the lanes' bits are disjoint: an OR across the lanes in three
// halvings).
inline std::uint32_t bits8x2(Lanes16x8 a, Lanes16x8 b) {
  constexpr Lanes16x8 low = {1, 2, 4, 8, 16, 32, 64, 128};
  constexpr Lanes16x8 high = {256, 512, 1024, 2048, 4096, 8192, 16384, static_cast<std::int16_t>(-32768)};
  Lanes16x8 w = (a & low) | (b & high);
  w |= __builtin_shufflevector(w, w, 4, 5, 6, 7, 0, 1, 2, 3);
  w |= __builtin_shufflevector(w, w, 2, 3, 0, 1, 2, 3, 0, 1);
  w |= __builtin_shufflevector(w, w, 1, 0, 1, 0, 1, 0, 1, 0);
  return static_cast<std::uint16_t>(w[0]);
}

// The slot's PV, h − PV, sure_active and ambiguous (MovementSlot says what
// they mean) from the movement's targets, the channel's curve h at its start
// (0 where nothing overlaps) and eps, the activation threshold; branch-free,
// 8 parameters at a time. h − PV spans [−2, 2]; +2 (a signed swing from 1 to
// −1) saturates to 32767/16384, 6e-5 short.
inline void store_targets_scalar(MovementSlot& s, const q14_storage* target, const q14_storage* h, q14 eps) {
  s.sure_active = 0;
  s.ambiguous = 0;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const q14 pv = target[p];
    const q14 wide = h[p] - pv;
    s.target[p] = target[p];
    s.excess[p] = static_cast<q14_storage>(wide > 32767 ? 32767 : wide);
    const std::uint64_t b = std::uint64_t{1} << p;
    if (!s.overlap) {
      if (pv > eps || pv < -eps) s.sure_active |= b;  // the apex
      continue;
    }
    const q14 h_eff = pv + s.excess[p];
    const q14 lo = h_eff < pv ? h_eff : pv;
    const q14 hi = h_eff < pv ? pv : h_eff;
    if (lo > eps || hi < -eps) s.sure_active |= b;
    else if (lo < -eps || hi > eps) s.ambiguous |= b;
  }
}

inline void store_targets(MovementSlot& s, const q14_storage* target, const q14_storage* h, q14 eps) {
  // A scalar core (no vectors) keeps the per-parameter loop: the same values.
  if (!detail::kSimdLanes) return store_targets_scalar(s, target, h, eps);
  __builtin_memcpy(s.target.data(), target, sizeof s.target);
  // Every step in 16 bits, 8 parameters a vector (the 32-bit form narrowed
  // and widened 4 lanes at a time: 3 times the instructions): PV and h lie
  // in [−1, 1], and 0 < eps < 1.
  const Lanes16x8 zero = {};
  const Lanes16x8 above = zero + static_cast<q14_storage>(eps), below = zero - static_cast<q14_storage>(eps);
  const Lanes16x8 lowest = zero + static_cast<q14_storage>(-32768);
  std::uint64_t sure = 0, ambiguous = 0;
  MIEN_LANES_UNROLL
  for (std::size_t p = 0; p < kParamCount; p += 8) {
    const Lanes16x8 pv = load8(target + p);
    if (!s.overlap) {  // the apex: |PV| > eps; h = 0
      const Lanes16x8 excess = zero - pv;
      __builtin_memcpy(s.excess.data() + p, &excess, sizeof excess);
      sure |= static_cast<std::uint64_t>(bits8x2((pv > above) | (pv < below), zero)) << p;
      continue;
    }
    // h − PV wraps only at +2 (h = 1, PV = −1), to −2^15: that lane takes
    // 32767 (−2^15 − 1 modulo 2^16), the saturation of the 32-bit form; −2
    // itself (h = −1) has h < 0.
    const Lanes16x8 hv = load8(h + p);
    const Lanes16x8 wrapped = reinterpret_cast<Lanes16x8>(reinterpret_cast<Unsigned16x8>(hv) - reinterpret_cast<Unsigned16x8>(pv));
    const Lanes16x8 fix = (wrapped == lowest) & (hv > zero);
    const Lanes16x8 excess = reinterpret_cast<Lanes16x8>(reinterpret_cast<Unsigned16x8>(wrapped) + reinterpret_cast<Unsigned16x8>(fix));
    __builtin_memcpy(s.excess.data() + p, &excess, sizeof excess);
    // The transition runs between h_eff = PV + excess (its start as it is
    // evaluated, with the stored excess: h, or h − 2^−14 where saturated,
    // in [−1, 1]) and PV: lo = min(h_eff, PV), hi = max.
    const Lanes16x8 h_eff = pv + excess;
    const Lanes16x8 lo = h_eff < pv ? h_eff : pv;
    const Lanes16x8 hi = h_eff < pv ? pv : h_eff;
    const Lanes16x8 is_sure = (lo > above) | (hi < below);
    const std::uint32_t b = bits8x2(is_sure, ((lo < below) | (hi > above)) & ~is_sure);
    sure |= static_cast<std::uint64_t>(b & 0xFFu) << p;
    ambiguous |= static_cast<std::uint64_t>(b >> 8) << p;
  }
  s.sure_active = sure;
  s.ambiguous = ambiguous;
#if defined(__SSE2__)
  MIEN_LANES_UNROLL
  for (std::size_t p = 0; p < kParamCount; p += 8) detail::transition_parts_x8(s.excess.data() + p, s.down.data() + p, s.up2.data() + p);
#endif
}

}  // namespace

Status EngineCore::configure(const EngineConfig& config) {
  configured_ = false;
  if (config.tick_hz < kMinTickHz || config.tick_hz > kMaxTickHz) return Status::invalid_config;
  if (config.threshold <= 0 || config.threshold >= kOne) return Status::invalid_config;
  if (config.resolution != Resolution::paper && config.resolution != Resolution::graded) return Status::invalid_config;
  if (config.full_activation <= 0 || config.full_activation > kOne || config.graded_release == 0)
    return Status::invalid_config;
  std::uint32_t seen = 0;
  for (const Channel c : config.priority) {
    if (index(c) >= kChannelCount) return Status::invalid_config;
    seen |= 1u << index(c);
  }
  if (seen != (1u << kChannelCount) - 1) return Status::invalid_config;
  Tick lookahead = 0;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const Tick on = config.dmin_onset[p];
    const Tick off = config.dmin_offset[p];
    if (on < 0 || on > kMaxDurationTicks || off < 0) return Status::invalid_config;
    if (off > max_dmin_offset_ticks(lookahead_mask_ + 1)) return Status::invalid_config;
    if (off > lookahead) lookahead = off;
  }
  std::uint64_t conflicts[kParamCount];
  if (!expand_conflicts(config.conflicts, conflicts)) return Status::invalid_config;
  conflicting_mask_ = 0;
  conflicting_below_32_ = true;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    conflicts_[p] = conflicts[p];
    if (conflicts[p] == 0) continue;
    conflicting_mask_ |= std::uint64_t{1} << p;
    if (p >= 32) conflicting_below_32_ = false;
  }

  if (config.visemes == nullptr ||
      !ok(lips_.configure(*config.visemes, config.tick_hz, segments_, segment_capacity_)))
    return Status::invalid_config;

  config_ = config;
  rehearsed_ = false;
  lookahead_ = lookahead;
  head_ = 0;
  cut_ = CutState{};
  quiet8_ = 0;
  first_.fill(0);
  count_.fill(0);
  if constexpr (detail::kSimdLanes) {
    head_rows_[0].piece.fill(HeadPiece{});
    head_rows_[0].retire_at = kMaxTick;
  }
  configure_resolution();
  if constexpr (detail::kSimdLanes) {
    Behind& b = behind_[0];
    b = Behind{};
    for (std::size_t g = 0; g < kLipParamCount; ++g)
      for (std::uint64_t m = kLipParamMask[g]; m != 0; m &= m - 1) b.reach |= conflicts_[lowest_bit(m)];
    for (std::size_t p = 0; p < kParamCount; ++p) b.reach_lanes[p] = static_cast<q14_storage>(((b.reach >> p) & 1u) != 0 ? -1 : 0);
  }
  // The head rows for graded (the paper's head evaluates few curves: its
  // rows would cost it more than the second evaluation they save).
  if constexpr (detail::kSimdLanes)
    head_rows_[0].on = config.resolution == Resolution::graded && static_cast<std::size_t>(lookahead) < head_rows_[0].capacity;
  if constexpr (detail::kSimdLanes) {  // no run of the view known yet (view_by_runs)
    HeadRowRing& r = head_rows_[0];
    r.prefix_from = r.suffix_from = kNone;
    r.next_prefix = 0;
    r.next_suffix = lookahead;
  }
  frames_->clear();
  rng_.reseed(config.seed, 0xda3e39cb94b95bdbULL);
  configured_ = true;
  return Status::ok;
}

Status EngineCore::add_movement(const MovementSpec& m) {
  if (!configured_) return Status::not_configured;
  const std::size_t c = index(m.channel);
  if (c >= kChannelCount) return Status::invalid_movement;
  if (m.end <= m.start || m.onset < 0 || m.offset < 0 || m.onset > kMaxDurationTicks ||
      m.offset > kMaxDurationTicks || m.end > kMaxMovementEndTick ||
      static_cast<std::int64_t>(m.onset) + m.offset > static_cast<std::int64_t>(m.end) - m.start)
    return Status::invalid_movement;
  if (!targets_in_range(m.target.data())) return Status::invalid_movement;
  if (m.start < head_ && (m.start < next_emit_tick() || !late_admissible(m))) return Status::late_movement;

  const MovementSlot* prev = nullptr;
  if (count_[c] > 0) {
    prev = &slot(c, count_[c] - 1);
    if (m.start < prev->start) return Status::out_of_order;
    if (m.start == prev->start || m.end <= prev->end) return Status::nested_movement;
  }
  if (count_[c] == slots_per_channel_) return Status::capacity_exceeded;

  MovementSlot& s = slot(c, count_[c]);
  // Read h from the previous piece before s is written: with one slot of
  // headroom they are distinct, and prev stays valid.
  std::array<q14_storage, kParamCount> h{};
  const bool overlap = prev != nullptr && m.start < prev->end;
  Tick prev_offset = 0;
  if (overlap) {
    evaluate_piece(*prev, m.start, h.data());
    prev_offset = prev->offset;
  }

  s.start = m.start;
  s.end = m.end;
  s.onset = m.onset;
  s.offset = m.offset;
  s.prev_offset = prev_offset;
  s.recip_onset = reciprocal_q31(m.onset);
  s.recip_offset = reciprocal_q31(m.offset);
  s.recip_prev_offset = reciprocal_q31(prev_offset);
  s.overlap = overlap;
  store_targets(s, m.target.data(), h.data(), config_.threshold);
  const Tick at_release = m.end - m.offset - m.start;
  s.rise_at_release = rise_factor(at_release, s.onset, s.recip_onset);
  s.fall_at_release = fall_factor(at_release, s.prev_offset, s.recip_prev_offset);
  ++count_[c];
  if constexpr (detail::kSimdLanes) {
    if (head_rows_[0].piece[c].until > m.start) head_rows_[0].piece[c].until = m.start;  // the piece before it ends where it starts
    if (count_[c] == 2 && m.start < head_rows_[0].retire_at) head_rows_[0].retire_at = m.start;  // it is the second
  }
  // Behind the head (late): the head rows of c from its start on are not
  // the ones the emitted ticks need any more.
  for (Tick t = m.start; t < head_; ++t)
    if (HeadRow* row = head_row(t); row != nullptr) row->fresh &= ~(1u << c);
  return Status::ok;
}

bool EngineCore::late_admissible(const MovementSpec& m) const {
  const std::size_t c = index(m.channel);
  if (c >= kChannelCount) return false;
  if (config_.priority[kChannelCount - 1] == m.channel) return true;  // blocks nobody
  std::uint64_t touched = 0;
  for (std::size_t p = 0; p < kParamCount; ++p)
    if (m.target[p] != 0) touched |= std::uint64_t{1} << p;
  if (count_[c] > 0) {  // the one it follows falls (or goes on) from m.start
    const MovementSlot& prev = slot(c, count_[c] - 1);
    for (std::size_t p = 0; p < kParamCount; ++p)
      if (prev.target[p] != 0 || prev.excess[p] != 0) touched |= std::uint64_t{1} << p;
  }
  return (touched & conflicting_mask_) == 0;
}

EngineCore::SegmentFit EngineCore::segment_fit(const LipSegment& s) const {
  // Ticks up to head_ − 1 are evaluated already: a segment may have
  // influenced them if it starts within the radius of the last one.
  if (head_ == 0) return SegmentFit::window;
  const std::int64_t evaluated = lip_time(head_ - 1);
  const std::int32_t gate = lips_.gate();
  if constexpr (detail::kSimdLanes) {
    // The rest of speech from rest behind the head, before the step that marks it again.
    if (behind_[0].remark_from != kNone) return s.start >= gate ? SegmentFit::in_gate : SegmentFit::late;
  }
  if (s.start >= evaluated + lips_.radius()) return SegmentFit::window;
  if (s.start <= evaluated) {
    if constexpr (detail::kSimdLanes) {
      // Speech from rest behind the head: its first tick after the next emitted one.
      const Tick from = static_cast<Tick>((static_cast<std::int64_t>(s.start) + 255) / 256);
      if (s.start >= 0 && from > next_emit_tick()) {
        if (s.start >= quiet8_ && behind_admissible(from)) return SegmentFit::behind;
        return after_cut_fit(from);
      }
    }
    return SegmentFit::late;
  }
  // The rest of speech from rest while its start is ahead, or speech from rest.
  if (gate > evaluated && s.start >= gate) return SegmentFit::in_gate;
  return s.start >= quiet8_ ? SegmentFit::opens_gate : SegmentFit::late;
}

Status EngineCore::add_segment(const LipSegment& s) {
  if (!configured_) return Status::not_configured;
  const SegmentFit fit = segment_fit(s);
  if (fit == SegmentFit::late || fit == SegmentFit::waits) return Status::late_movement;
  const Status st = lips_.add(s);
  if (!ok(st)) return st;
  const bool behind = fit == SegmentFit::behind || fit == SegmentFit::after_cut || fit == SegmentFit::after_cut_lips;
  if (fit == SegmentFit::opens_gate || behind) lips_.set_gate(s.start);
  if constexpr (detail::kSimdLanes)
    if (behind) {
      behind_[0].remark_from = static_cast<Tick>((static_cast<std::int64_t>(s.start) + 255) / 256);
      behind_[0].lips_only = fit == SegmentFit::after_cut_lips;
    }
  // A segment a speech cut drops (before its keep_from, until the drop)
  // makes no speech that lasts: the cut set where its speech is quiet.
  if (cut_.dropped || s.start >= cut_.keep_from) {
    cut_.resumable = false;
    const std::int64_t quiet = static_cast<std::int64_t>(s.end) + lips_.radius();
    if (quiet > quiet8_) quiet8_ = quiet;
  }
  return st;
}

}  // namespace mien
