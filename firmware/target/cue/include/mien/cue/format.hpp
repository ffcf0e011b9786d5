// The compiled cue: a script's engine configuration and plan as a compact,
// versioned, checksummed binary, laid out byte by byte in docs/cue-format.md.
// Everything is little-endian; offsets are from the start of the file.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::cue {

inline constexpr std::uint8_t kMagic[4] = {'M', 'C', 'U', 'E'};
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 64;

// Header field offsets.
namespace header {
inline constexpr std::size_t magic = 0;             // 4 bytes "MCUE"
inline constexpr std::size_t version = 4;           // u16
inline constexpr std::size_t header_size = 6;       // u16, = kHeaderSize
inline constexpr std::size_t payload_size = 8;      // u32: bytes after the header
inline constexpr std::size_t payload_crc = 12;      // u32: CRC-32 of the payload
inline constexpr std::size_t movement_count = 16;   // u32
inline constexpr std::size_t segment_count = 20;    // u32
inline constexpr std::size_t last_tick = 24;        // i32: the last tick to output
inline constexpr std::size_t config_size = 28;      // u32: bytes of the config section
inline constexpr std::size_t movements_size = 32;   // u32: bytes of the movement section
inline constexpr std::size_t segments_size = 36;    // u32: bytes of the segment section
inline constexpr std::size_t need_slots = 40;       // u16: movements held at once in one channel (max)
inline constexpr std::size_t need_segments = 42;    // u16: phoneme segments held at once (max)
inline constexpr std::size_t need_lookahead = 44;   // u16: lookahead ticks L (max Dmin−)
inline constexpr std::size_t reserved = 46;         // 14 bytes, 0
inline constexpr std::size_t header_crc = 60;       // u32: CRC-32 of bytes 0..59
}  // namespace header

// Config section (version 1) field offsets, from the section's start.
namespace config {
inline constexpr std::size_t tick_hz = 0;        // u16, kMinTickHz..kMaxTickHz (10..1000)
inline constexpr std::size_t threshold = 2;      // i16, Q14, 1..16383
inline constexpr std::size_t flags = 4;          // u32, kFlag* bits; others 0
inline constexpr std::size_t seed = 8;           // u64
inline constexpr std::size_t priority = 16;      // 6 x u8: channel ids, high to low
inline constexpr std::size_t visemes = 22;       // u8: 0 = mien's default viseme table
inline constexpr std::size_t conflict_count = 23;  // u8: N conflict pairs
inline constexpr std::size_t dmin_onset = 24;    // 40 x u32 ticks (Dmin+), canonical parameter order
inline constexpr std::size_t dmin_offset = 184;  // 40 x u32 ticks (Dmin−)
inline constexpr std::size_t conflicts = 344;    // N x (u8 a, u8 b): Table 1 muscle numbers 1..19
inline constexpr std::size_t reserved_size = 16; // after the pairs: room for generator settings, 0
constexpr std::size_t size(std::size_t conflict_pairs) { return conflicts + 2 * conflict_pairs + reserved_size; }
}  // namespace config

inline constexpr std::uint32_t kFlagRandomBlinks = 1u << 0;
inline constexpr std::uint32_t kFlagIdleMotion = 1u << 1;
inline constexpr std::uint32_t kFlagAutoSignals = 1u << 2;
// The engine's conflict resolution: set = graded, clear = paper. A cue
// written before the graded rule existed has it clear and plays as it did.
inline constexpr std::uint32_t kFlagGradedResolution = 1u << 3;
// The engine's vestibulo-ocular reflex (EngineConfig::vor): set = the eye
// angles are world directions, turned back by the head each tick. A cue
// written before it existed has it clear and plays as it did.
inline constexpr std::uint32_t kFlagVor = 1u << 4;
inline constexpr std::uint32_t kKnownFlags =
    kFlagRandomBlinks | kFlagIdleMotion | kFlagAutoSignals | kFlagGradedResolution | kFlagVor;

// Movement record: 18 bytes + 3 per target.
namespace movement {
inline constexpr std::size_t channel = 0;       // u8, 0..5 (engine Channel)
inline constexpr std::size_t target_count = 1;  // u8, 0..40
inline constexpr std::size_t start = 2;         // i32 ticks
inline constexpr std::size_t end = 6;           // i32 ticks
inline constexpr std::size_t onset = 10;        // i32 ticks
inline constexpr std::size_t offset = 14;       // i32 ticks
inline constexpr std::size_t targets = 18;      // n x (u8 parameter, i16 Q14 value), parameters increasing
inline constexpr std::size_t fixed_size = 18;
inline constexpr std::size_t target_size = 3;
}  // namespace movement

// Segment record: 12 bytes.
namespace segment {
inline constexpr std::size_t start = 0;      // i32, Q8 ticks
inline constexpr std::size_t end = 4;        // i32, Q8 ticks
inline constexpr std::size_t viseme = 8;     // u8, 0..14 (engine Viseme)
inline constexpr std::size_t flags = 9;      // u8: bit 0 reduced; others 0
inline constexpr std::size_t utterance = 10; // u16
inline constexpr std::size_t size = 12;
}  // namespace segment

// Why a cue was refused.
enum class CueStatus : std::uint8_t {
  ok = 0,
  truncated,         // shorter than its header says
  oversized,         // longer than its header says, or sections that do not add up
  bad_magic,         // not a cue
  wrong_version,     // a format version this decoder does not read
  header_corrupt,    // the header's CRC-32 does not match
  payload_corrupt,   // the payload's CRC-32 does not match
  bad_config,        // a configuration value out of range
  bad_movement,      // a movement record out of range or out of order
  bad_segment,       // a segment record out of range or out of order
  exceeds_board,     // needs more movements, segments or lookahead than this board holds
};

constexpr bool ok(CueStatus s) { return s == CueStatus::ok; }  // for MIEN_TRY (mien/engine/result.hpp)
const char* cue_status_message(CueStatus s);

// Little-endian reads and writes (no alignment assumed).
constexpr std::uint16_t read_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
constexpr std::uint32_t read_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
constexpr std::uint64_t read_u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(read_u32(p)) | (static_cast<std::uint64_t>(read_u32(p + 4)) << 32);
}
constexpr std::int16_t read_i16(const std::uint8_t* p) { return static_cast<std::int16_t>(read_u16(p)); }
constexpr std::int32_t read_i32(const std::uint8_t* p) { return static_cast<std::int32_t>(read_u32(p)); }

}  // namespace mien::cue
