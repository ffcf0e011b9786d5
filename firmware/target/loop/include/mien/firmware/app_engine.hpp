// The engine the hosted application runs (the mien CLI and everything that
// plays a script on a PC or a Linux board). The same code as every board's
// Engine<>; only the static storage differs (docs/engine.md, "Limits"):
//  * lookahead 1024 ticks: Dmin− up to 1.023 s at 1000 Hz (10.23 s at
//    100 Hz), so every accepted tick rate (10–1000 Hz) works with the
//    default Dmin and with user settings up to that bound;
//  * 128 phoneme segments: the segments within the dominance radius (≈0.42 s
//    each side) of the ticks between the emitted one and the lookahead head,
//    at espeak-ng's fastest rate (450 words a minute, ≈ 30 segments a
//    second) and the longest lookahead;
//  * movements per channel and ring frames as the defaults.
// About 131 KiB on the host (134,480 B; 31 KiB of it the graded resolver's head rows, which
// the Cortex-M4 build has none of): allocate it, don't put it on a stack.
#pragma once
#include <cstddef>

#include "mien/engine/engine.hpp"

namespace mien::firmware {

inline constexpr std::size_t kAppLookaheadCapacity = 1024;
inline constexpr std::size_t kAppSegmentCapacity = 128;
using AppEngine = Engine<kDefaultSlotsPerChannel, kAppLookaheadCapacity, kDefaultRingFrames, kAppSegmentCapacity>;

}  // namespace mien::firmware
