#include "mien/engine/engine.hpp"

namespace mien {
namespace {

inline std::size_t lowest_bit(std::uint64_t m) { return static_cast<std::size_t>(__builtin_ctzll(m)); }
inline q14 magnitude(q14 v) { return v < 0 ? -v : v; }

// The in-channel transition of paper-notes §3 for one parameter, from the
// curve's value h at Ts2 toward PV, given e_rise = 2^(x/Do2) and
// e_fall = 2^(−x/Dr1) at x = t − Ts2 (all Q14):
//   rise (h < PV):  h + φ+(x, Do2)           = h + e_rise − 1,        capped at PV
//   fall (h >= PV): PV + φ−(x + x0, Dr1)     = PV + (1 + h − PV)·e_fall − 1, floored at PV
// (x0 = Dr1·(1 − log2(1 + h − PV)) folds into the factor 1 + h − PV.)
inline q14 transition(q14 h, q14 pv, bool rise, q14 e_rise, q14 e_fall) {
  if (rise) {
    const q14 v = h + e_rise - kOne;
    return v < pv ? v : pv;
  }
  const q14 v = pv + mul_q14(kOne + (h - pv), e_fall) - kOne;
  return v > pv ? v : pv;
}

// 2^(x/Do); beyond x = 2·Do every rise (at most 2, signed) has ended, and a
// step (Do = 0) is done at once: 4 stands for "already there".
inline q14 rise_factor(Tick x, Tick onset, std::uint32_t recip) {
  if (onset == 0) return 4 * kOne;
  if (x > 2 * onset) x = 2 * onset;
  return exp2_q14(ratio_q16(x, recip));
}

// 2^(−x/Dr1); beyond x = 2·Dr1 the factor (1 + h − PV)/4 < 1 and every fall
// has reached PV; Dr1 = 0 drops at once.
inline q14 fall_factor(Tick x, Tick prev_offset, std::uint32_t recip) {
  if (prev_offset == 0) return 0;
  if (x > 2 * prev_offset) x = 2 * prev_offset;
  return exp2_q14(-ratio_q16(x, recip));
}

inline q14 piece_base(const MovementSlot& s, std::size_t p, q14 e_rise, q14 e_fall) {
  return s.overlap ? transition(s.from[p], s.target[p], ((s.rise_mask >> p) & 1u) != 0, e_rise, e_fall)
                   : static_cast<q14>(s.target[p]);
}

// F_p(t) of the channel while s is its latest movement (s.start <= t):
// paper-notes §2 for a movement that follows a finished one, §3 for one that
// overlaps its predecessor, including the release from wherever the curve is
// at Te − Dr (which is PV unless a long fall has not arrived yet).
// Writes out[p] for the returned mask only.
std::uint64_t evaluate_piece(const MovementSlot& s, Tick t, q14* out) {
  if (t >= s.end) return 0;
  const Tick x = t - s.start;
  if (x == 0) {  // t <= Ts: the curve so far, h (0 after a finished movement)
    if (!s.overlap) return 0;
    for (std::uint64_t m = s.mask; m != 0; m &= m - 1) out[lowest_bit(m)] = s.from[lowest_bit(m)];
    return s.mask;
  }
  const Tick release = s.end - s.offset;
  std::uint64_t m = s.mask;
  if (t > release) {
    const q14 e = phi_offset(ratio_q16(t - release, s.recip_offset));
    for (; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      out[p] = mul_q14(piece_base(s, p, s.rise_at_release, s.fall_at_release), e);
    }
  } else if (!s.overlap) {
    if (x < s.onset) {
      const q14 e = phi_onset(ratio_q16(x, s.recip_onset));
      for (; m != 0; m &= m - 1) {
        const std::size_t p = lowest_bit(m);
        out[p] = mul_q14(s.target[p], e);
      }
    } else {
      for (; m != 0; m &= m - 1) {
        const std::size_t p = lowest_bit(m);
        out[p] = s.target[p];
      }
    }
  } else {
    const q14 e_rise = rise_factor(x, s.onset, s.recip_onset);
    const q14 e_fall = fall_factor(x, s.prev_offset, s.recip_prev_offset);
    for (; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      out[p] = transition(s.from[p], s.target[p], ((s.rise_mask >> p) & 1u) != 0, e_rise, e_fall);
    }
  }
  return s.mask;
}

inline q14 clamp_param(std::size_t p, q14 v) {
  const q14 lo = is_signed(p) ? -kOne : 0;
  return v < lo ? lo : (v > kOne ? kOne : v);
}

}  // namespace

Status EngineCore::configure(const EngineConfig& config) {
  configured_ = false;
  if (config.tick_hz == 0) return Status::invalid_config;
  if (config.threshold <= 0 || config.threshold >= kOne) return Status::invalid_config;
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
    if (static_cast<std::size_t>(off) + 1 > lookahead_capacity_) return Status::invalid_config;
    if (off > lookahead) lookahead = off;
    recip_dmin_onset_[p] = reciprocal_q31(on);
    recip_dmin_offset_[p] = reciprocal_q31(off);
  }
  std::uint64_t conflicts[kParamCount];
  if (!expand_conflicts(config.conflicts, conflicts)) return Status::invalid_config;
  for (std::size_t p = 0; p < kParamCount; ++p) conflicts_[p] = conflicts[p];

