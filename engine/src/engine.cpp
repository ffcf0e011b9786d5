#include "mien/engine/engine.hpp"

#include "piece.hpp"

// The tick's own parts inlined into step() and the head's rows where
// flash is no object (no call each: the six rows' curves, the combination,
// the retirement); the Cortex-M4 keeps them apart.
#if defined(__SSE2__) || defined(__ARM_NEON)
#define MIEN_TICK_FLATTEN [[gnu::flatten]]
#else
#define MIEN_TICK_FLATTEN
#endif

namespace mien {
namespace {

using engine_src::evaluate_piece;
using engine_src::fall_factor;
using engine_src::lowest_bit;
using engine_src::magnitude;
using engine_src::narrow;
using engine_src::rise_factor;

// The vestibulo-ocular reflex (EngineConfig::vor): the eyes, given as a
// direction in the world, turned back by the head as this frame shows it,
// each angle in its own degrees per unit (limits.hpp: eye yaw and head yaw
// 40°, so 1:1; head pitch 40° against the eyes' 30°, so 4/3), clamped to the
// eyes' range [−1, 1]. Q14 in and out; from this tick's values only (no
// state), so it is as smooth as the head itself.
inline void counter_rotate(Frame& f) {
  static_assert(kHeadYawDegreesPerUnit == kEyeYawDegreesPerUnit && kHeadPitchDegreesPerUnit * 3 == kEyePitchDegreesPerUnit * 4,
                "the integer ratios below");
  q14_storage* v = f.value.data();
  const q14 yaw = v[index(Param::eye_yaw)] - v[index(Param::head_yaw)];
  const q14 pitch = v[index(Param::eye_pitch)] - v[index(Param::head_pitch)] * 4 / 3;
  v[index(Param::eye_yaw)] = narrow(yaw < -kOne ? -kOne : (yaw > kOne ? kOne : yaw));
  v[index(Param::eye_pitch)] = narrow(pitch < -kOne ? -kOne : (pitch > kOne ? kOne : pitch));
}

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
      if (s.start >= quiet8_ && s.start >= 0 && from > next_emit_tick() && behind_admissible(from))
        return SegmentFit::behind;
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
  if (fit == SegmentFit::late) return Status::late_movement;
  const Status st = lips_.add(s);
  if (!ok(st)) return st;
  if (fit == SegmentFit::opens_gate || fit == SegmentFit::behind) lips_.set_gate(s.start);
  if constexpr (detail::kSimdLanes)
    if (fit == SegmentFit::behind) behind_[0].remark_from = static_cast<Tick>((static_cast<std::int64_t>(s.start) + 255) / 256);
  // A segment a speech cut drops (before its keep_from) makes no speech
  // that lasts: the cut set where its speech is quiet.
  if (s.start >= cut_.keep_from) {
    const std::int64_t quiet = static_cast<std::int64_t>(s.end) + lips_.radius();
    if (quiet > quiet8_) quiet8_ = quiet;
  }
  return st;
}

const MovementSlot* EngineCore::piece_at(std::size_t c, Tick t) const {
  for (std::size_t i = count_[c]; i-- > 0;) {
    const MovementSlot& s = slot(c, i);
    if (s.start <= t) return &s;
  }
  return nullptr;
}

std::uint32_t EngineCore::evaluate_channels(Tick t, ChannelValues& out) const {
  std::uint32_t live = 0;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const MovementSlot* s = piece_at(c, t);
    if (s != nullptr && t < s->end) {
      evaluate_piece(*s, t, out[c].data());
      live |= 1u << c;
    }
  }
  return live;  // channels not in it are left as they were: callers skip them
}

// evaluate_channels at the head tick h (mark_head: h rises by one a step),
// each channel's piece from head_rows_[0].piece while h is before its until, else
// looked up (from the latest back) and kept with the next one's start.
MIEN_TICK_FLATTEN std::uint32_t EngineCore::evaluate_head_channels(Tick h, ChannelValues& out) {
  if constexpr (!detail::kSimdLanes) return evaluate_channels(h, out);
  std::uint32_t live = 0;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    HeadPiece& hp = head_rows_[0].piece[c];
    const MovementSlot* s = hp.slot;
    if (s == nullptr || h >= hp.until || h < s->start) {
      s = nullptr;
      Tick until = kMaxTick;
      for (std::size_t i = count_[c]; i-- > 0; until = slot(c, i).start) {
        if (slot(c, i).start <= h) {
          s = &slot(c, i);
          break;
        }
      }
      hp = HeadPiece{s, until};
    }
    if (s != nullptr && h < s->end) {
      evaluate_piece(*s, h, out[c].data());
      live |= 1u << c;
    }
  }
  return live;
}

