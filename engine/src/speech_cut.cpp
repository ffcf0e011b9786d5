// The speech cut (barge-in): EngineCore::cut_speech and its two steps
// around the head's marking (engine.hpp says what a cut does).
//
// Determinism. Whether the head is at from, beyond it, or short of it when
// the cut arrives, every tick from `from` on gets the same lips: ticks the
// head has evaluated are rewritten with the rule the head applies to the
// ticks after it (the fall alone until the cut segments are dropped, then
// the fall and the segments kept, by max), and the level comes from the
// lookahead ring's entry at from − 1, final once the head is past it. The
// blocks the head marks are the blend's as evaluated, cut speech and all,
// until the drop: those already marked could not be marked again.
#include "mien/engine/engine.hpp"
#include "piece.hpp"

namespace mien {

Status EngineCore::cut_speech(const SpeechCut& cut) {
  if (!configured_ || rehearsed_) return Status::not_configured;
  if (cut.from < 0 || cut.fall < 1 || cut.fall > kMaxDurationTicks) return Status::invalid_movement;
  if (cut.from < next_emit_tick() || cut.keep_from <= lip_horizon()) return Status::late_movement;
  cut_.from = cut.from;
  cut_.fall = cut.fall;
  cut_.recip = reciprocal_q31(cut.fall);
  cut_.keep_from = cut.keep_from;
  cut_.dropped = false;  // keep_from is past the lip window: nothing kept is held yet
  cut_.resumable = true;
  cut_.drop_head = kNone;
  cut_.active = true;
  cut_.level_known = false;
  // Quiet from the fall's end and keep_from on: the segments held or to
  // come before keep_from are dropped, and none held starts after it
  // (keep_from > lip_horizon()).
  quiet8_ = static_cast<std::int64_t>(cut.from + cut.fall) * 256;
  if (cut.keep_from > quiet8_) quiet8_ = cut.keep_from;
  if (cut.from > head_) return Status::ok;  // the level is taken when the head gets there
  // from − 1 is evaluated (or before tick 0: the lips were at rest) and, at
  // or after next_emit_tick() − 1 >= head − lookahead − 1, still in the ring.
  cut_.level = cut.from > 0 ? lookahead_at(cut.from - 1).lips : LipValues{};
  cut_.level_known = true;
  for (Tick t = cut.from; t < head_; ++t) cut_after_head(t, lookahead_at(t));
  return Status::ok;
}

void EngineCore::cut_before_head(Tick h) {
  if (!cut_.dropped && static_cast<std::int64_t>(lip_time(h)) + lips_.radius() >= cut_.keep_from) {
    // Every cut segment (start < keep_from <= this window) is held by now
    // and none kept is blended with them: the cut ones go before h is evaluated.
    lips_.drop_before(cut_.keep_from);
    cut_.dropped = true;
    cut_.drop_head = h;
  }
  if (!cut_.level_known && h == cut_.from) {
    cut_.level = h > 0 ? lookahead_at(h - 1).lips : LipValues{};
    cut_.level_known = true;
  }
}

void EngineCore::cut_after_head(Tick h, LookaheadEntry& entry) {
  if (h < cut_.from) return;
  const Tick x = h - cut_.from + 1;  // the fall's first value is one tick on from the level
  const bool fallen = x >= cut_.fall;  // (1 + h)·2^−1 − 1 <= 0 for h <= 1: at rest
  const q14 factor = fallen ? 0 : engine_src::fall_factor(x, cut_.fall, cut_.recip);  // 2^(−x/Dr), Q14
  bool falling = false;
  for (std::size_t g = 0; g < kLipParamCount; ++g) {
    q14 v = fallen ? 0 : mul_q14(kOne + cut_.level[g], factor) - kOne;
    if (v < 0) v = 0;
    falling = falling || v > 0;
    const q14_storage f = static_cast<q14_storage>(v);
    entry.lips[g] = cut_.dropped ? (entry.lips[g] > f ? entry.lips[g] : f) : f;
  }
  entry.speaking = (cut_.dropped && entry.speaking) || falling;
  if (cut_.dropped && fallen) cut_.active = false;
}

}  // namespace mien
