#include "invariants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mien/engine/conflicts.hpp"
#include "mien/engine/lips.hpp"

namespace mien::soak {
namespace {

constexpr double kQ14 = 16384.0;
constexpr int kToleranceLsb = 4;       // Q14 steps
constexpr double kToleranceRelative = 0.02;

std::string describe(Tick k, std::size_t c, std::size_t p, const char* what, double value, double bound = -1) {
  char b[256];
  if (bound >= 0)
    std::snprintf(b, sizeof b, "tick %d: %s%s: %s (%.5f, bound %.5f)", k, c < kChannelCount ? "channel " : "frame",
                  c < kChannelCount ? kChannelNames[c] : "", what, value, bound);
  else
    std::snprintf(b, sizeof b, "tick %d: %s%s: %s (%.5f)", k, c < kChannelCount ? "channel " : "frame",
                  c < kChannelCount ? kChannelNames[c] : "", what, value);
  return std::string(b) + " param " + kParamInfo[p].name;
}

q14 magnitude(q14 v) { return v < 0 ? -v : v; }

}  // namespace

const char* const kParamClassNames[kParamClassCount] = {"lips", "eyelids", "other muscles", "eyes", "head"};

ParamClass class_of(std::size_t p) {
  for (const std::uint64_t m : kLipParamMask)
    if (((m >> p) & 1u) != 0) return ParamClass::lips;
  if (p >= index(Param::head_pitch)) return ParamClass::head;
  if (p >= index(Param::eye_yaw)) return ParamClass::eyes;
  if (p >= index(Param::levator_palpebrae_superioris_l) && p <= index(Param::orbicularis_oculi_palpebralis_r))
    return ParamClass::eyelids;
  return ParamClass::muscles;
}

double unit_step(Tick d) { return d <= 0 ? 2.0 : 2.0 * (1.0 - std::exp2(-1.0 / static_cast<double>(d))); }

InvariantChecker::InvariantChecker(const EngineConfig& config) : config_(config) {
  if (!expand_conflicts(config.conflicts, conflicts_)) std::abort();  // the engine accepted this table
  for (const std::uint64_t m : kLipParamMask) lip_mask_ |= m;
  for (std::size_t p = 0; p < kParamCount; ++p)
    psi_unit_[p] = conflicts_[p] != 0 ? unit_step(std::min(config.dmin_onset[p], config.dmin_offset[p])) : 0.0;
  violations_.reserve(32);
  // The face starts at rest: tick 0 steps from all zeros.
  previous_.tick = -1;
  previous_.frame.tick = -1;
  have_previous_ = true;
}

void InvariantChecker::fail(Tick k, std::string what) {
  ++violation_count_;
  if (violations_.size() < 32) violations_.push_back({k, std::move(what)});
}

void InvariantChecker::on_movement(const MovementSpec& m) {
  const std::size_t c = index(m.channel);
  if (live_count_[c] == kLivePerChannel) {  // the oldest is long over unless the plan is broken
    live_first_[c] = (live_first_[c] + 1) % kLivePerChannel;
    --live_count_[c];
  }
  Live& l = live_[c][(live_first_[c] + live_count_[c]) % kLivePerChannel];
  l.start = m.start;
  l.until = m.end + std::max(m.onset, m.offset) + 1;
  l.unit = unit_step(std::min(m.onset, m.offset));
  ++live_count_[c];
}

// The fastest curve of channel c that may drive the step into tick k.
double InvariantChecker::channel_unit(std::size_t c, Tick k) {
  while (live_count_[c] > 0 && live_[c][live_first_[c]].until < k) {
    // Movements of one channel start in order and end in order (paper §5.2):
    // the oldest is the first to be over.
    live_first_[c] = (live_first_[c] + 1) % kLivePerChannel;
    --live_count_[c];
  }
  double u = 0;
  for (std::size_t i = 0; i < live_count_[c]; ++i) {
    const Live& l = live_[c][(live_first_[c] + i) % kLivePerChannel];
    if (l.start <= k && k <= l.until) u = std::max(u, l.unit);
  }
  return u;
}

void InvariantChecker::check_ranges(const TickRecord& r) {
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const q14 lo = is_signed(p) ? -kOne : 0;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      if (r.own[c][p] < lo || r.own[c][p] > kOne) fail(r.tick, describe(r.tick, c, p, "own value out of range", r.own[c][p] / kQ14));
      if (r.resolved[c][p] < lo || r.resolved[c][p] > kOne)
        fail(r.tick, describe(r.tick, c, p, "resolved value out of range", r.resolved[c][p] / kQ14));
    }
    if (r.frame.value[p] < lo || r.frame.value[p] > kOne)
      fail(r.tick, describe(r.tick, kChannelCount, p, "frame value out of range", r.frame.value[p] / kQ14));
  }
  checks_ += kParamCount * (2 * kChannelCount + 1);
}