  config_ = config;
  lookahead_ = lookahead;
  head_ = 0;
  first_.fill(0);
  count_.fill(0);
  for (auto& row : last_block_) row.fill(kNone);
  for (auto& row : next_block_) row.fill(kNone);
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
      m.offset > kMaxDurationTicks || m.end > (1 << 30) ||
      static_cast<std::int64_t>(m.onset) + m.offset > static_cast<std::int64_t>(m.end) - m.start)
    return Status::invalid_movement;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const q14 v = m.target[p];
    if (v > kOne || v < (is_signed(p) ? -kOne : 0)) return Status::invalid_movement;
  }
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
  std::array<q14, kParamCount> h{};
  const bool overlap = prev != nullptr && m.start < prev->end;
  std::uint64_t h_mask = 0;
  Tick prev_offset = 0;
  if (overlap) {
    h_mask = evaluate_piece(*prev, m.start, h.data());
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
  s.id = m.id;
  s.mask = 0;
  s.rise_mask = 0;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const q14 from = ((h_mask >> p) & 1u) != 0 ? h[p] : 0;
    s.target[p] = m.target[p];
    s.from[p] = static_cast<q14_storage>(from);
    if (m.target[p] != 0 || from != 0) s.mask |= std::uint64_t{1} << p;
    if (from < m.target[p]) s.rise_mask |= std::uint64_t{1} << p;
  }
  const Tick at_release = m.end - m.offset - m.start;
  s.rise_at_release = rise_factor(at_release, s.onset, s.recip_onset);
  s.fall_at_release = fall_factor(at_release, s.prev_offset, s.recip_prev_offset);
  ++count_[c];
  return Status::ok;
}

const MovementSlot* EngineCore::piece_at(std::size_t c, Tick t) const {
  for (std::size_t i = count_[c]; i-- > 0;) {
    const MovementSlot& s = slot(c, i);
    if (s.start <= t) return &s;
  }
  return nullptr;
}

void EngineCore::evaluate_channels(Tick t, ChannelValues& out) const {
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const MovementSlot* s = piece_at(c, t);
    out.mask[c] = s != nullptr ? evaluate_piece(*s, t, out.value[c].data()) : 0;
  }
}

q14 EngineCore::channel_value(Channel c, Param p, Tick t) const {
  ChannelValues v;
  evaluate_channels(t, v);
  return ((v.mask[index(c)] >> index(p)) & 1u) != 0 ? v.value[index(c)][index(p)] : 0;
}

