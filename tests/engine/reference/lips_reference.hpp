// Float reference of the lip channel (paper-notes §4, mien's definitions in
// engine/include/mien/engine/lips.hpp and docs/speech.md): Cohen–Massaro
// dominance D = α·(exp(−θ·τ^c) − 2^−12)⁺ over the apex interval (Da, or the
// hold of a long segment), the rest face's dominance by depth into a run of
// contiguous segments, F = ΣD·T / (D_rest + ΣD). Written from the
// definitions, in double, over every segment: none of the engine's
// shortcuts (reaches, retirement, the exp2 table, Q formats).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "mien/engine/lips.hpp"

namespace mien::reference {

inline double soft_dominance(double alpha, double x) { return alpha * std::max(0.0, std::exp(-x) - std::exp2(-12.0)); }

// Lip parameter values at tick t (hz ticks/s); false where no segment has
// any dominance (all 0 then).
inline bool lips(const VisemeTable& table, const std::vector<LipSegment>& segments, int hz, Tick t,
                 std::array<double, kLipParamCount>& out, std::array<bool, kLipParamCount>* needed = nullptr) {
  const double q8 = 256.0 * hz;
  const double ts = t / static_cast<double>(hz);
  out.fill(0);
  if (needed != nullptr) needed->fill(false);
  // Depth into the run of contiguous segments containing t.
  double depth = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (!(segments[i].start / q8 <= ts && ts < segments[i].end / q8)) continue;
    std::size_t first = i, last = i;
    while (first > 0 && segments[first - 1].end == segments[first].start) --first;
    while (last + 1 < segments.size() && segments[last + 1].start == segments[last].end) ++last;
    depth = std::min(ts - segments[first].start / q8, segments[last].end / q8 - ts);
  }
  const double rest = soft_dominance(table.rest_magnitude / 256.0, table.rest_rate / 16.0 * depth);
  const double margin = table.hold_margin_ms / 1000.0;
  std::array<double, kLipParamCount> sum_d{}, sum_dt{}, sum_need{};
  bool any = false;
  for (const auto& s : segments) {
    const VisemeShape& shape = table.viseme[static_cast<std::size_t>(s.viseme)];
    const double start = s.start / q8, end = s.end / q8, centre = (start + end) / 2;
    const double half = std::max(shape.apex_ms / 2000.0, (end - start) / 2 - margin);
    const bool before = ts < centre - half;
    const double tau = before ? centre - half - ts : std::max(0.0, ts - centre - half);
    const double c = shape.exponent / 16.0;
    for (std::size_t g = 0; g < kLipParamCount; ++g) {
      const Dominance& d = shape.param[g];
      const double theta = (before ? d.rate_before : d.rate_after) / 16.0;
      const double dom = soft_dominance(d.magnitude / 256.0, theta * std::pow(tau, c)) * (s.reduced ? 0.5 : 1.0);
      if (dom <= 0) continue;
      any = true;
      sum_d[g] += dom;
      sum_dt[g] += dom * d.target / 16384.0;
      if (d.target >= 1638) sum_need[g] += dom;  // uses g: target >= 0.1
    }
  }
  if (!any) return false;
  for (std::size_t g = 0; g < kLipParamCount; ++g) {
    out[g] = sum_dt[g] / (sum_d[g] + rest);
    if (needed != nullptr) (*needed)[g] = 2 * sum_need[g] > sum_d[g] + rest;
  }
  return true;
}

}  // namespace mien::reference