void InvariantChecker::check_blocks(const TickRecord& r) {
  if (!r.blocks_known) {
    fail(r.tick, "tick " + std::to_string(r.tick) + ": the head's blocks for this tick were never recorded");
    return;
  }
  const std::size_t speech = index(Channel::speech);
  std::uint64_t required = 0;  // the conflicts of what the higher channels' own curves activate
  // Graded: per parameter, the strongest conflicting activation in the
  // channels above (recomputed from their own values; the blend's lip
  // parameters left out, as for required), whose level bounds a block.
  std::array<q14, kParamCount> strongest{};
  for (std::size_t rank = 0; rank < kChannelCount; ++rank) {
    const std::size_t c = index(config_.priority[rank]);
    const std::uint64_t blocked = r.blocked[c];
    // The resolver's own masks: blocked means 0 (paper), at most the level
    // the activations above ask for (graded) and the ring's ceiling there.
    for (std::uint64_t m = blocked; m != 0; m &= m - 1) {
      const auto p = static_cast<std::size_t>(__builtin_ctzll(m));
      q14 level = 0;
      if (config_.resolution == Resolution::graded) {
        const q14 full = config_.full_activation;
        const q14 a = strongest[p];
        const q14 ratio = a >= full ? kOne : (a << 14) / full;  // a/full, Q14
        // max(1 − (a/full)², min(0.55, 3.5 · (1 − a/full))), Q8 (docs/engine.md)
        const q14 square = 255 - ((((ratio * ratio + kOne / 2) >> 14) * 255 + kOne / 2) >> 14);
        const q14 fall = (7 * 255 * (kOne - ratio) + kOne) >> 15;
        const q14 knee = fall < 140 ? fall : 140;
        const q14 q8 = p == index(Param::masseter) ? 0 : (square > knee ? square : knee);
        level = q8 == 255 ? kOne : q8 << 6;
        const q14 ring = r.ceiling[p] == 255 ? kOne : q14{r.ceiling[p]} << 6;
        if (ring > level)
          fail(r.tick, describe(r.tick, c, p, "graded ceiling above the level the higher channels ask for", ring / kQ14));
      }
      if ((r.resolved[c][p] < 0 ? -r.resolved[c][p] : r.resolved[c][p]) > level)
        fail(r.tick, describe(r.tick, c, p,
                              config_.resolution == Resolution::paper ? "blocked parameter above zero"
                                                                       : "blocked parameter above its level",
                              r.resolved[c][p] / kQ14));
    }
    // Recomputed from the channels' own values: every required block is there.
    for (std::uint64_t m = required & ~blocked; m != 0; m &= m - 1) {
      const auto p = static_cast<std::size_t>(__builtin_ctzll(m));
      fail(r.tick, describe(r.tick, c, p, "not blocked although a higher channel activates a conflicting muscle",
                            r.resolved[c][p] / kQ14));
    }
    checks_ += 2 * kParamCount;
    for (std::size_t q = 0; q < kParamCount; ++q) {
      if (conflicts_[q] == 0 || magnitude(r.own[c][q]) <= config_.threshold) continue;
      if (c == speech && ((lip_mask_ >> q) & 1u) != 0) continue;  // the blend's "needed" rule: not visible here
      required |= conflicts_[q];
      for (std::uint64_t n = conflicts_[q]; n != 0; n &= n - 1) {
        const auto p = static_cast<std::size_t>(__builtin_ctzll(n));
        strongest[p] = std::max(strongest[p], magnitude(r.own[c][q]));
      }
    }
  }
}

