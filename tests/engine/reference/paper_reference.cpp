#include "paper_reference.hpp"

#include <cmath>

namespace mien::reference {
namespace {

constexpr double kLn2 = 0.69314718055994530942;

// Value of the movement's own atomic curve (paper-notes §2).
double atomic(const Movement& m, std::size_t p, double t) {
  const double pv = m.pv[p];
  if (t <= m.ts || t >= m.te) return 0;
  if (t < m.ts + m.onset) return pv * phi_plus(t - m.ts, m.onset);
  if (t <= m.te - m.offset) return pv;
  return pv * phi_minus(t - (m.te - m.offset), m.offset);
}

// The combined curve of movements[0..i] at t (paper-notes §3), recursively.
double combined(const std::vector<Movement>& ms, std::size_t i, std::size_t p, double t) {
  const Movement& m2 = ms[i];
  if (i == 0) return atomic(m2, p, t);
  const Movement& m1 = ms[i - 1];
  if (t <= m2.ts) return combined(ms, i - 1, p, t);
  if (!(m1.ts < m2.ts && m2.ts < m1.te)) return atomic(m2, p, t);  // no overlap: they follow each other
  if (t >= m2.te) return 0;

  const double h = combined(ms, i - 1, p, m2.ts);
  const double pv = m2.pv[p];
  const double release = m2.te - m2.offset;
  // The transition T(t) toward PV and the time ξ it takes.
  auto before_release = [&](double tt) {
    double xi, value;
    if (h < pv) {  // rise: T = h + φ+(t − Ts2, Do2)
      xi = m2.onset == 0 ? 0 : m2.onset * std::log2(1 + pv - h);
      value = m2.onset == 0 ? pv : h + phi_plus(tt - m2.ts, m2.onset);
    } else {  // fall: T = PV + φ−(t − Ts2 + x0, Dr1)
      const double dr1 = m1.offset;
      xi = dr1 * std::log2(1 + h - pv);
      const double x0 = dr1 * (1 - std::log2(1 + h - pv));
      value = dr1 == 0 ? pv : pv + phi_minus(tt - m2.ts + x0, dr1);
    }
    if (tt < m2.ts + xi) return value;
    if (tt <= m2.ts + m2.onset) return pv;
    return atomic(m2, p, tt);  // = PV on the apex
  };
  if (t <= release) return before_release(t);
  // Release from wherever the curve is at Te2 − Dr2 (PV unless a long fall
  // has not arrived: paper-notes §3, the incomplete-fall case).
  return before_release(release) * phi_minus(t - release, m2.offset);
}

}  // namespace

double phi_plus(double x, double d) { return d == 0 ? 1.0 : std::exp(kLn2 / d * x) - 1; }
double phi_minus(double x, double d) { return d == 0 ? 0.0 : std::exp(kLn2 - kLn2 / d * x) - 1; }

double channel_curve(const std::vector<Movement>& ms, std::size_t p, double t) {
  // The piece of the last movement started at or before t decides.
  std::size_t i = ms.size();
  while (i > 0 && ms[i - 1].ts > t) --i;
  if (i == 0) return 0;
  return combined(ms, i - 1, p, t);
}

Frames run(const EngineConfig& config, const std::vector<MovementSpec>& plan, Tick last_tick, double threshold_shift) {
  const double hz = config.tick_hz;
  std::array<std::vector<Movement>, kChannelCount> channels;
  for (const MovementSpec& s : plan) {
    Movement m{s.start / hz, s.end / hz, s.onset / hz, s.offset / hz, {}};
    for (std::size_t p = 0; p < kParamCount; ++p) m.pv[p] = s.target[p] / 16384.0;
    channels[index(s.channel)].push_back(m);
  }
  // Conflicts from the table's pairs, same side only between paired muscles.
  std::array<std::array<bool, kParamCount>, kParamCount> conflict{};
  for (std::size_t i = 0; i < config.conflicts.count; ++i) {
    const MusclePair pair = config.conflicts.pairs[i];
    for (std::size_t p = 0; p < kMuscleParamCount; ++p)
      for (std::size_t q = 0; q < kMuscleParamCount; ++q) {
        const ParamInfo& a = kParamInfo[p];
        const ParamInfo& b = kParamInfo[q];
        const bool names = (a.muscle == pair.a && b.muscle == pair.b) || (a.muscle == pair.b && b.muscle == pair.a);
        const bool sides = a.side == Side::none || b.side == Side::none || a.side == b.side;
        if (names && sides) conflict[p][q] = true;
      }
  }
  Tick max_dmin = 0;
  for (const Tick d : config.dmin_offset) max_dmin = d > max_dmin ? d : max_dmin;
  const Tick horizon = last_tick + max_dmin + 1;
  const double eps = config.threshold / 16384.0 + threshold_shift;
  std::vector<std::array<std::array<double, kParamCount>, kChannelCount>> curve(static_cast<std::size_t>(horizon) + 1);
  std::vector<std::array<std::array<bool, kParamCount>, kChannelCount>> blocked(curve.size());
  for (Tick k = 0; k <= horizon; ++k) {
    auto& f = curve[static_cast<std::size_t>(k)];
    for (std::size_t c = 0; c < kChannelCount; ++c)
      for (std::size_t p = 0; p < kParamCount; ++p) f[c][p] = channel_curve(channels[c], p, k / hz);
    for (std::size_t r = 0; r < kChannelCount; ++r) {
      const std::size_t c = index(config.priority[r]);
      for (std::size_t p = 0; p < kParamCount; ++p) {
        bool b = false;
        for (std::size_t r2 = 0; r2 < r && !b; ++r2) {
          const std::size_t c2 = index(config.priority[r2]);
          for (std::size_t q = 0; q < kParamCount && !b; ++q) b = conflict[p][q] && std::fabs(f[c2][q]) > eps;
        }
        blocked[static_cast<std::size_t>(k)][c][p] = b;
      }
    }
  }
  Frames out;
  out.value.resize(static_cast<std::size_t>(last_tick) + 1);
  for (Tick k = 0; k <= last_tick; ++k) {
    const double t = k / hz;
    for (std::size_t p = 0; p < kParamCount; ++p) {
      double highest = 0, lowest = 0;
      for (std::size_t r = 0; r < kChannelCount; ++r) {
        const std::size_t c = index(config.priority[r]);
        double a = 0;
        if (!blocked[static_cast<std::size_t>(k)][c][p]) {
          const double dmin_on = config.dmin_onset[p] / hz;
          const double dmin_off = config.dmin_offset[p] / hz;
          double psi = 1;
          for (Tick j = k - 1; j >= 0 && (k - j) / hz < dmin_on; --j)
            if (blocked[static_cast<std::size_t>(j)][c][p]) {
              psi = std::min(psi, phi_plus(t - j / hz, dmin_on));  // Ψ←
              break;
            }
          for (Tick j = k + 1; j <= horizon && (j - k) / hz < dmin_off; ++j)
            if (blocked[static_cast<std::size_t>(j)][c][p]) {
              psi = std::min(psi, phi_minus(dmin_off - (j / hz - t), dmin_off));  // Ψ→
              break;
            }
          const double v = curve[static_cast<std::size_t>(k)][c][p];
          a = v < 0 ? -std::min(-v, psi) : std::min(v, psi);
        }
        highest = std::max(highest, a);  // signed: the largest positive plus the most negative value
        lowest = std::min(lowest, a);
      }
      out.value[static_cast<std::size_t>(k)][p] = is_signed(p) ? highest + lowest : highest;
    }
  }
  return out;
}

}  // namespace mien::reference
