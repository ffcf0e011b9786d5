// The servo gauges picture (servo_preview.hpp has the layout).
#include "mien/sim/servo_preview.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mien/sim/bitmap_font.hpp"

namespace mien::sim {
namespace {

constexpr Rgb kBackground{30, 32, 38};
constexpr Rgb kBar{70, 76, 92};
constexpr Rgb kLabel{214, 218, 228};

void fill_rect(Image& image, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) image.set(x, y, c);
}

std::size_t columns(std::size_t count) { return std::max<std::size_t>(1, std::min<std::size_t>(4, count)); }

}  // namespace

GaugeBar gauge_bar(std::size_t index, std::size_t count, int width, int height) {
  const std::size_t cols = columns(count);
  const std::size_t rows = std::max<std::size_t>(1, (count + cols - 1) / cols);
  const int cell_w = width / static_cast<int>(cols), cell_h = height / static_cast<int>(rows);
  const int cx = static_cast<int>(index % cols) * cell_w, cy = static_cast<int>(index / cols) * cell_h;
  GaugeBar bar;
  bar.x0 = cx + cell_w / 10;
  bar.x1 = cx + cell_w - cell_w / 10 - 1;
  bar.y0 = cy + cell_h / 2 - std::max(2, cell_h / 14);
  bar.y1 = cy + cell_h / 2 + std::max(2, cell_h / 14);
  return bar;
}

int gauge_x(const GaugeBar& bar, double min_us, double max_us, double pulse_us) {
  if (max_us <= min_us) return bar.x0;
  const double s = std::clamp((pulse_us - min_us) / (max_us - min_us), 0.0, 1.0);
  return bar.x0 + static_cast<int>(std::lround(s * (bar.x1 - bar.x0)));
}

Image draw_servo_gauges(std::span<const ServoGauge> servos, int width, int height) {
  Image image(width, height, kBackground);
  const int scale = width >= 600 ? 2 : 1;
  for (std::size_t i = 0; i < servos.size(); ++i) {
    const ServoGauge& s = servos[i];
    const GaugeBar bar = gauge_bar(i, servos.size(), width, height);
    fill_rect(image, bar.x0, bar.y0, bar.x1, bar.y1, kBar);
    const int n = gauge_x(bar, s.min_us, s.max_us, s.neutral_us);
    fill_rect(image, n - 1, bar.y1 + 2, n + 1, bar.y1 + 6, kGaugeNeutral);
    const int x = gauge_x(bar, s.min_us, s.max_us, s.pulse_us);
    fill_rect(image, x - 1, bar.y0 - 4, x + 1, bar.y1, kGaugeNeedle);
    const int width_px = bar.x1 - bar.x0 + 1;
    // Large text where it fits the bar, else small.
    const int name_scale = text_width(s.name, scale) <= width_px ? scale : 1;
    draw_text(image, bar.x0, bar.y0 - 8 - kGlyphHeight * name_scale, s.name, kLabel, name_scale);
    char pulse[32];
    std::snprintf(pulse, sizeof pulse, "%.0f us", s.pulse_us);
    draw_text(image, bar.x0, bar.y1 + 9, pulse, kLabel, scale);
    char range[48];
    std::snprintf(range, sizeof range, "%d-%d", s.min_us, s.max_us);
    draw_text(image, bar.x0, bar.y1 + 12 + kGlyphHeight * scale, range, kLabel, 1);
  }
  return image;
}

}  // namespace mien::sim
