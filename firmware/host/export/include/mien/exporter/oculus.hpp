// Oculus / Meta Lipsync's 15 visemes (sil PP FF TH DD kk CH SS nn RR aa E
// ih oh ou), per frame, from the mouth the engine produced.
//
// Each viseme's weight says how close the frame's five lip parameters
// (funneler, pressor, masseter, depressor labii, levator labii superioris;
// left and right averaged) are to that viseme's target in the engine's own
// viseme table (kDefaultVisemes): w_v = exp(-d_v^2 / kOculusSpread), then
// normalised to sum 1. The weights follow mien's coarticulation (a
// bilabial's closure, a vowel's jaw) instead of the phoneme labels, so a
// game engine's lip sync matches the face mien rendered.
#pragma once
#include <array>
#include <string_view>

#include "mien/engine/engine.hpp"

namespace mien::exporter {

inline constexpr std::size_t kOculusVisemeCount = 15;
// Squared distance (in parameter units) at which a viseme's weight is 1/e
// of a perfect match: small enough that the nearest viseme dominates.
inline constexpr double kOculusSpread = 0.004;

std::string_view oculus_viseme_name(std::size_t i) noexcept;  // "sil", "PP", ... "ou"

using OculusWeights = std::array<float, kOculusVisemeCount>;
OculusWeights oculus_visemes(const Frame& frame) noexcept;

}  // namespace mien::exporter
