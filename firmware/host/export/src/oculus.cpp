#include "mien/exporter/oculus.hpp"

#include <cmath>

#include "mien/exporter/arkit.hpp"

namespace mien::exporter {
namespace {

static_assert(kOculusVisemeCount == kVisemeCount, "Oculus's 15 visemes are the engine's, in the same order");

// The frame's value of each LipParam (paired muscles: the mean of both sides).
std::array<double, kLipParamCount> lip_values(const Frame& f) {
  const auto pair = [&](Param l, Param r) { return (param_value(f, l) + param_value(f, r)) / 2; };
  return {param_value(f, Param::orbicularis_oris_funneler), param_value(f, Param::orbicularis_oris_pressor),
          param_value(f, Param::masseter), pair(Param::depressor_labii_l, Param::depressor_labii_r),
          pair(Param::levator_labii_superioris_l, Param::levator_labii_superioris_r)};
}

}  // namespace

std::string_view oculus_viseme_name(std::size_t i) noexcept { return i < kVisemeCount ? kVisemeNames[i] : ""; }

OculusWeights oculus_visemes(const Frame& frame) noexcept {
  const auto x = lip_values(frame);
  std::array<double, kOculusVisemeCount> d2{};
  double best = 1e9;
  for (std::size_t v = 0; v < kOculusVisemeCount; ++v) {
    for (std::size_t p = 0; p < kLipParamCount; ++p) {
      const double t = kDefaultVisemes.viseme[v].param[p].target / 16384.0;  // Q14
      d2[v] += (x[p] - t) * (x[p] - t);
    }
    best = std::min(best, d2[v]);
  }
  // Relative to the best match, so the sum never underflows.
  double sum = 0;
  std::array<double, kOculusVisemeCount> w{};
  for (std::size_t v = 0; v < kOculusVisemeCount; ++v) {
    w[v] = std::exp(-(d2[v] - best) / kOculusSpread);
    sum += w[v];
  }
  OculusWeights out{};
  for (std::size_t v = 0; v < kOculusVisemeCount; ++v) out[v] = static_cast<float>(w[v] / sum);
  return out;
}

}  // namespace mien::exporter
