// Generates the simulator's face: a skin grid (columns around the vertical
// axis, rows down the profile of head_profile.hpp) sculpted with compact
// polynomial bumps, split along the mouth line so the jaw can open it; and
// eyeballs, eyelids, a mouth cavity and teeth as separate parts
// (face_parts.hpp says which file builds which).
#include <cstddef>

#include "face_parts.hpp"
#include "mien/sim/face_mesh.hpp"

namespace mien::sim {

using namespace face_parts;

FaceMesh build_face_mesh() {
  FaceMesh m;
  Builder b(m);
  build_skin(b);
  const Vec eye_l = eye_centre(0), eye_r = eye_centre(1);
  build_eyeball(b, eye_l, Part::eye_l);
  build_eyeball(b, eye_r, Part::eye_r);
  build_lid(b, eye_l, Part::upper_lid_l, true);
  build_lid(b, eye_r, Part::upper_lid_r, true);
  build_lid(b, eye_l, Part::lower_lid_l, false);
  build_lid(b, eye_r, Part::lower_lid_r, false);
  build_lashes(b, eye_l, Part::upper_lid_l);
  build_lashes(b, eye_r, Part::upper_lid_r);
  const double lips_z = skin_front_z(0, kMouthY);
  // The cavity reaches past the corners (0.225) and well above and below
  // the mouth line: a smile raises the corners and fear stretches them
  // outwards, and where the lips part there, anything narrower showed the
  // background through the mouth.
  build_cavity(b, {0, kMouthY - 0.03, lips_z - 0.36}, {0.36, 0.19, 0.22});
  build_teeth(b, lips_z - 0.075, kMouthY + 0.065, kMouthY - 0.004, Part::teeth_upper);
  build_teeth(b, lips_z - 0.085, kMouthY - 0.008, kMouthY - 0.06, Part::teeth_lower);
  for (std::size_t v = 0; v < m.position.size(); ++v)
    if (m.part[v] != Part::skin) m.head_weight[v] = 1.0f;

  FaceLandmarks& l = m.landmarks;
  l.eye_centre[0] = to_vec3(eye_l);
  l.eye_centre[1] = to_vec3(eye_r);
  l.eye_radius = static_cast<float>(kEyeRadius);
  l.mouth_y = static_cast<float>(kMouthY);
  l.mouth_corner_x = static_cast<float>(kMouthCornerX);
  l.mouth_front_z = static_cast<float>(lips_z);
  l.nose_tip = to_vec3({0, -0.29, skin_front_z(0, -0.29)});
  l.chin_y = -0.98f;
  l.upper_lid_rest_deg = static_cast<float>(kUpperLidRestDeg);
  l.lower_lid_rest_deg = static_cast<float>(kLowerLidRestDeg);
  return m;
}

}  // namespace mien::sim