void InvariantChecker::check_frame_combination(const TickRecord& r) {
  std::array<q14, kParamCount> out{}, low{};
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (((r.live >> c) & 1u) == 0) continue;
    for (std::size_t p = 0; p < kParamCount; ++p) {
      out[p] = std::max<q14>(out[p], r.resolved[c][p]);
      low[p] = std::min<q14>(low[p], r.resolved[c][p]);
    }
  }
  // Muscles: the max; signed: the largest positive plus the most negative
  // value (the largest magnitude where the channels agree in sign).
  for (std::size_t p = kMuscleParamCount; p < kParamCount; ++p) out[p] = std::clamp<q14>(out[p] + low[p], -kOne, kOne);
  if (config_.vor) {  // the eyes turned back by the frame's head (eye pitch 30° a unit, head pitch 40°)
    const std::size_t ey = index(Param::eye_yaw), ep = index(Param::eye_pitch);
    out[ey] = std::clamp<q14>(out[ey] - out[index(Param::head_yaw)], -kOne, kOne);
    out[ep] = std::clamp<q14>(out[ep] - out[index(Param::head_pitch)] * 4 / 3, -kOne, kOne);
  }
  for (std::size_t p = 0; p < kParamCount; ++p) {
    if (out[p] != r.frame.value[p]) {
      fail(r.tick, describe(r.tick, kChannelCount, p, "frame is not the max of the resolved channels",
                            r.frame.value[p] / kQ14, out[p] / kQ14));
    }
  }
  checks_ += kParamCount;
}

void InvariantChecker::check_steps(const TickRecord& r) {
  const std::size_t speech = index(Channel::speech);
  std::array<double, kParamCount> frame_bound{}, negative_bound{};
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const double u = channel_unit(c, r.tick);
    for (std::size_t p = 0; p < kParamCount; ++p) {
      double bound = (is_signed(p) ? 1.5 : 1.0) * u;
      bound = std::max(bound, psi_unit_[p]);
      if (c == speech && ((lip_mask_ >> p) & 1u) != 0) bound = std::max(bound, kLipStepPerTick);
      // The frame's signed value is the largest positive plus the most
      // negative channel value: it moves at most as fast as the fastest
      // positive and the fastest negative channel together.
      const bool negative = r.resolved[c][p] < 0 || previous_.resolved[c][p] < 0;
      if (is_signed(p) && negative) negative_bound[p] = std::max(negative_bound[p], bound);
      else frame_bound[p] = std::max(frame_bound[p], bound);
      const int step = std::abs(r.resolved[c][p] - previous_.resolved[c][p]);
      const double limit = bound * (1 + kToleranceRelative) * kQ14 + kToleranceLsb;
      if (step > limit)
        fail(r.tick, describe(r.tick, c, p, "step larger than its curves allow", step / kQ14, bound));
    }
  }
  std::array<double, kParamCount> reflex{};  // the eyes also move with the head where the engine counter-rotates them
  if (config_.vor) {
    reflex[index(Param::eye_yaw)] = frame_bound[index(Param::head_yaw)] + negative_bound[index(Param::head_yaw)];
    reflex[index(Param::eye_pitch)] = (frame_bound[index(Param::head_pitch)] + negative_bound[index(Param::head_pitch)]) * 4 / 3;
  }
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const int step = std::abs(r.frame.value[p] - previous_.frame.value[p]);
    const double bound = frame_bound[p] + negative_bound[p] + reflex[p];
    const double limit = bound * (1 + kToleranceRelative) * kQ14 + kToleranceLsb;
    if (step > limit) fail(r.tick, describe(r.tick, kChannelCount, p, "step larger than its curves allow", step / kQ14, bound));
    const bool lip = ((lip_mask_ >> p) & 1u) != 0;
    const double lip_limit = kLipStepPerTick * kQ14 + kToleranceLsb;
    if (lip && step > lip_limit)
      fail(r.tick, describe(r.tick, kChannelCount, p, "lip step larger than 0.2", step / kQ14, kLipStepPerTick));
    StepStats& s = steps_[static_cast<std::size_t>(class_of(p))];
    s.max_step = std::max(s.max_step, step / kQ14);
    if (step > kToleranceLsb && bound > 0) {
      const double ratio = step / kQ14 / bound;
      if (ratio > s.max_ratio) {
        s.max_ratio = ratio;
        s.at = r.tick;
      }
    }
  }
  checks_ += kParamCount * (kChannelCount + 2);
}

bool InvariantChecker::check(const TickRecord& r) {
  const std::uint64_t before = violation_count_;
  if (have_previous_ && r.tick != previous_.tick + 1)
    fail(r.tick, "tick " + std::to_string(r.tick) + " emitted after tick " + std::to_string(previous_.tick));
  if (r.frame.tick != r.tick) fail(r.tick, "tick " + std::to_string(r.tick) + ": the frame says tick " + std::to_string(r.frame.tick));
  check_ranges(r);
  check_blocks(r);
  check_frame_combination(r);
  check_steps(r);
  checks_ += 2;
  previous_ = r;
  have_previous_ = true;
  return violation_count_ == before;
}

}  // namespace mien::soak