void EngineCore::retire(Tick next_emit) {
  lips_.retire(next_emit);
  if constexpr (detail::kSimdLanes)
    if (next_emit < head_rows_[0].retire_at) return;  // no second movement has started
  Tick next = kMaxTick;
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    while (count_[c] >= 2 && slot(c, 1).start <= next_emit) {
      if constexpr (detail::kSimdLanes) note_retired(c, slot(c, 0));
      first_[c] = (first_[c] + 1) % slots_per_channel_;
      --count_[c];
      if constexpr (detail::kSimdLanes) head_rows_[0].piece[c].slot = nullptr;
    }
    if (count_[c] >= 2 && slot(c, 1).start < next) next = slot(c, 1).start;
  }
  if constexpr (detail::kSimdLanes) head_rows_[0].retire_at = next;
}

Status EngineCore::rehearse_step() {
  if (!configured_) return Status::not_configured;
  rehearsed_ = true;
  if constexpr (detail::kSimdLanes) behind_[0].remark_from = kNone;  // nothing is marked in a rehearsal
  const Tick h = head_++;
  if (h >= lookahead_) retire(h - lookahead_ + 1);
  return Status::ok;
}

// Concatenation (paper §5.2) and the lip blend (§5.1): every channel's own
// curve at k into vals; returns the mask of live channels (the others' rows
// are not written).
std::uint32_t EngineCore::channel_curves(Tick k, const LookaheadEntry& at_k, ChannelValues& vals) const {
  const std::size_t speech = index(Channel::speech);
  HeadRow* row = head_row(k);
  std::uint32_t live = 0;
  if (!detail::kSimdLanes || row == nullptr) {  // (a scalar core has no head rows)
    live = evaluate_channels(k, vals);
  } else {  // vals is row->value, from the head: a late movement's channels again
    live = row->live;
    for (std::uint32_t m = ((1u << kChannelCount) - 1) & ~row->fresh; m != 0; m &= m - 1) {
      const std::size_t c = lowest_bit(m);
      const MovementSlot* s = piece_at(c, k);
      live &= ~(1u << c);
      if (s != nullptr && k < s->end) {
        evaluate_piece(*s, k, vals[c].data());
        live |= 1u << c;
      }
    }
  }
  if (at_k.speaking) {
    if (((live >> speech) & 1u) == 0) vals[speech].fill(0);
    LipChannel::apply(at_k.lips, vals[speech].data());
    live |= 1u << speech;
  }
  if (observer_ != nullptr) observer_->on_channel_values(k, vals, live);
  return live;
}

// The combination across channels, then the frame of tick k. A muscle is the
// max over channels (and 0); a signed parameter is the largest positive value
// plus the most negative one (the largest magnitude where the channels agree
// in sign; where they disagree they offset each other, so the output stays
// continuous: picking the larger magnitude jumped from +a to −a when two
// opposite curves crossed, docs/reliability.md "Soak").
Frame EngineCore::combine(Tick k, const ChannelValues& vals, std::uint32_t live) const {
  if (!detail::kSimdLanes) return combine_scalar(k, vals, live);
  // 40 parameters as 5 vectors of 8 int16 (SSE2 pmaxsw/pminsw on x86, NEON
  // on arm64; a scalar core takes combine_scalar, smaller there): the loops
  // unrolled by hand, the channels taken from the live mask in any order
  // (max and min commute, so the order of the channels does not change a value).
  using Lanes = q14_storage __attribute__((vector_size(16)));
  static_assert(kParamCount == 5 * 8);
  Lanes hi0 = {}, hi1 = {}, hi2 = {}, hi3 = {}, hi4 = {};  // max(0, max over channels)
  // min(0, min over channels) of the last 8 parameters: the 5 signed ones
  // and 3 muscles (>= 0: their low stays 0).
  static_assert(kParamCount - 8 <= kMuscleParamCount);
  Lanes lo4 = {};
  for (std::uint32_t m = live; m != 0; m &= m - 1) {
    const q14_storage* v = vals[lowest_bit(m)].data();
    Lanes a0, a1, a2, a3, a4;
    __builtin_memcpy(&a0, v, 16);
    __builtin_memcpy(&a1, v + 8, 16);
    __builtin_memcpy(&a2, v + 16, 16);
    __builtin_memcpy(&a3, v + 24, 16);
    __builtin_memcpy(&a4, v + 32, 16);
    hi0 = a0 > hi0 ? a0 : hi0;
    hi1 = a1 > hi1 ? a1 : hi1;
    hi2 = a2 > hi2 ? a2 : hi2;
    hi3 = a3 > hi3 ? a3 : hi3;
    hi4 = a4 > hi4 ? a4 : hi4;
    lo4 = a4 < lo4 ? a4 : lo4;
  }
  // The first 32 are muscles, >= 0 already: capped at 1. In the last 8 the
  // sum hi + lo lies in [−2^15, 2^15) (hi >= 0 >= lo), then clamped to each
  // parameter's range ([0, 1] or [−1, 1]).
  constexpr Lanes one = {kOne, kOne, kOne, kOne, kOne, kOne, kOne, kOne};
  constexpr Lanes floor4 = {
      static_cast<q14_storage>(is_signed(32) ? -kOne : 0), static_cast<q14_storage>(is_signed(33) ? -kOne : 0),
      static_cast<q14_storage>(is_signed(34) ? -kOne : 0), static_cast<q14_storage>(is_signed(35) ? -kOne : 0),
      static_cast<q14_storage>(is_signed(36) ? -kOne : 0), static_cast<q14_storage>(is_signed(37) ? -kOne : 0),
      static_cast<q14_storage>(is_signed(38) ? -kOne : 0), static_cast<q14_storage>(is_signed(39) ? -kOne : 0)};
  hi0 = hi0 > one ? one : hi0;
  hi1 = hi1 > one ? one : hi1;
  hi2 = hi2 > one ? one : hi2;
  hi3 = hi3 > one ? one : hi3;
  Lanes s4 = hi4 + lo4;
  s4 = s4 > one ? one : s4;
  s4 = s4 < floor4 ? floor4 : s4;
  Frame frame;
  frame.tick = k;
  q14_storage* out = frame.value.data();
  __builtin_memcpy(out, &hi0, 16);
  __builtin_memcpy(out + 8, &hi1, 16);
  __builtin_memcpy(out + 16, &hi2, 16);
  __builtin_memcpy(out + 24, &hi3, 16);
  __builtin_memcpy(out + 32, &s4, 16);
  return frame;
}

