#include "mien/engine/engine.hpp"

#include "piece.hpp"

namespace mien {
namespace {

using engine_src::evaluate_piece;
using engine_src::fall_factor;
using engine_src::magnitude;
using engine_src::narrow;
using engine_src::rise_factor;

inline q14 clamp_param(std::size_t p, q14 v) {
  const q14 lo = is_signed(p) ? -kOne : 0;
  return v < lo ? lo : (v > kOne ? kOne : v);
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
  first_.fill(0);
  count_.fill(0);
  configure_resolution();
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
  for (std::size_t p = 0; p < kParamCount; ++p) {
    s.target[p] = m.target[p];
    // h − PV spans [−2, 2]; +2 (a signed swing from 1 to −1) saturates to
    // 32767/16384, 6e-5 short.
    const q14 excess = h[p] - m.target[p];
    s.excess[p] = static_cast<q14_storage>(excess > 32767 ? 32767 : excess);
  }
  const Tick at_release = m.end - m.offset - m.start;
  s.rise_at_release = rise_factor(at_release, s.onset, s.recip_onset);
  s.fall_at_release = fall_factor(at_release, s.prev_offset, s.recip_prev_offset);
  s.sure_active = 0;
  s.ambiguous = 0;
  const q14 eps = config_.threshold;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const std::uint64_t b = std::uint64_t{1} << p;
    const q14 pv = s.target[p];
    if (!overlap) {
      if (magnitude(pv) > eps) s.sure_active |= b;  // the apex
      continue;
    }
    const q14 h_eff = pv + s.excess[p];  // the transition's start as it is evaluated
    const q14 lo = h_eff < pv ? h_eff : pv;
    const q14 hi = h_eff < pv ? pv : h_eff;
    if (lo > eps || hi < -eps) s.sure_active |= b;
    else if (lo < -eps || hi > eps) s.ambiguous |= b;
  }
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

// The combination across channels, then the frame of tick k. A muscle is the
// max over channels (and 0); a signed parameter is the largest positive value
// plus the most negative one (the largest magnitude where the channels agree
// in sign; where they disagree they offset each other, so the output stays
// continuous: picking the larger magnitude jumped from +a to −a when two
// opposite curves crossed, docs/reliability.md "Soak").
Frame EngineCore::combine(Tick k, const ChannelValues& vals, std::uint32_t live) const {
  std::array<q14_storage, kParamCount> out{};  // max(0, max over channels)
  // min(0, min over channels) of the last 8 parameters: the 5 signed ones
  // and 3 muscles (>= 0: their low stays 0), one SSE2 block like each 8 of out.
  std::array<q14_storage, 8> low{};
  static_assert(kParamCount - 8 <= kMuscleParamCount);
  for (const Channel ch : config_.priority) {
    const std::size_t c = index(ch);
    if (((live >> c) & 1u) == 0) continue;
    const q14_storage* v = vals[c].data();
    for (std::size_t p = 0; p < kParamCount; ++p) out[p] = v[p] > out[p] ? v[p] : out[p];
    for (std::size_t i = 0; i < 8; ++i) low[i] = v[kParamCount - 8 + i] < low[i] ? v[kParamCount - 8 + i] : low[i];
  }
  Frame frame;
  frame.tick = k;
  for (std::size_t p = 0; p < kParamCount - 8; ++p) frame.value[p] = narrow(clamp_param(p, out[p]));
  for (std::size_t p = kParamCount - 8; p < kParamCount; ++p)
    frame.value[p] = narrow(clamp_param(p, out[p] + low[p - (kParamCount - 8)]));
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
  resolve(k, at_k, vals, live);
  const Frame frame = combine(k, vals, live);
  if (observer_ != nullptr) observer_->on_emit(k, vals, live, frame);
  if (!frames_->push(frame)) mien_fatal("frame ring full after the check in step()");
  retire(k + 1);
  return Status::ok;
}

}  // namespace mien
