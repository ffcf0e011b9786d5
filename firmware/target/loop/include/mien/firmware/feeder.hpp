// Admits a plan into the engine just in time: before each step, every
// segment starting within the lip channel's look-ahead (lip_horizon()) and
// every movement starting at or before the head tick (next_head_tick()), and
// nothing later, so the engine holds only what it needs (fixed memory for a
// plan of any length). A source's speech cut goes in first, and again
// whenever one came in while the items were admitted (a refused one fails
// as a segment would, at the segments admitted so far).
#pragma once
#include <cstddef>

#include "mien/engine/engine.hpp"
#include "mien/firmware/plan_source.hpp"

namespace mien::firmware {

// What the engine refused, if anything.
struct FeedResult {
  Status status = Status::ok;
  std::size_t failed_index = 0;    // position in the source of what failed: a movement,
  bool failed_on_segment = false;  // or a segment when this is set
};

class Feeder {
 public:
  explicit Feeder(PlanSource& source) : source_(&source) {}

  // Call before every engine step (or rehearse_step).
  FeedResult admit(EngineCore& engine);

  std::size_t movements_admitted() const { return movements_; }
  std::size_t segments_admitted() const { return segments_; }

 private:
  // The segments and movements due; false when the engine refused one (r says which).
  bool admit_items(EngineCore& engine, FeedResult& r);
  PlanSource* source_;
  std::size_t movements_ = 0;
  std::size_t segments_ = 0;
};

}  // namespace mien::firmware
