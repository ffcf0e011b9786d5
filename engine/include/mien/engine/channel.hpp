// The six channels of facial movement (paper §2).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

namespace mien {

enum class Channel : std::uint8_t { manipulator, speech, conversational, emotion, gaze, head };
inline constexpr std::size_t kChannelCount = 6;

constexpr std::size_t index(Channel c) { return static_cast<std::size_t>(c); }

extern const char* const kChannelNames[kChannelCount];

// High to low. mien's default (paper-notes §5): visual speech above the rest.
using Priority = std::array<Channel, kChannelCount>;
inline constexpr Priority kDefaultPriority = {Channel::speech, Channel::manipulator,
                                              Channel::conversational, Channel::emotion,
                                              Channel::gaze, Channel::head};

}  // namespace mien
