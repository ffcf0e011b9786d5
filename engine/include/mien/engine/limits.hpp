// The engine's limits, each stated once. The engine enforces them
// (configure, add_movement, LipChannel::add); the front-end, the board
// reader, the cue decoder and docs/engine.md ("Limits") quote these names
// instead of restating the numbers.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mien/engine/fixed.hpp"
#include "mien/engine/params.hpp"

namespace mien {

// Tick rates (ticks per second) the engine accepts: servos run at 50 Hz,
// displays refresh at up to 240 Hz; below 10 Hz the eyelids' default Dmin
// (80 ms) is less than a tick; above 1000 Hz the lip channel's influence
// radius (bounded for 1000 Hz, engine/src/lips.cpp) would not hold.
inline constexpr std::uint16_t kMinTickHz = 10;
inline constexpr std::uint16_t kMaxTickHz = 1000;

// Onset, offset, and Dmin+ (ticks): a duration's reciprocal is Q31
// (reciprocal_q31), so the ratio error is <= d / 2^31 < 5e-4 of a unit even
// at this limit.
inline constexpr Tick kMaxDurationTicks = 1 << 20;

// A movement's end (Te, exclusive) is at most this tick (12 days at 1000 Hz):
// the engine's tick arithmetic adds durations to it without overflow.
inline constexpr Tick kMaxMovementEndTick = 1 << 30;

// Speech ends before this tick (23 hours at 100 Hz): the lip channel's clock
// is Q8 ticks in int32.
inline constexpr Tick kMaxLipTick = (1 << 23) - 1;

// Dmin− (ticks) an engine with a lookahead ring of `lookahead_capacity`
// entries can honour: Ψ→ looks Dmin− ticks ahead, and the ring holds the
// emitted tick as well.
constexpr Tick max_dmin_offset_ticks(std::size_t lookahead_capacity) {
  return static_cast<Tick>(lookahead_capacity) - 1;
}

// Conflicting pairs a configuration may list: every distinct pair of the
// paper's Table 1 muscles.
inline constexpr std::size_t kMaxConflictPairs = kPaperMuscleCount * (kPaperMuscleCount - 1) / 2;

// Engine<>'s default capacities (compile-time parameters, see Engine): 5
// movements per channel held at once, lookahead for Dmin− up to 63 ticks
// (0.63 s at 100 Hz), 16 frames produced ahead, 32 phoneme segments held
// (those within the dominance radius of the ticks between emit and head:
// about a second of speech). The application's are firmware::AppEngine's.
inline constexpr std::size_t kDefaultSlotsPerChannel = 5;
inline constexpr std::size_t kDefaultLookaheadCapacity = 64;
inline constexpr std::size_t kDefaultRingFrames = 16;
inline constexpr std::size_t kDefaultSegmentCapacity = 32;

// Degrees per unit of the eye and head parameters (1.0 = this many degrees
// from straight ahead / upright): one scale for the generators, the
// simulator, the boards and every exporter. The eyes' physiological range
// is about ±45° yaw and ±35° pitch, a head turns about ±60°, nods ±40°
// and tilts ±35°; a unit is a little under that.
inline constexpr std::int32_t kEyeYawDegreesPerUnit = 40;
inline constexpr std::int32_t kEyePitchDegreesPerUnit = 30;
inline constexpr std::int32_t kHeadPitchDegreesPerUnit = 40;
inline constexpr std::int32_t kHeadYawDegreesPerUnit = 40;
inline constexpr std::int32_t kHeadRollDegreesPerUnit = 30;

// The same table by parameter: degrees per unit of an eye or head
// parameter, 0 for a muscle (a contraction, not an angle).
constexpr std::int32_t degrees_per_unit(Param p) {
  switch (p) {
    case Param::eye_yaw: return kEyeYawDegreesPerUnit;
    case Param::eye_pitch: return kEyePitchDegreesPerUnit;
    case Param::head_pitch: return kHeadPitchDegreesPerUnit;
    case Param::head_yaw: return kHeadYawDegreesPerUnit;
    case Param::head_roll: return kHeadRollDegreesPerUnit;
    default: return 0;
  }
}

}  // namespace mien
