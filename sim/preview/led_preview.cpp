// The LED face picture (led_preview.hpp has the geometry).
#include "mien/sim/led_preview.hpp"

#include <algorithm>
#include <string>

#include "mien/sim/bitmap_font.hpp"

namespace mien::sim {
namespace {

constexpr int kPanelColumns = 34, kPanelRows = 21;  // LED pitches
constexpr Rgb kBackground{36, 38, 44};
constexpr Rgb kModuleBoard{12, 12, 14};
constexpr Rgb kLabel{200, 204, 214};

struct Panel {
  int pitch, x0, y0;
};

Panel panel(int width, int height) {
  const int p = std::max(1, std::min(width / kPanelColumns, height / kPanelRows));
  return {p, (width - kPanelColumns * p) / 2, (height - kPanelRows * p) / 2};
}

// The module's top-left LED, in pitches from the panel's corner.
void module_origin(LedPlace place, int& col, int& row) {
  switch (place) {
    case LedPlace::right_eye: col = 5, row = 1; return;   // the viewer's left
    case LedPlace::left_eye: col = 21, row = 1; return;   // the viewer's right
    default:
      col = 1 + 8 * (static_cast<int>(place) - static_cast<int>(LedPlace::mouth_0));
      row = 11;
  }
}

void fill_rect(Image& image, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) image.set(x, y, c);
}

void disc(Image& image, PixelPoint centre, int r, Rgb c) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= r * r) image.set(centre.x + dx, centre.y + dy, c);
}

}  // namespace

const char* led_place_name(LedPlace place) {
  static const char* const kNames[] = {"left_eye", "right_eye", "mouth_0", "mouth_1", "mouth_2", "mouth_3"};
  return kNames[static_cast<std::size_t>(place)];
}

PixelPoint led_centre(LedPlace place, int row, int col, int width, int height) {
  const Panel p = panel(width, height);
  int c0 = 0, r0 = 0;
  module_origin(place, c0, r0);
  return {p.x0 + (c0 + col) * p.pitch + p.pitch / 2, p.y0 + (r0 + row) * p.pitch + p.pitch / 2};
}

int led_radius(int width, int height) { return std::max(0, panel(width, height).pitch * 2 / 5); }

Image draw_led_face(std::span<const LedModuleImage> modules, int width, int height) {
  Image image(width, height, kBackground);
  const Panel p = panel(width, height);
  const int r = led_radius(width, height);
  const int scale = p.pitch >= 16 ? 2 : 1;
  for (const LedModuleImage& m : modules) {
    int c0 = 0, r0 = 0;
    module_origin(m.place, c0, r0);
    const int x = p.x0 + c0 * p.pitch, y = p.y0 + r0 * p.pitch;
    fill_rect(image, x, y, x + 8 * p.pitch, y + 8 * p.pitch, kModuleBoard);
    for (int row = 0; row < 8; ++row) {
      for (int col = 0; col < 8; ++col) {
        const unsigned bits = m.rows[static_cast<std::size_t>(row)];
        const bool lit = m.on && ((bits >> static_cast<unsigned>(7 - col)) & 1u) != 0;
        disc(image, led_centre(m.place, row, col, width, height), r, lit ? kLedLit : kLedUnlit);
      }
    }
    const std::string label = std::string(led_place_name(m.place)) + " (" + std::to_string(m.chain_index) + ")";
    draw_text(image, x + (8 * p.pitch - text_width(label, scale)) / 2, y + 8 * p.pitch + p.pitch / 3, label, kLabel,
              scale);
  }
  return image;
}

}  // namespace mien::sim
