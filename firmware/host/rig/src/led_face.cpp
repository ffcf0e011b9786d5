#include "mien/rig/led_face.hpp"

#include <algorithm>

#include "mien/engine/params.hpp"

namespace mien::rig {
namespace {

// A parameter as Q8 (0..256 for muscles, -256..256 for angles).
std::int32_t q8(const Frame& f, Param p) { return (f.value[index(p)] + (1 << 5)) >> 6; }
std::int32_t avg(const Frame& f, Param a, Param b) { return (q8(f, a) + q8(f, b) + 1) / 2; }
std::int32_t round_q8(std::int32_t v) { return v >= 0 ? (v + 128) >> 8 : -((-v + 128) >> 8); }

std::int32_t isqrt(std::int32_t v) {
  if (v <= 0) return 0;
  std::int32_t r = 0;
  while ((r + 1) * (r + 1) <= v) ++r;
  return r;
}

// One eye. inner_on_left: the eye's inner (nose) end is at the low columns
// (the face's left eye, seen by the viewer on the right).
std::array<std::uint8_t, 8> draw_eye(const Frame& f, bool left, bool inner_on_left) {
  const Param palp = left ? Param::orbicularis_oculi_palpebralis_l : Param::orbicularis_oculi_palpebralis_r;
  const Param lev = left ? Param::levator_palpebrae_superioris_l : Param::levator_palpebrae_superioris_r;
  const Param orb = left ? Param::orbicularis_oculi_orbitalis_l : Param::orbicularis_oculi_orbitalis_r;
  const Param fmed = left ? Param::frontalis_medialis_l : Param::frontalis_medialis_r;
  const Param flat = left ? Param::frontalis_lateralis_l : Param::frontalis_lateralis_r;
  const Param corr = left ? Param::corrugator_supercilii_l : Param::corrugator_supercilii_r;
  const Param dsup = left ? Param::depressor_supercilii_l : Param::depressor_supercilii_r;

  std::array<std::uint8_t, 8> rows{};
  // The eyeball: a rounded block on rows 2..7.
  constexpr std::uint8_t kBall[8] = {0, 0, 0x3C, 0x7E, 0x7E, 0x7E, 0x7E, 0x3C};
  // Upper lid row: 3 at rest, 2 wide open (levator), 7 shut (palpebralis).
  const std::int32_t lid_q8 = std::clamp(3 * 256 + 4 * q8(f, palp) - q8(f, lev), 2 * 256, 7 * 256);
  const std::int32_t lid = round_q8(lid_q8);
  // Lower lid: the cheek raise (orbitalis) pushes it up by up to 2 rows.
  const std::int32_t bottom = 7 - round_q8(2 * q8(f, orb));
  if (lid >= 7 || lid > bottom) {
    rows[static_cast<std::size_t>(std::min<std::int32_t>(bottom, 7))] = 0x7E;  // shut: a lid line
  } else {
    for (std::int32_t r = lid; r <= bottom; ++r) rows[static_cast<std::size_t>(r)] = kBall[r];
    // Pupil 2x2: columns 3-4 centred, +-2 by yaw (+ = viewer's right); rows 4-5, +-1 by pitch (+ = up).
    const std::int32_t pc = 3 + round_q8(2 * q8(f, Param::eye_yaw));
    const std::int32_t pr = std::clamp(4 - round_q8(q8(f, Param::eye_pitch)), lid, 6);
    const auto mask = static_cast<std::uint8_t>(0xC0u >> static_cast<unsigned>(std::clamp(pc, 1, 5)));
    for (std::int32_t r = pr; r <= pr + 1 && r <= bottom; ++r)
      rows[static_cast<std::size_t>(r)] = static_cast<std::uint8_t>(rows[static_cast<std::size_t>(r)] & ~mask);
  }
  // Brows: inner and outer halves (3 columns each) on row 0 raised or row 1;
  // lowered (corrugator, depressor supercilii) the inner end drops into row 2.
  const std::int32_t inner = q8(f, fmed) - q8(f, corr) - q8(f, dsup);
  const std::int32_t outer = q8(f, flat) - q8(f, corr) / 2;
  const auto half = [&](bool inner_half) -> std::uint8_t {
    const bool low_cols = inner_half == inner_on_left;
    return low_cols ? 0x70 : 0x0E;  // columns 1-3 or 4-6
  };
  const auto place = [&](std::int32_t raise, bool inner_half) {
    const std::uint8_t bits = half(inner_half);
    if (raise > 77) rows[0] |= bits;  // > 0.3
    else rows[1] |= bits;
    if (raise < -77 && inner_half) {  // frown: the inner end drops
      const std::uint8_t end = inner_on_left ? 0x40 : 0x02;
      rows[1] = static_cast<std::uint8_t>(rows[1] & ~end);
      rows[2] |= end;
    }
  };
  place(inner, true);
  place(outer, false);
  return rows;
}

}  // namespace

MouthShape mouth_shape(const Frame& f) {
  MouthShape m;
  const std::int32_t jaw = q8(f, Param::masseter);
  const std::int32_t funnel = q8(f, Param::orbicularis_oris_funneler);
  const std::int32_t press = q8(f, Param::orbicularis_oris_pressor);
  const std::int32_t upper_raise = avg(f, Param::levator_labii_superioris_l, Param::levator_labii_superioris_r);
  const std::int32_t lower_down = avg(f, Param::depressor_labii_l, Param::depressor_labii_r);
  const std::int32_t chin_up = avg(f, Param::mentalis_l, Param::mentalis_r);
  const auto side = [&](bool left, std::int32_t& half_width, std::int32_t& lift) {
    const std::int32_t smile = q8(f, left ? Param::zygomatic_major_l : Param::zygomatic_major_r) +
                               q8(f, left ? Param::zygomatic_minor_l : Param::zygomatic_minor_r) / 2;
    const std::int32_t frown = q8(f, left ? Param::triangularis_l : Param::triangularis_r);
    const std::int32_t stretch = q8(f, left ? Param::risorius_l : Param::risorius_r);
    // Columns from the centre: 10 at rest, wider with stretch and smile, narrow when funnelled.
    half_width = std::clamp(10 * 256 + 4 * stretch + 2 * smile - 6 * funnel - press, 3 * 256, 16 * 256);
    // Rows up at the corner: smile lifts, triangularis pulls down.
    lift = std::clamp((5 * smile - 4 * frown) / 2, -3 * 256, 3 * 256);
  };
  side(true, m.half_width_left_q8, m.corner_lift_left_q8);
  side(false, m.half_width_right_q8, m.corner_lift_right_q8);
  // Rows between the lips at the centre: the jaw opens, the pressor seals.
  m.opening_q8 = std::clamp((11 * jaw) / 2 + funnel + upper_raise + lower_down - 4 * press - chin_up, 0, 6 * 256 + 128);
  m.roundness_q8 = funnel;
  return m;
}

FaceBitmaps draw_face(const Frame& f) {
  FaceBitmaps b;
  b.left_eye = draw_eye(f, true, true);
  b.right_eye = draw_eye(f, false, false);
  const MouthShape m = mouth_shape(f);
  constexpr std::int32_t kMidRow = 3 * 256 + 128;  // 3.5 rows (Q8)
  std::int32_t prev_upper = -1, prev_lower = -1;
  for (std::int32_t x = 0; x < 32; ++x) {
    // Columns right of the centre are the face's left side (the viewer's view).
    const std::int32_t dx = (2 * x + 1 - 32) * 128;  // Q8 columns from the centre
    const bool left = dx > 0;
    const std::int32_t w = left ? m.half_width_left_q8 : m.half_width_right_q8;
    const std::int32_t lift = left ? m.corner_lift_left_q8 : m.corner_lift_right_q8;
    const std::int32_t adx = dx < 0 ? -dx : dx;
    if (adx > w) {
      prev_upper = prev_lower = -1;
      continue;
    }
    const std::int32_t u = (adx * 256) / w;  // Q8, 0..256 across the half
    const std::int32_t u2 = (u * u) >> 8;
    // Lip shape across: parabola 1 - u², blended towards an ellipse sqrt(1 - u²) by the funneler.
    const std::int32_t parabola = 256 - u2;
    const std::int32_t ellipse = isqrt((256 - u2) * 256);
    const std::int32_t shape = (parabola * (256 - m.roundness_q8) + ellipse * m.roundness_q8) >> 8;
    const std::int32_t mid = kMidRow - ((lift * u2) >> 8);
    const std::int32_t half_open = (m.opening_q8 * shape) >> 9;
    const std::int32_t upper = std::clamp(round_q8(mid - half_open), 0, 7);
    const std::int32_t lower = std::clamp(round_q8(mid + half_open), 0, 7);
    const std::uint32_t bit = 1u << (31 - x);
    const auto span = [&](std::int32_t from, std::int32_t to) {
      if (from > to) std::swap(from, to);
      for (std::int32_t r = from; r <= to; ++r) b.mouth[static_cast<std::size_t>(r)] |= bit;
    };
    // Closed lips meet on one row; otherwise an upper and a lower curve.
    const std::int32_t lower_row = half_open < 96 ? upper : lower;
    // Join to the previous column so steep parts of the curve stay connected.
    span(upper, prev_upper >= 0 ? (prev_upper + upper) / 2 : upper);
    span(lower_row, prev_lower >= 0 ? (prev_lower + lower_row + 1) / 2 : lower_row);
    prev_upper = upper;
    prev_lower = lower_row;
  }
  return b;
}

}  // namespace mien::rig