void EngineCore::find_next_block(std::size_t c, std::size_t p, Tick after) {
  for (Tick j = after + 1; j < head_; ++j) {
    const LookaheadEntry& e = lookahead_ring_[static_cast<std::size_t>(j) % lookahead_capacity_];
    if (((e.blocked[c] >> p) & 1u) != 0) {
      next_block_[c][p] = j;
      return;
    }
  }
  next_block_[c][p] = kNone;
}

void EngineCore::retire(Tick next_emit) {
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    while (count_[c] >= 2 && slot(c, 1).start <= next_emit) {
      first_[c] = (first_[c] + 1) % slots_per_channel_;
      --count_[c];
    }
  }
}

Status EngineCore::step() {
  if (!configured_) return Status::not_configured;
  const bool emits = head_ >= lookahead_;
  if (emits && frames_->full()) return Status::ring_full;

  // 1. Head tick h: which parameters are blocked in which channel.
  const Tick h = head_;
  ChannelValues vals;
  evaluate_channels(h, vals);
  LookaheadEntry& entry = lookahead_ring_[static_cast<std::size_t>(h) % lookahead_capacity_];
  std::uint64_t blocked_below = 0;  // conflicts of everything activated in higher channels
  for (const Channel ch : config_.priority) {
    const std::size_t c = index(ch);
    entry.blocked[c] = blocked_below;
    for (std::uint64_t m = vals.mask[c]; m != 0; m &= m - 1) {
      const std::size_t q = lowest_bit(m);
      if (magnitude(vals.value[c][q]) > config_.threshold) blocked_below |= conflicts_[q];
    }
  }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    for (std::uint64_t m = entry.blocked[c]; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      if (next_block_[c][p] == kNone) next_block_[c][p] = h;
    }
  }
  ++head_;
  if (!emits) return Status::ok;

  // 2. Emit tick k = h − L: aF = 0 where blocked, else min(F, Ψ←, Ψ→);
  // then the max over channels (largest magnitude for signed parameters,
  // the higher-priority channel winning a tie).
  const Tick k = h - lookahead_;
  if (lookahead_ > 0) evaluate_channels(k, vals);
  const LookaheadEntry& at_k = lookahead_ring_[static_cast<std::size_t>(k) % lookahead_capacity_];
  std::array<q14, kParamCount> out{};
  for (const Channel ch : config_.priority) {
    const std::size_t c = index(ch);
    const std::uint64_t blocked = at_k.blocked[c];
    for (std::uint64_t m = blocked; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      last_block_[c][p] = k;
      if (next_block_[c][p] == k) find_next_block(c, p, k);
    }
    for (std::uint64_t m = vals.mask[c] & ~blocked; m != 0; m &= m - 1) {
      const std::size_t p = lowest_bit(m);
      const q14 v = vals.value[c][p];
      if (v == 0) continue;
      q14 psi = kOne;
      const Tick last = last_block_[c][p];
      if (last != kNone && k - last < config_.dmin_onset[p])
        psi = phi_onset(ratio_q16(k - last, recip_dmin_onset_[p]));  // Ψ←
      const Tick next = next_block_[c][p];
      if (next != kNone && next - k < config_.dmin_offset[p]) {
        const q14 ahead = phi_onset(ratio_q16(next - k, recip_dmin_offset_[p]));  // Ψ→ = φ−(Dmin− − d, Dmin−)
        if (ahead < psi) psi = ahead;
      }
      const q14 a = magnitude(v) <= psi ? v : (v < 0 ? -psi : psi);
      if (magnitude(a) > magnitude(out[p])) out[p] = a;
    }
  }
  Frame frame;
  frame.tick = k;
  for (std::size_t p = 0; p < kParamCount; ++p) frame.value[p] = static_cast<q14_storage>(clamp_param(p, out[p]));
  if (!frames_->push(frame)) mien_fatal("frame ring full after the check in step()");
  retire(k + 1);
  return Status::ok;
}

}  // namespace mien
