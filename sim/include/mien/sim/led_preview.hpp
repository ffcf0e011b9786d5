// A picture of an LED face: six MAX7219 8x8 modules (two eyes over an 8x32
// mouth) with every LED drawn lit or unlit, as the modules show the rows
// they latched. The caller passes what each module shows (the MAX7219
// model's decode of the bytes the driver sent) and where the board's chain
// puts it; this draws, knowing nothing of boards or GPIO.
//
// Geometry, in LED pitches p = min(width / 34, height / 21) pixels, the
// panel centred: the mouth modules k = 0..3 (left to right as the viewer
// sees them) at LED columns 1 + 8k .. 8 + 8k, rows 11..18; the face's right
// eye (the viewer's left) at columns 5..12 and its left eye at 21..28, rows
// 1..8. Within a module, row 0 is the top and bit 7 of a row the leftmost
// LED, as the modules are mounted. Labels (module name and chain position)
// sit under each row of modules.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mien/sim/image.hpp"

namespace mien::sim {

enum class LedPlace : std::uint8_t { left_eye, right_eye, mouth_0, mouth_1, mouth_2, mouth_3 };
const char* led_place_name(LedPlace place);  // "left_eye", ... "mouth_3"

struct LedModuleImage {
  LedPlace place = LedPlace::mouth_0;
  std::size_t chain_index = 0;         // 0 = the module wired to DIN
  std::array<std::uint8_t, 8> rows{};  // row 0 top; bit 7 leftmost
  bool on = true;                      // false: shut down (every LED dark)
};

inline constexpr Rgb kLedLit{255, 52, 36};
inline constexpr Rgb kLedUnlit{58, 24, 22};

struct PixelPoint {
  int x = 0, y = 0;
};
// The centre pixel of LED (row, col) of a module placed at place.
PixelPoint led_centre(LedPlace place, int row, int col, int width, int height);
// LED radius in pixels (each LED is a disc of this radius about its centre).
int led_radius(int width, int height);

Image draw_led_face(std::span<const LedModuleImage> modules, int width, int height);

}  // namespace mien::sim
