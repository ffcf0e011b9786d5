// What the pacing and just-in-time loop tests share: their busy plan and a
// sink that notes the fake clock at every frame.
#pragma once

#include <cstdint>
#include <vector>

#include "engine_harness.hpp"
#include "fake_clock.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::test {

// Pairs of an emotion (a smile, 0.8 s) and a head turn (0.6 s, alternating
// ±0.4) every 0.5 s, so that every tick has movements to feed and the two
// channels overlap.

inline std::vector<MovementSpec> busy_plan(int pairs) {
  std::vector<MovementSpec> plan;
  for (int i = 0; i < pairs; ++i) {
    plan.push_back(testing::movement(Channel::emotion, 0.5 * i, 0.8, 0.2, 0.3, {{Param::zygomatic_major_l, 0.7}}));
    plan.push_back(testing::movement(Channel::head, 0.5 * i + 0.1, 0.6, 0.2, 0.2, {{Param::head_yaw, i % 2 ? 0.4 : -0.4}}));
  }
  testing::sort_plan(plan);
  return plan;
}

// Records each frame written and the clock (µs) when it was.
class TimedSink : public hal::FrameSink {
 public:
  explicit TimedSink(FakeClock& clock) : clock_(clock) {}
  virtual ~TimedSink() = default;
  bool write(const Frame& f) override {
    frames.push_back(f);
    times.push_back(clock_.now_us());
    return true;
  }
  std::vector<Frame> frames;
  std::vector<std::uint32_t> times;

 protected:
  FakeClock& clock_;
};

}  // namespace mien::test
