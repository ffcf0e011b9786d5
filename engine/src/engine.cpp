#include "mien/engine/engine.hpp"

#include "mien/engine/detail/q14_lanes.hpp"

namespace mien {
namespace {

inline std::size_t lowest_bit(std::uint64_t m) { return static_cast<std::size_t>(__builtin_ctzll(m)); }
inline q14 magnitude(q14 v) { return v < 0 ? -v : v; }

// The in-channel transition of paper-notes §3 for one parameter, from the
// curve's value h at Ts2 toward PV, given the excess e = h − PV,
// e_rise = 2^(x/Do2) and e_fall = 2^(−x/Dr1) at x = t − Ts2 (all Q14):
//   rise (e < 0):  h + φ+(x, Do2)        = PV + e + e_rise − 1,            capped at PV
//   fall (e >= 0): PV + φ−(x + x0, Dr1)  = PV + (1 + e)·e_fall − 1
//                                        = PV + e_fall − 1 + e·e_fall,     floored at PV
// (x0 = Dr1·(1 − log2(1 + e)) folds into the factor 1 + e.) Branch-free,
// the one product int16 × int16; detail::transition_lane computes it in
// 16-bit lanes (tests/engine/q14_lanes_test.cpp checks it against this
// int32 form over the whole input ranges).

// 2^(x/Do); beyond x = 2·Do every rise (at most 2, signed) has ended, and a
// step (Do = 0) is done at once: 4 stands for "already there".
inline q14 rise_factor(Tick x, Tick onset, std::uint32_t recip) {
  if (onset == 0) return 4 * kOne;
  if (x > 2 * onset) x = 2 * onset;
  return exp2_q14(ratio_q16(x, recip));
}

// 2^(−x/Dr1); beyond x = 2·Dr1 the factor (1 + h − PV)/4 < 1 and every fall
// has reached PV; Dr1 = 0 drops at once.
inline q14_storage fall_factor(Tick x, Tick prev_offset, std::uint32_t recip) {
  if (prev_offset == 0) return 0;
  if (x > 2 * prev_offset) x = 2 * prev_offset;
  return static_cast<q14_storage>(exp2_q14(-ratio_q16(x, recip)));  // <= 1
}

// Curve values stay within [-1, 1] (transitions are capped at PV, releases
// scale a value that is), so they are kept as int16 Q14: half the scratch,
// and SSE2 handles 8 of them per instruction on x86.
inline q14_storage narrow(q14 v) { return static_cast<q14_storage>(v); }

// F_p(t) of the channel while s is its latest movement (s.start <= t), for
// all 40 parameters: paper-notes §2 for a movement that follows a finished
// one, §3 for one that overlaps its predecessor, including the release from
// wherever the curve is at Te − Dr (PV unless a long fall has not arrived).
// Count < 40 evaluates only the first Count parameters (the head's
// activation test needs only those that conflict).
template <std::size_t Count = kParamCount>
void evaluate_piece(const MovementSlot& s, Tick t, q14_storage* __restrict out) {
  const Tick x = t - s.start;
  if (t >= s.end || (x == 0 && !s.overlap)) {  // t <= Ts after a finished movement, or t >= Te
    for (std::size_t p = 0; p < Count; ++p) out[p] = 0;
    return;
  }
  // The loops use detail/q14_lanes.hpp: the transition and narrow(mul_q14()),
  // in 16-bit lanes where the target has 128-bit vectors (8 per register).
  const q14_storage* __restrict target = s.target.data();
  const q14_storage* __restrict excess = s.excess.data();
  const Tick release = s.end - s.offset;
  if (t > release) {
    const q14_storage e = detail::lane_factor(static_cast<q14_storage>(phi_offset(ratio_q16(t - release, s.recip_offset))));  // [0, 1]
    if (s.overlap) {
      const detail::TransitionFactors f = detail::transition_factors(s.rise_at_release, s.fall_at_release);
      for (std::size_t p = 0; p < Count; ++p)
        out[p] = detail::scale_q14(detail::transition_q14(target[p], excess[p], f), e);
    } else {
      for (std::size_t p = 0; p < Count; ++p) out[p] = detail::scale_q14(target[p], e);
    }
  } else if (!s.overlap) {
    if (x >= s.onset) {  // the apex: PV itself (mul_q14(PV, 1) = PV)
      for (std::size_t p = 0; p < Count; ++p) out[p] = target[p];
      return;
    }
    const q14_storage e = detail::lane_factor(static_cast<q14_storage>(phi_onset(ratio_q16(x, s.recip_onset))));  // [0, 1]
    for (std::size_t p = 0; p < Count; ++p) out[p] = detail::scale_q14(target[p], e);
  } else {
    // At x = 0 both factors are 1 and the curve is h, except after a step
    // (Do2 = 0 or Dr1 = 0), which only takes effect from the next tick.
    const q14 e_rise = x == 0 ? kOne : rise_factor(x, s.onset, s.recip_onset);
    const q14_storage e_fall = x == 0 ? q14_storage{kOne} : fall_factor(x, s.prev_offset, s.recip_prev_offset);
    const detail::TransitionFactors f = detail::transition_factors(e_rise, e_fall);
    for (std::size_t p = 0; p < Count; ++p) out[p] = detail::transition_q14(target[p], excess[p], f);
  }
}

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

// 4 parameters in 32-bit lanes (SSE2 / NEON; element by element on a scalar
// core): GCC's -O2 vectoriser does not take loops that mix int16 and int32.
using Lanes16x4 = std::int16_t __attribute__((vector_size(8)));
using Lanes32x4 = std::int32_t __attribute__((vector_size(16)));

inline Lanes32x4 load4(const q14_storage* v) {
  Lanes16x4 x;
  __builtin_memcpy(&x, v, sizeof x);
  return __builtin_convertvector(x, Lanes32x4);
}

// Two masks of 4 lanes (0 or −1) as 8 bits: lane i of a at bit i, of b at bit 4 + i.
inline std::uint32_t bits4x2(Lanes32x4 a, Lanes32x4 b) {
  const Lanes32x4 w = (a & Lanes32x4{1, 2, 4, 8}) | (b & Lanes32x4{16, 32, 64, 128});
  return static_cast<std::uint32_t>(w[0] | w[1] | w[2] | w[3]);
}

// The slot's PV, h − PV, sure_active and ambiguous (MovementSlot says what
// they mean) from the movement's targets, the channel's curve h at its start
// (0 where nothing overlaps) and eps, the activation threshold; branch-free,
// 4 parameters at a time. h − PV spans [−2, 2]; +2 (a signed swing from 1 to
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
  const Lanes32x4 zero = {};
  const Lanes32x4 top = zero + 32767, above = zero + eps, below = zero - eps;
  std::uint64_t sure = 0, ambiguous = 0;
  for (std::size_t p = 0; p < kParamCount; p += 4) {
    const Lanes32x4 pv = load4(target + p);
    if (!s.overlap) {  // the apex: |PV| > eps; h = 0
      const Lanes16x4 excess = __builtin_convertvector(zero - pv, Lanes16x4);
      __builtin_memcpy(s.excess.data() + p, &excess, sizeof excess);
      sure |= static_cast<std::uint64_t>(bits4x2((pv > above) | (pv < below), zero)) << p;
      continue;
    }
    const Lanes32x4 wide = load4(h + p) - pv;
    const Lanes16x4 narrow = __builtin_convertvector(wide > top ? top : wide, Lanes16x4);
    __builtin_memcpy(s.excess.data() + p, &narrow, sizeof narrow);
    // The transition runs between h_eff = PV + excess (its start as it is
    // evaluated, with the stored excess) and PV: lo = min(h_eff, PV), hi = max.
    const Lanes32x4 excess = __builtin_convertvector(narrow, Lanes32x4);
    const Lanes32x4 lo = pv + (excess < zero ? excess : zero);
    const Lanes32x4 hi = pv + (excess > zero ? excess : zero);
    const Lanes32x4 is_sure = (lo > above) | (hi < below);
    const std::uint32_t b = bits4x2(is_sure, ((lo < below) | (hi > above)) & ~is_sure);
    sure |= static_cast<std::uint64_t>(b & 15u) << p;
    ambiguous |= static_cast<std::uint64_t>(b >> 4) << p;
  }
  s.sure_active = sure;
  s.ambiguous = ambiguous;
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
    recip_dmin_onset_[p] = reciprocal_q31(on);
    recip_dmin_offset_[p] = reciprocal_q31(off);
    // Graded: the ceiling falls by at most 1/Dmin− a tick (Q8, rounded up so
    // that a full descent fits in Dmin−, so in the lookahead) and recovers by
    // 1/(release/4 · Dmin+) a tick (Q14, rounded up).
    descent_q8_[p] = static_cast<std::uint8_t>(off == 0 ? 255 : (255 + off - 1) / off);
    const std::int64_t release = (static_cast<std::int64_t>(on) * config.graded_release + 3) / 4;
    recovery_step_[p] = static_cast<q14_storage>(release <= 1 ? kOne : (kOne + release - 1) / release);
    recovery_ticks_[p] = static_cast<Tick>((kOne + recovery_step_[p] - 1) / recovery_step_[p]);
  }
  // The flicker window: 0.25 s (a rise and a fall of 0.1 within it is a flicker).
  settle_ticks_ = static_cast<std::uint8_t>(config.tick_hz / 4 > 255 ? 255 : config.tick_hz / 4);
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
  first_.fill(0);
  count_.fill(0);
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
  if (m.start < head_) return Status::late_movement;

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
  return Status::ok;
}

