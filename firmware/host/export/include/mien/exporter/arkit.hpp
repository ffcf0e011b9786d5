// ARKit's 52 face blendshapes, computed from mien's 40 parameters.
//
// The order is ARKit's as Live Link Face writes it (EyeBlinkLeft first,
// TongueOut last); camelCase names are ARKit's (ARFaceAnchor.BlendShapeLocation),
// PascalCase names Live Link Face's. The mapping itself is data
// (mapping.hpp, docs/export.md).
#pragma once
#include <array>
#include <cstddef>
#include <string_view>

#include "mien/engine/engine.hpp"

namespace mien::exporter {

inline constexpr std::size_t kBlendshapeCount = 52;

// ARKit's camelCase name of blendshape i ("eyeBlinkLeft").
std::string_view arkit_name(std::size_t i) noexcept;
// Live Link Face's PascalCase name of blendshape i ("EyeBlinkLeft").
std::string_view livelink_name(std::size_t i) noexcept;
// Index of a camelCase name; kBlendshapeCount if there is none.
std::size_t arkit_index(std::string_view camel_case) noexcept;

// One frame in ARKit's terms. Weights in [0, 1]; angles in radians,
// positive yaw = towards the character's left, pitch = up, roll = the top
// of the head towards the character's left (right-handed, y up, the face
// looking along +z, as glTF).
struct ArkitFrame {
  double time_s = 0;  // tick / tick rate
  std::array<float, kBlendshapeCount> weight{};
  std::array<float, 3> head{};       // yaw, pitch, roll
  std::array<float, 3> left_eye{};   // yaw, pitch, roll (roll is always 0: mien has no eye roll)
  std::array<float, 3> right_eye{};  // the same angles: mien moves both eyes together
};

// frame at tick_hz (ticks per second) -> ARKit.
ArkitFrame to_arkit(const Frame& frame, int tick_hz) noexcept;

// A parameter as a real number: muscles [0, 1], eyes and head [-1, 1].
inline double param_value(const Frame& frame, Param p) noexcept {
  return frame.value[index(p)] / 16384.0;  // Q14
}

}  // namespace mien::exporter
