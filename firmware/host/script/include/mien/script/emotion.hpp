// Emotion displays (channel 4): the six basic emotions' intensities to
// muscle contraction levels (docs/emotion.md). Hosted: the front-end turns
// every EMOTIONDISPLAY into one emotion-channel movement with these targets.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "mien/engine/params.hpp"

namespace mien::script {

enum class Emotion : std::uint8_t { happiness, sadness, surprise, fear, anger, disgust };
inline constexpr std::size_t kEmotionCount = 6;
// Lower-case names in Emotion's order.
extern const char* const kEmotionNames[kEmotionCount];

// Case-insensitive ("Happiness", "happiness", "HAPPINESS").
std::optional<Emotion> emotion_by_name(std::string_view name);

// Intensities in [0, 1], indexed by Emotion; 0 for an emotion not shown.
using EmotionIntensities = std::array<double, kEmotionCount>;

// The display's target for every parameter, each in [0, 1] (eye and head
// parameters 0).
std::array<double, kParamCount> emotion_targets(const EmotionIntensities& intensities);

}  // namespace mien::script
