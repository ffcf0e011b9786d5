// Regression test for the first soak finding (seed 1, chunk 1, tick 644):
// two channels driving a signed parameter in opposite directions. The frame
// took the value of largest magnitude, so where the two curves crossed in
// magnitude the eyes jumped from +a to −a in one tick (0.18 of the range in
// 10 ms there; up to 2 in general). The engine now adds the largest positive
// and the most negative value: continuous, and the same as before wherever
// the channels agree in sign.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "invariants.hpp"
#include "mien/engine/engine.hpp"

namespace mien::soak {
namespace {

MovementSpec eye_yaw(Channel c, Tick start, Tick end, Tick onset, Tick offset, double level) {
  MovementSpec m;
  m.channel = c;
  m.start = start;
  m.end = end;
  m.onset = onset;
  m.offset = offset;
  m.target[index(Param::eye_yaw)] = static_cast<q14_storage>(std::lround(level * kOne));
  return m;
}

std::vector<Frame> play(const std::vector<MovementSpec>& plan, Tick last) {
  auto engine = std::make_unique<Engine<>>();
  EXPECT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  std::vector<Frame> frames;
  std::size_t next = 0;
  while (engine->next_emit_tick() <= last) {
    while (next < plan.size() && plan[next].start <= engine->next_head_tick())
      EXPECT_EQ(engine->add_movement(plan[next++]), Status::ok);
    EXPECT_EQ(engine->step(), Status::ok);
    for (Frame f; engine->frames().pop(f);) frames.push_back(f);
  }
  return frames;
}

double yaw(const Frame& f) { return f.value[index(Param::eye_yaw)] / 16384.0; }

TEST(SignedCombination, OppositeChannelsCrossWithoutAJump) {
  // The emotion channel looks left and releases over 1 s while the gaze
  // channel turns right over 1 s: their magnitudes cross mid-way.
  const std::vector<MovementSpec> plan = {eye_yaw(Channel::emotion, 0, 200, 50, 100, 0.5),
                                          eye_yaw(Channel::gaze, 100, 400, 100, 50, -0.5)};
  const std::vector<Frame> frames = play(plan, 420);
  ASSERT_EQ(frames.size(), 421u);
  const double bound = 2 * 1.5 * unit_step(50) + 4 / 16384.0;  // both channels' fastest curves
  double worst = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) worst = std::max(worst, std::fabs(yaw(frames[k]) - yaw(frames[k - 1])));
  EXPECT_LE(worst, bound);
  // Where both drive it, the frame is their sum: 0.5 − 0.5·φ−(x) + (−0.5)·φ+(x) ...
  // at tick 150 (both half-way along 2^x): 0.5·(2^0.5 − 1) − 0.5·(2^0.5 − 1) = 0.
  EXPECT_NEAR(yaw(frames[150]), 0.0, 2 / 16384.0);
  // Alone, each channel's value: the frame as before.
  EXPECT_NEAR(yaw(frames[80]), 0.5, 1 / 16384.0);
  EXPECT_NEAR(yaw(frames[300]), -0.5, 1 / 16384.0);
}

TEST(SignedCombination, SameSignIsTheLargestMagnitude) {
  const std::vector<MovementSpec> plan = {eye_yaw(Channel::emotion, 0, 200, 50, 50, -0.3),
                                          eye_yaw(Channel::gaze, 0, 200, 50, 50, -0.6)};
  const std::vector<Frame> frames = play(plan, 200);
  EXPECT_NEAR(yaw(frames[100]), -0.6, 1 / 16384.0);
}

}  // namespace
}  // namespace mien::soak
