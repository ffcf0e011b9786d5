// Where the tick loop's plan comes from: movements in order of start and
// phoneme segments in time order, read one at a time (peek, then take once
// the engine has it). Backends: an array in memory (hosted scripts, test
// plans) and a compiled cue streamed from flash (firmware/cue). A source
// never allocates; what peek returns stays valid until the next take or peek.
#pragma once
#include <cstddef>

#include "mien/engine/engine.hpp"

namespace mien::firmware {

class PlanSource {
 public:
  // The next movement (all channels, sorted by start), nullptr when none is left.
  virtual const MovementSpec* peek_movement() = 0;
  virtual void take_movement() = 0;
  // The next phoneme segment (time order), nullptr when none is left.
  virtual const LipSegment* peek_segment() = 0;
  virtual void take_segment() = 0;
  // A cut of the speech (EngineCore::cut_speech) due before anything the
  // source hands over after it; nullptr when none (only a live plan cuts).
  virtual const SpeechCut* peek_cut() { return nullptr; }
  virtual void take_cut() {}

 protected:
  // Not deleted through the interface: sources live on the stack or in
  // static storage, and a virtual destructor would pull operator delete
  // into bare-metal images (boards/common link ban).
  PlanSource() = default;
  PlanSource(const PlanSource&) = default;
  PlanSource& operator=(const PlanSource&) = default;
  ~PlanSource() = default;
};

// A plan as arrays: movements sorted by start, segments in time order.
class ArrayPlanSource final : public PlanSource {
 public:
  ArrayPlanSource(const MovementSpec* movements, std::size_t movement_count, const LipSegment* segments = nullptr,
                  std::size_t segment_count = 0)
      : movements_(movements), movement_count_(movement_count), segments_(segments), segment_count_(segment_count) {}

  // Defined in plan_source.cpp, so the vtable is emitted once, in the loop
  // library (a translation unit built without RTTI, like tests/engine/plans, would
  // otherwise emit one that UBSan's vptr check rejects).
  const MovementSpec* peek_movement() override;
  void take_movement() override;
  const LipSegment* peek_segment() override;
  void take_segment() override;

 private:
  const MovementSpec* movements_;
  std::size_t movement_count_;
  const LipSegment* segments_;
  std::size_t segment_count_;
  std::size_t next_movement_ = 0;
  std::size_t next_segment_ = 0;
};

}  // namespace mien::firmware
