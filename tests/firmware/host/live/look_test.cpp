// Timing of the live requests' movements (session_compose.cpp), at the
// session's tick rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "replay_steps.hpp"

namespace mien::live {
namespace {

// A request's markup is in seconds at the session's tick rate (it has no
// CONFIG of its own): a second-long smile lasts a second at 1000 Hz too.
TEST(Markup, TimesAreSecondsAtTheSessionsRate) {
  for (const std::uint16_t hz : {std::uint16_t{100}, std::uint16_t{1000}}) {
    const std::string smile = R"({"type":"markup","markup":"<MOVEMENT channel=\"emotion\" time=\"0\" duration=\"1\" )"
                              R"(zygomatic_major=\"0.5\" onset=\"0.2\" offset=\"0.2\"/>"})";
    const Tick at = 2 * hz, end = 4 * hz;
    const test::Played r = test::run({{at, smile}}, end, 0, false, hz);
    ASSERT_GE(r.frames.size(), static_cast<std::size_t>(end));
    Tick first = -1, last = -1, apex = -1;
    for (Tick k = 0; k < end; ++k) {
      const q14 v = r.frames[static_cast<std::size_t>(k)].value[index(Param::zygomatic_major_l)];
      if (v > 0 && first < 0) first = k;
      if (v > 0) last = k;
      if (v >= kOne / 2 - 2 && apex < 0) apex = k;
    }
    ASSERT_GE(first, 0) << hz << " Hz";
    EXPECT_NEAR(last - first + 1, hz, 2) << hz << " Hz: the smile lasts a second";
    EXPECT_NEAR(apex - first + 1, hz / 5, 2) << hz << " Hz: its onset is 0.2 s";
  }
}

}  // namespace
}  // namespace mien::live
