#include <string>

#include "mien/speech/segment.hpp"

namespace mien::speech {

std::string viseme_label(const Segment& s) {
  std::string out(viseme_name(s.viseme));
  if (s.second_half) {
    out += '+';
    out += viseme_name(*s.second_half);
  }
  return out;
}

void resolve_neighbours(std::span<Segment> segments, std::span<const PhoneKind> kinds) {
  const std::size_t n = segments.size();
  auto needs = [&](std::size_t i) { return i < kinds.size() && kinds[i] == PhoneKind::neighbour; };
  for (std::size_t i = 0; i < n; ++i) {
    if (!needs(i)) continue;
    Segment& s = segments[i];
    s.borrowed = true;
    s.second_half.reset();
    s.reduced = false;
    // Following sound, looking through other neighbour-shaped segments.
    std::size_t j = i + 1;
    while (j < n && needs(j)) ++j;
    if (j < n && !segments[j].is_pause()) {
      s.viseme = segments[j].viseme;
      continue;
    }
    // Else the previous sound (already resolved if it was neighbour-shaped).
    if (i > 0 && !segments[i - 1].is_pause()) {
      const Segment& p = segments[i - 1];
      s.viseme = p.second_half ? *p.second_half : p.viseme;
      continue;
    }
    s.viseme = Viseme::sil;
  }
}

double add_silence_bounds(std::vector<Segment>& segments, double lead_s, double tail_s) {
  double shift = 0.0;
  auto make_sil = [](double a, double b) {
    Segment s;
    s.start_s = a;
    s.end_s = b;
    s.phoneme = "_";
    s.ipa = "_";
    s.viseme = Viseme::sil;
    return s;
  };
  if (segments.empty()) {
    if (lead_s + tail_s > 0.0) segments.push_back(make_sil(0.0, lead_s + tail_s));
    return 0.0;
  }
  if (!segments.front().is_pause() && lead_s > 0.0) {
    shift = lead_s;
    const double t0 = segments.front().start_s;
    for (Segment& s : segments) {
      s.start_s += shift;
      s.end_s += shift;
    }
    segments.insert(segments.begin(), make_sil(t0, t0 + shift));
  }
  if (!segments.back().is_pause() && tail_s > 0.0) {
    const double t = segments.back().end_s;
    segments.push_back(make_sil(t, t + tail_s));
  }
  return shift;
}

}  // namespace mien::speech