// The same combination as plain loops (the Cortex-M4: no vectors, and
// element-wise vector code costs it flash and cycles).
Frame EngineCore::combine_scalar(Tick k, const ChannelValues& vals, std::uint32_t live) const {
  std::array<q14_storage, kParamCount> out{};  // max(0, max over channels)
  std::array<q14_storage, 8> low{};            // min(0, min over channels) of the last 8
  for (std::uint32_t m = live; m != 0; m &= m - 1) {
    const q14_storage* v = vals[lowest_bit(m)].data();
    for (std::size_t p = 0; p < kParamCount; ++p) out[p] = v[p] > out[p] ? v[p] : out[p];
    for (std::size_t i = 0; i < 8; ++i) low[i] = v[kParamCount - 8 + i] < low[i] ? v[kParamCount - 8 + i] : low[i];
  }
  Frame frame;
  frame.tick = k;
  for (std::size_t p = 0; p < kParamCount - 8; ++p) frame.value[p] = out[p] > kOne ? q14_storage{kOne} : out[p];
  for (std::size_t p = kParamCount - 8; p < kParamCount; ++p) {
    const q14 v = out[p] + low[p - (kParamCount - 8)];
    const q14 lo = is_signed(p) ? -kOne : 0;
    frame.value[p] = narrow(v < lo ? lo : (v > kOne ? kOne : v));
  }
  return frame;
}

MIEN_TICK_FLATTEN Status EngineCore::step() {
  if (!configured_ || rehearsed_) return Status::not_configured;
  const bool emits = head_ >= lookahead_;
  if (emits && frames_->full()) return Status::ring_full;
  const Tick h = head_;
  if constexpr (detail::kSimdLanes)
    if (behind_[0].remark_from != kNone) {
      // The levels behind the head fall: the view's runs are built again
      // from their next first ticks (view_by_runs).
      head_rows_[0].prefix_from = head_rows_[0].suffix_from = kNone;
      remark_behind();
    }
  if (cut_.active) cut_before_head(h);
  mark_head(h);
  if (cut_.active) cut_after_head(h, lookahead_at(h));
  ++head_;
  if (!emits) return Status::ok;

  const Tick k = h - lookahead_;  // the emitted tick
  const LookaheadEntry& at_k = lookahead_at(k);
  HeadRow* row = head_row(k);
  ChannelValues own;  // where there are no head rows
  ChannelValues& vals = row != nullptr ? row->value : own;  // channel_curves' row
  const std::uint32_t live = channel_curves(k, at_k, vals);
  resolve(k, at_k, vals, live);
  Frame frame = combine(k, vals, live);
  if (config_.vor) counter_rotate(frame);
  if (observer_ != nullptr) observer_->on_emit(k, vals, live, frame);
  if (!frames_->push(frame)) mien_fatal("frame ring full after the check in step()");
  retire(k + 1);
  return Status::ok;
}

}  // namespace mien
