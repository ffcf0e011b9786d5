// Float reference of the lip channel (paper-notes §4): Cohen–Massaro
// dominance, D = α·exp(−θ·τ^c), F = ΣD·T/ΣD, with mien's two definitions:
// D = 0 where exp(−θ·τ^c) < 2^−12, and only the utterance containing t.
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "mien/engine/lips.hpp"

namespace mien::reference {

// Lip parameter values at tick t (hz ticks/s); false outside every utterance.
inline bool lips(const VisemeTable& table, const std::vector<LipSegment>& segments, int hz, Tick t,
                 std::array<double, kLipParamCount>& out) {
  const double q8 = 256.0 * hz;
  const double ts = t / static_cast<double>(hz);
  const LipSegment* inside = nullptr;
  for (const auto& s : segments)
    if (s.start / q8 <= ts && ts < s.end / q8) inside = &s;
  if (inside == nullptr) return false;
  std::array<double, kLipParamCount> sum_d{}, sum_dt{};
  for (const auto& s : segments) {
    if (s.utterance != inside->utterance) continue;
    const VisemeShape& shape = table.viseme[static_cast<std::size_t>(s.viseme)];
    const double centre = (s.start + s.end) / 2.0 / q8;
    const double half = shape.apex_ms / 2000.0;
    const bool before = ts < centre - half;
    const double tau = before ? centre - half - ts : std::max(0.0, ts - centre - half);
    const double c = shape.exponent / 16.0;
    for (std::size_t g = 0; g < kLipParamCount; ++g) {
      const Dominance& d = shape.param[g];
      const double theta = (before ? d.rate_before : d.rate_after) / 16.0;
      const double x = theta * std::pow(tau, c);
      if (x * 1.4426950408889634 >= 12) continue;  // cut at 2^-12
      const double dom = d.magnitude / 256.0 * std::exp(-x) * (s.reduced ? 0.5 : 1.0);
      sum_d[g] += dom;
      sum_dt[g] += dom * d.target / 16384.0;
    }
  }
  for (std::size_t g = 0; g < kLipParamCount; ++g) out[g] = sum_d[g] > 0 ? sum_dt[g] / sum_d[g] : 0;
  return true;
}

}  // namespace mien::reference
