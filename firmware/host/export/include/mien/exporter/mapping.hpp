// The mapping from mien's parameters to ARKit blendshapes, as data.
//
// Each blendshape is the clamped weighted sum of up to three parameters
// (Combine::sum) or the smallest of two (Combine::min, for the corrective
// mouthClose: lips together while the jaw is open), or it is unmapped,
// with the reason. docs/export.md prints this table; a test checks that
// the two agree.
#pragma once
#include <array>
#include <cstdint>
#include <string_view>

#include "mien/engine/params.hpp"
#include "mien/exporter/arkit.hpp"

namespace mien::exporter {

enum class Combine : std::uint8_t { unmapped, sum, min };

struct Term {
  Param param;
  float weight;  // applied to the parameter's value (muscles [0, 1], angles [-1, 1])
};

struct BlendshapeMapping {
  std::string_view arkit;      // camelCase, ARKit order
  std::string_view livelink;   // PascalCase
  std::string_view facs;       // the FACS action unit(s) the shape stands for ("AU45")
  Combine combine;
  std::array<Term, 3> terms;   // the first `term_count` are used
  std::uint8_t term_count;
  std::string_view note;       // why it is mapped this way, or why it is not mapped
};

extern const std::array<BlendshapeMapping, kBlendshapeCount> kArkitMapping;

// mien's eye and head angles are in [-1, 1]; what 1 is, per parameter, is
// the one table in mien/engine/limits.hpp (the generators, the simulator
// and the boards use it too), here in radians.
inline constexpr double kRadiansPerDegree = 0.017453292519943295;
inline constexpr double kEyeYawFullScaleRad = kEyeYawDegreesPerUnit * kRadiansPerDegree;
inline constexpr double kEyePitchFullScaleRad = kEyePitchDegreesPerUnit * kRadiansPerDegree;
inline constexpr double kHeadYawFullScaleRad = kHeadYawDegreesPerUnit * kRadiansPerDegree;
inline constexpr double kHeadPitchFullScaleRad = kHeadPitchDegreesPerUnit * kRadiansPerDegree;
inline constexpr double kHeadRollFullScaleRad = kHeadRollDegreesPerUnit * kRadiansPerDegree;

}  // namespace mien::exporter