Status EngineCore::add_segment(const LipSegment& s) {
  if (!configured_) return Status::not_configured;
  // Ticks up to head_ − 1 are evaluated already: a segment may have
  // influenced them if it starts within the radius of the last one.
  if (head_ > 0 && s.start < static_cast<std::int64_t>(lip_time(head_ - 1)) + lips_.radius()) return Status::late_movement;
  return lips_.add(s);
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

void EngineCore::retire(Tick next_emit) {
  lips_.retire(next_emit);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    while (count_[c] >= 2 && slot(c, 1).start <= next_emit) {
      first_[c] = (first_[c] + 1) % slots_per_channel_;
      --count_[c];
    }
  }
}

Status EngineCore::rehearse_step() {
  if (!configured_) return Status::not_configured;
  rehearsed_ = true;
  const Tick h = head_++;
  if (h >= lookahead_) retire(h - lookahead_ + 1);
  return Status::ok;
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

// Concatenation (paper §5.2) and the lip blend (§5.1): every channel's own
// curve at k into vals; returns the mask of live channels (the others' rows
// are not written).
std::uint32_t EngineCore::channel_curves(Tick k, const LookaheadEntry& at_k, ChannelValues& vals) const {
  const std::size_t speech = index(Channel::speech);
  std::uint32_t live = evaluate_channels(k, vals);
  if (at_k.speaking) {
    if (((live >> speech) & 1u) == 0) vals[speech].fill(0);
    LipChannel::apply(at_k.lips, vals[speech].data());
    live |= 1u << speech;
  }
  if (observer_ != nullptr) observer_->on_channel_values(k, vals, live);
  return live;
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

Status EngineCore::step() {
  if (!configured_ || rehearsed_) return Status::not_configured;
  const bool emits = head_ >= lookahead_;
  if (emits && frames_->full()) return Status::ring_full;
  const Tick h = head_;
  mark_head(h);
  ++head_;
  if (!emits) return Status::ok;

  const Tick k = h - lookahead_;  // the emitted tick
  const LookaheadEntry& at_k = lookahead_at(k);
  ChannelValues vals;
  const std::uint32_t live = channel_curves(k, at_k, vals);
  if (config_.resolution == Resolution::graded) {
    resolve_graded(k, at_k, vals, live);
  } else {
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      const std::uint64_t blocked = at_k.blocked[c].get();
      track_block_ends(c, k, blocked);
      if (((live >> c) & 1u) != 0) resolve_channel(c, k, blocked, vals[c].data());
    }
  }
  const Frame frame = combine(k, vals, live);
  if (observer_ != nullptr) observer_->on_emit(k, vals, live, frame);
  if (!frames_->push(frame)) mien_fatal("frame ring full after the check in step()");
  retire(k + 1);
  return Status::ok;
}

}  // namespace mien
