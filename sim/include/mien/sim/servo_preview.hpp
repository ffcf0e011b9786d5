// A picture of a servo head's pulses: one gauge per servo, in a grid of up
// to four columns (servo i in row i / 4, column i % 4), each a horizontal
// bar from pulse_min_us (left end) to pulse_max_us (right end) with a white
// mark under the neutral pulse, a yellow needle at the commanded pulse, the
// servo's name above and the pulse in µs ("1500 us") and the limits
// ("1300-1700") below. The caller
// passes the pulses (the servo map's, as `mien stream` sends them).
#pragma once
#include <cstddef>
#include <span>
#include <string>

#include "mien/sim/image.hpp"

namespace mien::sim {

struct ServoGauge {
  std::string name;
  int min_us = 1000, max_us = 2000, neutral_us = 1500;
  double pulse_us = 1500;  // commanded pulse (the servo map's 0.25 µs units / 4)
};

inline constexpr Rgb kGaugeNeedle{255, 205, 0};
inline constexpr Rgb kGaugeNeutral{255, 255, 255};

struct GaugeBar {
  int x0 = 0, x1 = 0;  // pixel columns of pulse_min_us and pulse_max_us
  int y0 = 0, y1 = 0;  // the bar's rows (inclusive); the needle (3 px wide) spans y0 - 4 .. y1, the neutral mark y1 + 2 .. y1 + 6
};
// Where servo index of count draws its bar in a width x height image.
GaugeBar gauge_bar(std::size_t index, std::size_t count, int width, int height);
// The needle's pixel column for a pulse (clamped to the bar).
int gauge_x(const GaugeBar& bar, double min_us, double max_us, double pulse_us);

Image draw_servo_gauges(std::span<const ServoGauge> servos, int width, int height);

}  // namespace mien::sim
