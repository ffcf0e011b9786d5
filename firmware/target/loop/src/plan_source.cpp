#include "mien/firmware/plan_source.hpp"

namespace mien::firmware {

const MovementSpec* ArrayPlanSource::peek_movement() {
  return next_movement_ < movement_count_ ? &movements_[next_movement_] : nullptr;
}

void ArrayPlanSource::take_movement() {
  if (next_movement_ < movement_count_) ++next_movement_;
}

const LipSegment* ArrayPlanSource::peek_segment() {
  return next_segment_ < segment_count_ ? &segments_[next_segment_] : nullptr;
}

void ArrayPlanSource::take_segment() {
  if (next_segment_ < segment_count_) ++next_segment_;
}

}  // namespace mien::firmware
