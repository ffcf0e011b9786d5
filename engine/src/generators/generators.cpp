#include "mien/engine/generators.hpp"

namespace mien {

// Ahead slots: 0 gaze, 1 head. Blinks are peeked live, since a saccade
// looked ahead may ask for one earlier than the random one.
void Generators::configure(const GeneratorConfig& config, const PlanContext& context) {
  config_ = config;
  blinks_.configure(config, context);
  gaze_.configure(config, context, &blinks_);
  head_.configure(config, context);
  for (std::size_t g = 0; g < 2; ++g) {
    have_[g] = false;
    done_[g] = false;
  }
}

bool Generators::fill(std::size_t g) {
  if (!have_[g] && !done_[g]) {
    have_[g] = g == 0 ? gaze_.next(ahead_[g]) : head_.next(ahead_[g]);
    done_[g] = !have_[g];
  }
  return have_[g];
}

bool Generators::next(MovementSpec& out) {
  // Order of start; at equal starts blinks, then gaze, then head.
  std::size_t best = 2;
  Tick best_start = blinks_.peek_start();
  for (std::size_t g = 0; g < 2; ++g)
    if (fill(g) && ahead_[g].start < best_start) {
      best = g;
      best_start = ahead_[g].start;
    }
  if (best == 2) {
    if (blinks_.next(out)) return true;
    for (std::size_t g = 0; g < 2; ++g)  // blinks are done: whatever is left
      if (fill(g)) {
        out = ahead_[g];
        have_[g] = false;
        return true;
      }
    return false;
  }
  out = ahead_[best];
  have_[best] = false;
  return true;
}

}  // namespace mien
