// The board previews on the pixels: an LED is drawn lit exactly where its
// module's row has the bit set (bit 7 leftmost, row 0 top) at the place the
// layout gives, and a servo needle sits at the column of its pulse.
#include <gtest/gtest.h>

#include <cmath>

#include "mien/sim/led_preview.hpp"
#include "mien/sim/servo_preview.hpp"

namespace mien::sim {
namespace {

bool same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

TEST(LedPreview, LitWhereTheRowsSayAndNowhereElse) {
  std::vector<LedModuleImage> modules(6);
  for (std::size_t m = 0; m < 6; ++m) {
    modules[m].place = static_cast<LedPlace>(m);
    modules[m].chain_index = m;
  }
  modules[0].rows[0] = 0x80;  // left eye: top-left LED
  modules[1].rows[7] = 0x01;  // right eye: bottom-right LED
  modules[5].rows[3] = 0x5A;  // mouth_3: row 3, columns 1, 3, 4, 6
  const Image img = draw_led_face(modules, 340, 210);
  for (std::size_t m = 0; m < 6; ++m)
    for (int row = 0; row < 8; ++row)
      for (int col = 0; col < 8; ++col) {
        const bool lit = ((modules[m].rows[static_cast<std::size_t>(row)] >> (7 - col)) & 1) != 0;
        const PixelPoint c = led_centre(modules[m].place, row, col, 340, 210);
        EXPECT_TRUE(same(img.at(c.x, c.y), lit ? kLedLit : kLedUnlit)) << m << ' ' << row << ' ' << col;
      }
}

TEST(LedPreview, TheFacesRightEyeIsOnTheViewersLeftAboveTheMouth) {
  const PixelPoint right_eye = led_centre(LedPlace::right_eye, 0, 0, 340, 210);
  const PixelPoint left_eye = led_centre(LedPlace::left_eye, 0, 0, 340, 210);
  const PixelPoint mouth0 = led_centre(LedPlace::mouth_0, 0, 0, 340, 210);
  const PixelPoint mouth3 = led_centre(LedPlace::mouth_3, 0, 7, 340, 210);
  EXPECT_LT(right_eye.x, left_eye.x);
  EXPECT_LT(right_eye.y, mouth0.y);
  EXPECT_LT(mouth0.x, right_eye.x);
  EXPECT_GT(mouth3.x, left_eye.x);
}

TEST(LedPreview, AShutDownModuleIsDark) {
  std::vector<LedModuleImage> modules(1);
  modules[0].rows.fill(0xFF);
  modules[0].on = false;
  const Image img = draw_led_face(modules, 340, 210);
  const PixelPoint c = led_centre(modules[0].place, 4, 4, 340, 210);
  EXPECT_TRUE(same(img.at(c.x, c.y), kLedUnlit));
}

TEST(ServoPreview, NeedleAtThePulseNeutralMarkAtNeutral) {
  std::vector<ServoGauge> servos = {{"jaw", 1300, 1700, 1400, 1600.0}, {"brow", 1000, 2000, 1500, 1000.0},
                                    {"eye", 1000, 2000, 1500, 2000.0}};
  const Image img = draw_servo_gauges(servos, 400, 240);
  for (std::size_t i = 0; i < servos.size(); ++i) {
    const GaugeBar bar = gauge_bar(i, servos.size(), 400, 240);
    const int x = gauge_x(bar, servos[i].min_us, servos[i].max_us, servos[i].pulse_us);
    EXPECT_TRUE(same(img.at(x, bar.y0 - 2), kGaugeNeedle)) << i;
    EXPECT_FALSE(same(img.at(x + 3, bar.y0 - 2), kGaugeNeedle)) << i;
    const int n = gauge_x(bar, servos[i].min_us, servos[i].max_us, servos[i].neutral_us);
    EXPECT_TRUE(same(img.at(n, bar.y1 + 4), kGaugeNeutral)) << i;
  }
  const GaugeBar jaw = gauge_bar(0, 3, 400, 240);
  EXPECT_EQ(gauge_x(jaw, 1300, 1700, 1600), jaw.x0 + static_cast<int>(std::lround(0.75 * (jaw.x1 - jaw.x0))));
  EXPECT_EQ(gauge_x(jaw, 1300, 1700, 1200), jaw.x0);  // clamped
}

}  // namespace
}  // namespace mien::sim
