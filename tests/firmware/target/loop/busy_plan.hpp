// The loop tests' plan: pairs of an emotion (a smile, 0.8 s) and a head
// turn (0.6 s, alternating ±0.4) every 0.5 s, so that every tick has
// movements to feed and the two channels overlap.
#pragma once

#include <vector>

#include "engine_harness.hpp"

namespace mien::test {

inline std::vector<MovementSpec> busy_plan(int pairs) {
  std::vector<MovementSpec> plan;
  for (int i = 0; i < pairs; ++i) {
    plan.push_back(testing::movement(Channel::emotion, 0.5 * i, 0.8, 0.2, 0.3, {{Param::zygomatic_major_l, 0.7}}));
    plan.push_back(testing::movement(Channel::head, 0.5 * i + 0.1, 0.6, 0.2, 0.2, {{Param::head_yaw, i % 2 ? 0.4 : -0.4}}));
  }
  testing::sort_plan(plan);
  return plan;
}

}  // namespace mien::test
