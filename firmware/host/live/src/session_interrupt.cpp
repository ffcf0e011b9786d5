// The interrupt's speech cut (docs/live.md, "interrupt"): the lips fall
// from what the output shows when the interrupt arrives, instead of
// playing out what the engine already holds (the lookahead and the lip
// window, ≈ 0.8 s at 100 Hz).
#include <algorithm>
#include <cmath>

#include "mien/live/session.hpp"

namespace mien::live {

Tick interrupt_fall_ticks(std::uint16_t hz) {
  return std::max<Tick>(7, static_cast<Tick>(std::lround(hz * 0.1)));
}

void add_cut_ticks(Json& e, Tick cut, std::uint16_t hz) {
  e["cut_tick"] = cut;
  e["rest_tick"] = cut + interrupt_fall_ticks(hz);
}

// The cut starts at `at` − the lookahead: the first tick the engine may not
// have emitted when the interrupt reaches it (it is placed at `at`, no
// earlier than the head), so a live session and its replay cut at the
// same tick. Frames before it are in the runner's ring or shown (the ring
// and the hand-over: 3 ticks at 100 Hz). The segments starting from the
// lip window of `at` + 1 on, which cancel_from removes, are left out of the
// cut: speech that follows the interrupt starts there.
Tick Session::cut_speech(std::uint32_t first_tag, Tick at, std::uint32_t tag) {
  const Tick from = std::max<Tick>(0, at - options_.lookahead_ticks);
  const std::int64_t from8 = static_cast<std::int64_t>(from) * 256;
  // A request kept (after=) that still speaks at the cut keeps its speech:
  // cancel_from's path then closes the dropped speech with a rest instead.
  for (const auto& [segment, t] : segments_)
    if (t < first_tag && segment.end > from8) return -1;
  firmware::LiveItem item;
  item.kind = firmware::LiveItem::Kind::cut;
  item.tag = tag;
  item.cut.from = from;
  item.cut.fall = interrupt_fall_ticks(options_.engine.tick_hz);
  item.cut.keep_from = static_cast<std::int32_t>(static_cast<std::int64_t>(at) * 256 + lip_radius_q8_ + 256);
  outbox_.push_back(item);
  return from;
}

// The speech from speech_at8 on (Q8 ticks: beyond the lip window of `at`)
// dropped: what plays before it is cut at the interrupt's tick − the
// lookahead (cut_speech), or, when a request kept by after= still speaks,
// closed with a rest. Returns the cut's tick (−1: no cut).
Tick Session::drop_speech(std::uint32_t first_tag, Tick at, std::uint32_t tag, std::int64_t speech_at8) {
  const Tick cut_from = cut_speech(first_tag, at, tag);  // before the segments it looks at are dropped
  const bool cut = std::any_of(segments_.begin(), segments_.end(),
                               [&](const auto& s) { return s.second >= first_tag && s.first.start >= speech_at8; });
  std::erase_if(segments_, [&](const auto& s) { return s.second >= first_tag && s.first.start >= speech_at8; });
  if (!segments_.empty()) speech_end_q8_ = segments_.back().first.end;
  else if (speech_end_q8_ > speech_at8) speech_end_q8_ = static_cast<std::int32_t>(speech_at8);
  if (cut_from >= 0) {
    // The engine drops every segment starting before speech_at8: speech
    // that follows starts after them (and after the end of the last one
    // it may hold, for the order of its lip store until the drop and the
    // plan source's order for good). They stay listed until shown, so a
    // later interrupt still knows that end.
    speech_end_q8_ = std::max(static_cast<std::int32_t>(speech_at8), segments_.empty() ? 0 : segments_.back().first.end);
  } else if (cut && !segments_.empty()) {
    // Speech cut mid-run: a rest after it, so the lips close through the
    // dominance model instead of dropping at the run's end.
    firmware::LiveItem rest;
    rest.kind = firmware::LiveItem::Kind::segment;
    rest.tag = tag;
    rest.segment.start = speech_end_q8_;
    rest.segment.end = speech_end_q8_ + 256 * std::max(1, options_.engine.tick_hz * 3 / 10);
    rest.segment.viseme = Viseme::sil;
    outbox_.push_back(rest);
    segments_.push_back({rest.segment, tag});
    speech_end_q8_ = rest.segment.end;
    busy_until_ = std::max(busy_until_, (speech_end_q8_ + 255) / 256);
  }
  // Where speech from rest may start again (EngineCore::segment_admissible):
  // after a cut, its keep_from (past the fall; what it drops lies before);
  // else the lip radius after the last segment left.
  // Its lips block nothing from (speech_lead): after a cut, at + 1, the
  // first head whose lip window reaches keep_from (= speech_at8), where the
  // engine drops the cut segments before it marks the head; else the quiet point.
  if (cut_from >= 0) {
    resume_cut_at_ = at;
    quiet_q8_ = speech_at8;
    blocks_q8_ = std::min(blocks_q8_, static_cast<std::int64_t>(at + 1) * 256);
  } else if (!segments_.empty()) {
    quiet_q8_ = static_cast<std::int64_t>(segments_.back().first.end) + lip_radius_q8_;
    blocks_q8_ = quiet_q8_;
  }
  return cut_from;
}

}  // namespace mien::live
