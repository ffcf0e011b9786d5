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

// mien's eye and head angles are in [-1, 1]; these say what 1 is. mien does
// not fix a physical angle; these are the ranges the exporters assume: the
// eyes' comfortable range (about 30 degrees, where ARKit's eyeLook* reach 1)
// and a head turn of 45 degrees.
inline constexpr double kEyeFullScaleRad = 0.5235987755982988;   // 30 degrees
inline constexpr double kHeadFullScaleRad = 0.7853981633974483;  // 45 degrees

}  // namespace mien::exporter
