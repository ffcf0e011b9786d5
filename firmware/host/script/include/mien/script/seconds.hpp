// Times in the markup are decimal seconds. They are converted to ticks
// exactly: the text is read as a whole number of nanoseconds (no binary
// floating point), and ticks = round(ns · hz / 10^9), halves away from zero.
// So time="0.1" duration="0.905" ends in the same tick (101 at 100 Hz) as
// a follower at time="1.005" starts: no spurious one-tick overlap.
#pragma once
#include <cstdint>
#include <optional>
#include <string_view>

#include "mien/engine/fixed.hpp"

namespace mien::script {

using Nanoseconds = std::int64_t;
inline constexpr Nanoseconds kNsPerSecond = 1'000'000'000;
// The largest time read: 10^6 s (11.6 days); ns · 1000 Hz still fits int64.
inline constexpr Nanoseconds kMaxNanoseconds = 1'000'000 * kNsPerSecond;

// "1", "0.25", "-3.5", "2.", ".5", "1e-3", "15E2" with optional spaces around.
// Digits past the ninth decimal round to the nearest nanosecond. nullopt if
// the text is not such a number or its magnitude exceeds kMaxNanoseconds.
std::optional<Nanoseconds> parse_seconds(std::string_view text);

// round(ns · hz / 10^9), halves away from zero; |ns| <= kMaxNanoseconds, hz <= 1000.
std::int64_t ns_to_ticks(Nanoseconds ns, int hz);

double ns_to_seconds(Nanoseconds ns);

}  // namespace mien::script
