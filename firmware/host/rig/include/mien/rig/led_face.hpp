// The LED face's pictures, drawn from the parameters each frame (no stored
// shapes): two 8x8 eyes (brow rows 0-1, eye rows 2-7: upper lid from the lid
// muscles, lower lid from the cheek raise, a 2x2 pupil placed by the gaze)
// and an 8x32 mouth whose upper and lower lips are parametric curves of the
// jaw, lip-corner (smile, frown, stretch), funneler and pressor parameters.
// Integer arithmetic only (the same pictures on every architecture).
// Convention: the viewer's view; the face's left eye is on the viewer's
// right. Eye rows: bit 7 = leftmost column. Mouth rows: bit 31 = leftmost.
#pragma once
#include <array>
#include <cstdint>

#include "mien/engine/engine.hpp"

namespace mien::rig {

struct FaceBitmaps {
  std::array<std::uint8_t, 8> left_eye{};   // the face's left eye
  std::array<std::uint8_t, 8> right_eye{};
  std::array<std::uint32_t, 8> mouth{};     // 32 columns per row
};

// Lip curves as drawn (Q8 rows and columns), for tests and docs.
struct MouthShape {
  std::int32_t half_width_left_q8 = 0, half_width_right_q8 = 0;  // columns from the centre
  std::int32_t corner_lift_left_q8 = 0, corner_lift_right_q8 = 0;  // rows up at the corners
  std::int32_t opening_q8 = 0;                                   // rows between the lips at the centre
  std::int32_t roundness_q8 = 0;                                 // 0 = parabola, 256 = ellipse (funneler)
};

MouthShape mouth_shape(const Frame& frame);
FaceBitmaps draw_face(const Frame& frame);

}  // namespace mien::rig
