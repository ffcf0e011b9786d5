// The engine's tick (EngineCore::step): the channels' rows at the head and at the
// emitted tick, the retirement, the combination into a frame. What the
// plan feeds it (configuration, movements, lip segments): engine_admit.cpp.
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
using engine_src::lowest_bit;
using engine_src::magnitude;
using engine_src::narrow;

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

}  // namespace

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
      if constexpr (detail::kSimdLanes) note_retired(c, slot(c, 0), slot(c, 1).start);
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
