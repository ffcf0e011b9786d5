// Reading a cue in place (flash or a buffer), without allocation: open()
// checks everything once — sizes, both CRC-32s, every field's range, the
// records' order, and the capacities the cue needs against the board's — so
// a cue that opens plays without further checks, and one that does not is
// refused with a CueStatus, never undefined behaviour. CueSource then streams
// the plan to the tick loop a record at a time.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "mien/engine/engine.hpp"
#include "mien/cue/format.hpp"
#include "mien/firmware/plan_source.hpp"

namespace mien::cue {

// What a board's engine holds (its Engine<...> template arguments).
struct Capacities {
  std::size_t slots_per_channel = kDefaultSlotsPerChannel;
  std::size_t lookahead_capacity = kDefaultLookaheadCapacity;  // the engine takes Dmin− up to this − 1
  std::size_t segment_capacity = kDefaultSegmentCapacity;
};

template <std::size_t S, std::size_t L, std::size_t R, std::size_t G>
constexpr Capacities capacities_of(const Engine<S, L, R, G>&) {
  return Capacities{S, L, G};
}

class Cue {
 public:
  Cue() = default;
  Cue(const Cue&) = delete;  // config().conflicts points into this object
  Cue& operator=(const Cue&) = delete;

  // data must outlive the Cue (and every CueSource over it). A CueSource
  // over a Cue that did not open is empty.
  CueStatus open(const std::uint8_t* data, std::size_t size, const Capacities& board);

  // Where the first problem was found, a byte offset into the cue.
  std::size_t error_offset() const { return error_offset_; }

  const EngineConfig& config() const { return config_; }
  std::uint32_t flags() const { return flags_; }
  Tick last_tick() const { return last_tick_; }
  std::size_t movement_count() const { return movement_count_; }
  std::size_t segment_count() const { return segment_count_; }
  std::size_t needed_slots() const { return need_slots_; }
  std::size_t needed_segments() const { return need_segments_; }
  std::size_t needed_lookahead() const { return need_lookahead_; }

 private:
  friend class CueSource;
  CueStatus fail(CueStatus s, std::size_t offset) {
    error_offset_ = offset;
    return s;
  }
  CueStatus read_header(std::size_t size, const Capacities& board);
  CueStatus read_config(const std::uint8_t* p, std::size_t size, std::size_t at);
  CueStatus check_movements(const std::uint8_t* p, std::size_t size, std::size_t at);
  CueStatus check_segments(const std::uint8_t* p, std::size_t size, std::size_t at);

  bool opened_ = false;  // open() succeeded: CueSource may read the sections
  const std::uint8_t* data_ = nullptr;
  const std::uint8_t* movements_ = nullptr;  // the movement section
  const std::uint8_t* segments_ = nullptr;   // the segment section
  std::size_t error_offset_ = 0;
  std::size_t payload_size_ = 0;
  std::size_t config_size_ = 0, movements_size_ = 0, segments_size_ = 0;
  std::size_t movement_count_ = 0, segment_count_ = 0;
  std::size_t need_slots_ = 0, need_segments_ = 0, need_lookahead_ = 0;
  Tick last_tick_ = 0;
  std::uint32_t flags_ = 0;
  EngineConfig config_{};
  std::array<MusclePair, kMaxConflictPairs> conflict_pairs_{};
};

// Decodes one movement record (at p, already checked by Cue::open) into out;
// returns the record's size in bytes.
std::size_t decode_movement(const std::uint8_t* p, MovementSpec& out);
void decode_segment(const std::uint8_t* p, LipSegment& out);

// The plan of an opened cue, streamed record by record (one MovementSpec
// and one LipSegment decoded at a time: 100 bytes of RAM, whatever the cue's
// length).
class CueSource final : public firmware::PlanSource {
 public:
  explicit CueSource(const Cue& cue) : cue_(&cue) {}
  const MovementSpec* peek_movement() override;
  void take_movement() override;
  const LipSegment* peek_segment() override;
  void take_segment() override;

 private:
  const Cue* cue_;
  std::size_t movement_index_ = 0, movement_offset_ = 0, movement_bytes_ = 0;  // bytes_ 0: not decoded yet
  std::size_t segment_index_ = 0;
  bool segment_decoded_ = false;
  MovementSpec movement_{};
  LipSegment segment_{};
};

}  // namespace mien::cue
