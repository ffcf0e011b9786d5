// The utterances on the script's timeline, and the lip channel's segments
// in Q8 ticks (1/256 tick) built from their phoneme segments in seconds.
#include <algorithm>
#include <cmath>
#include <string>

#include "mien/compose/detail/speech_parts.hpp"

namespace mien::compose::detail {

std::vector<Diagnostic> place_on_timeline(std::vector<PendingUtterance>& pending, double tick_hz) {
  std::vector<Diagnostic> errors;
  // Time order; utterances may follow each other but not overlap.
  std::stable_sort(pending.begin(), pending.end(), [](const PendingUtterance& a, const PendingUtterance& b) {
    return a.offset + a.segments.front().start_s < b.offset + b.segments.front().start_s;
  });
  for (std::size_t i = 1; i < pending.size(); ++i) {
    const PendingUtterance& a = pending[i - 1];
    const PendingUtterance& b = pending[i];
    const double a_end = a.offset + a.segments.back().end_s;
    const double b_start = b.offset + b.segments.front().start_s;
    if (b_start < a_end - 1e-9)
      errors.push_back({b.spec->at,
                        "this utterance (from " + std::to_string(b_start) + " s) overlaps the one at line " +
                            std::to_string(a.spec->at.line) + ", which lasts until " + std::to_string(a_end) +
                            " s; start it later"});
  }
  if (pending.size() > 0xFFFF) errors.push_back({{1, 1}, "more than 65535 utterances"});
  if (!errors.empty()) return errors;
  if (!pending.empty() && (pending.back().offset + pending.back().segments.back().end_s) * tick_hz >= kMaxLipTick) {
    errors.push_back({pending.back().spec->at,
                      "speech must end within " + std::to_string(kMaxLipTick / static_cast<int>(tick_hz)) +
                          " s at this tick rate (the lip channel's clock)"});
  }
  return errors;
}

ResolvedUtterance to_script_time(const PendingUtterance& p) {
  ResolvedUtterance r{p.spec, p.segments, p.words, p.textgrid_words};
  for (auto& w : r.words) w.start_s = std::max(0.0, w.start_s + p.offset);
  for (auto& w : r.textgrid_words) {
    w.start_s = std::max(0.0, w.start_s + p.offset);
    w.end_s = std::max(0.0, w.end_s + p.offset);
  }
  for (auto& s : r.segments) {
    s.start_s = std::max(0.0, s.start_s + p.offset);
    s.end_s = std::max(0.0, s.end_s + p.offset);
  }
  // A lead-in silence added before time 0 is cut there; what is left of it
  // may be nothing.
  std::erase_if(r.segments, [](const speech::Segment& s) { return s.end_s <= s.start_s; });
  return r;
}

void append_lip_segments(const std::vector<speech::Segment>& segments, std::uint16_t utterance, double tick_hz,
                         std::vector<LipSegment>& out) {
  const auto q8 = [&](double s) { return static_cast<std::int32_t>(std::llround(std::max(0.0, s) * tick_hz * 256)); };
  for (const auto& s : segments) {
    const std::int32_t a = q8(s.start_s);
    const std::int32_t b = q8(s.end_s);
    if (b <= a) continue;  // shorter than 1/256 tick, or cut at time 0
    const auto half = [&](std::int32_t from, std::int32_t to, Viseme v) {
      LipSegment ls;
      ls.start = from;
      ls.end = to;
      ls.viseme = v;
      ls.reduced = s.reduced;
      ls.utterance = utterance;
      out.push_back(ls);
    };
    if (s.second_half && b - a >= 2) {  // diphthongs: each half gets half the time
      const std::int32_t mid = a + (b - a) / 2;
      half(a, mid, s.viseme);
      half(mid, b, *s.second_half);
    } else {
      half(a, b, s.viseme);
    }
  }
}

Tick lips_at_rest_tick(std::int32_t end_q8, const VisemeTable& table, std::uint16_t tick_hz) {
  const Result<std::int32_t> radius = lip_radius(table, tick_hz);
  // A table the lip channel rejects is reported when the engine is
  // configured with it; here the segment's own end is all there is.
  const std::int64_t reach = radius.ok() ? *radius : 0;
  return static_cast<Tick>((static_cast<std::int64_t>(end_q8) + reach + 255) / 256);
}

}  // namespace mien::compose::detail
