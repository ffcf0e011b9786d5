// Timing of the live requests' movements (session_compose.cpp), at the
// session's tick rate. A look's saccade (Session::look, pace_look): the
// eyes reach the target in the main sequence's time (21 ms + 2.2 ms a
// degree, as the idle gaze generator's saccades), whichever way they move
// and however far, at 1000 Hz where a tick is a millisecond.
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

struct Look {
  double yaw, pitch;
};

std::string look_line(const Look& l, double head = 0) {
  char b[112];
  std::snprintf(b, sizeof b, R"({"type":"look","yaw":%.3f,"pitch":%.3f,"head":%.2f})", l.yaw, l.pitch, head);
  return b;
}

const std::vector<Look> kLooks = {{0.3, 0},      {0.35, 0},     {-0.3, 0},   {-0.2, 0.2}, {0.5, -0.3},
                                  {0.05, -0.25}, {0.06, -0.25}, {-0.6, 0.4}, {0, 0},      {0.9, 0}};

// Degrees of the eyes' direction at frame k.
std::pair<double, double> eyes(const test::Played& r, Tick k) {
  const Frame& f = r.frames[static_cast<std::size_t>(k)];
  return {f.value[index(Param::eye_yaw)] * double(kEyeYawDegreesPerUnit) / kOne,
          f.value[index(Param::eye_pitch)] * double(kEyePitchDegreesPerUnit) / kOne};
}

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

// The saccades of a run of looks, each 600 ms after the one before, from
// the eyes at rest (idle off) or in the idle gaze (on: the first look's
// start is where the idle gaze is, which the test does not know, so it is
// left out). Duration: from the last tick before the eyes move to the first
// within max(0.05°, 2 %) of the target, as the gaze generator's test.
void expect_main_sequence(std::uint16_t hz, bool idle) {
  const std::vector<Look>& looks = kLooks;
  const Tick every = hz * 6 / 10, lookahead = hz * 3 / 10, ms = 1000 / hz;
  std::vector<std::pair<Tick, std::string>> lines;
  for (std::size_t i = 0; i < looks.size(); ++i) lines.push_back({hz + every * static_cast<Tick>(i), look_line(looks[i])});
  const Tick end = hz + every * static_cast<Tick>(looks.size());
  const test::Played r = test::run(lines, end, 0, idle, hz);
  ASSERT_GE(r.frames.size(), static_cast<std::size_t>(end));
  double y = 0, p = 0, peak = 0;  // where the eyes are (degrees); the fastest step (degrees a second)
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const double y1 = looks[i].yaw * kEyeYawDegreesPerUnit, p1 = looks[i].pitch * kEyePitchDegreesPerUnit;
    const double amplitude = std::hypot(y1 - y, p1 - p), tol = std::max(0.05, 0.02 * amplitude);
    // From the look's arrival less the lookahead (it blocks nothing: placed up to L early).
    const Tick from = lines[i].first - lookahead - 10, to = from + every;
    Tick moved = -1, there = -1;
    for (Tick k = from + 1; k < to && there < 0; ++k) {
      const auto [a, b] = eyes(r, k);
      const auto [a0, b0] = eyes(r, k - 1);
      if (moved < 0 && std::hypot(a - a0, b - b0) > 1e-6) moved = k;
      if (moved >= 0) peak = std::max(peak, std::hypot(a - a0, b - b0) * hz);
      if (moved >= 0 && std::hypot(a - y1, b - p1) <= tol) there = k;
    }
    ASSERT_GE(moved, 0) << "look " << i << " did not move the eyes";
    ASSERT_GE(there, 0) << "look " << i << " did not reach its target";
    const double duration = static_cast<double>((there - (moved - 1)) * ms), expected = 21 + 2.2 * amplitude;
    std::printf("%u Hz, idle %s, look %zu: %.1f deg in %.0f ms, main sequence %.0f ms (%.2f)\n", hz, idle ? "on" : "off",
                i, amplitude, duration, expected, duration / expected);
    if (!idle || i > 0) {  // a tick's rounding at 100 Hz on top of the ±25 %
      EXPECT_LE(std::fabs(duration - expected), 0.25 * expected + (hz < 1000 ? ms : 0)) << hz << " Hz, look " << i;
    }
    y = y1;
    p = p1;
  }
  std::printf("%u Hz: peak %.0f deg/s\n", hz, peak);
  if (hz == 1000) {
    EXPECT_LT(peak, 600);
  }
}

TEST(Look, SaccadesFollowTheMainSequenceInEveryDirection) {
  expect_main_sequence(1000, false);
  expect_main_sequence(100, false);
  expect_main_sequence(100, true);
}

// With a head share the head turns in the look's 0.4 s whichever way and
// however far (within ±25 % and a tick), and never steps by more than 0.02
// a tick at 100 Hz (it took 0.21 s for 0 → 0.45, 0.025 a tick).
TEST(Look, TheHeadTurnsInItsOnsetWithoutASnap) {
  constexpr Tick kEvery = 100;  // ticks at 100 Hz
  std::vector<std::pair<Tick, std::string>> lines;
  for (std::size_t i = 0; i < kLooks.size(); ++i) lines.push_back({100 + kEvery * static_cast<Tick>(i), look_line(kLooks[i], 0.5)});
  const Tick end = 100 + kEvery * static_cast<Tick>(kLooks.size());
  const test::Played r = test::run(lines, end, 0, false, 100);
  ASSERT_GE(r.frames.size(), static_cast<std::size_t>(end));
  const auto head = [&](Tick k, Param p) { return double(r.frames[static_cast<std::size_t>(k)].value[index(p)]) / kOne; };
  double largest = 0;
  for (Tick k = 1; k < end; ++k)
    for (const Param p : {Param::head_yaw, Param::head_pitch}) largest = std::max(largest, std::fabs(head(k, p) - head(k - 1, p)));
  std::printf("largest head step %.4f a tick\n", largest);
  EXPECT_LE(largest, 0.02);
  Look at{0, 0};
  for (std::size_t i = 0; i < kLooks.size(); ++i) {
    const Look to{kLooks[i].yaw * 0.5, kLooks[i].pitch * 0.5};
    const double step = std::max(std::fabs(to.yaw - at.yaw), std::fabs(to.pitch - at.pitch)), tol = std::max(0.002, 0.02 * step);
    Tick moved = -1, there = -1;
    for (Tick k = lines[i].first - 40; k < lines[i].first + kEvery - 40 && there < 0; ++k) {
      const bool moving = std::fabs(head(k, Param::head_yaw) - head(k - 1, Param::head_yaw)) +
                              std::fabs(head(k, Param::head_pitch) - head(k - 1, Param::head_pitch)) > 1e-6;
      if (moved < 0 && moving) moved = k;
      if (moved >= 0 && std::fabs(head(k, Param::head_yaw) - to.yaw) <= tol && std::fabs(head(k, Param::head_pitch) - to.pitch) <= tol)
        there = k;
    }
    ASSERT_GE(there, 0) << "look " << i;
    const double seconds = (there - (moved - 1)) / 100.0;
    std::printf("look %zu: head step %.3f in %.2f s\n", i, step, seconds);
    if (step > 0.02) {  // a small step reaches its ±2 % band early in the curve's tail
      EXPECT_NEAR(seconds, 0.4, 0.1 + 0.01) << "look " << i;
    }
    at = to;
  }
}

}  // namespace
}  // namespace mien::live
