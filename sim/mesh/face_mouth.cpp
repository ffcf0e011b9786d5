// The mouth's inside: the cavity behind the lips and the two rows of teeth
// (the lower row and the cavity's floor ride on the jaw).
#include <cstdint>
#include <vector>

#include "face_parts.hpp"

namespace mien::sim::face_parts {

// An ellipsoid (the mouth cavity) with outward-facing triangles.
void build_cavity(Builder& b, const Vec& centre, const Vec& radii) {
  constexpr Vec kCavity{0.24, 0.05, 0.06};
  constexpr int kSegments = 32, kStacks = 16;
  FaceMesh& m = b.mesh();
  const std::size_t first_index = m.indices.size();
  std::vector<std::uint32_t> prev, cur;
  for (int st = 0; st <= kStacks; ++st) {
    cur.clear();
    const math::SinCos pc = math::sin_cos(math::kPi * st / kStacks);
    for (int s = 0; s < kSegments; ++s) {
      const math::SinCos sc = math::sin_cos(2 * math::kPi * s / kSegments);
      const Vec p{centre.x + radii.x * pc.sin * sc.sin, centre.y + radii.y * pc.cos, centre.z + radii.z * pc.sin * sc.cos};
      const std::uint32_t v = b.vertex(p, kCavity, Part::mouth_interior);
      m.jaw_weight[v] = static_cast<float>(smoothstep(centre.y + 0.02, centre.y - 0.06, p.y));
      cur.push_back(v);
    }
    if (!prev.empty()) b.stitch_rings(prev, cur);
    prev = cur;
  }
  const glm::vec3 c = to_vec3(centre);
  b.orient_outward(first_index, [c](const glm::vec3&) { return c; });
}

// A row of teeth: a band on an arc around the vertical axis.
void build_teeth(Builder& b, double front_z, double y_top, double y_bottom, Part part) {
  constexpr Vec kTooth{0.93, 0.91, 0.84};
  constexpr Vec kGap{0.70, 0.66, 0.60};
  constexpr double kArcRadius = 0.24;
  constexpr int kSegments = 24;
  FaceMesh& m = b.mesh();
  const std::size_t first_index = m.indices.size();
  const double cz = front_z - kArcRadius;
  std::uint32_t prev_top = 0, prev_bottom = 0;
  for (int s = 0; s <= kSegments; ++s) {
    const double angle = math::degrees(-60.0 + 120.0 * s / kSegments);
    const math::SinCos sc = math::sin_cos(angle);
    const Vec colour = (s % 3 == 0) ? kGap : kTooth;  // a darker line between teeth
    const std::uint32_t top = b.vertex({kArcRadius * sc.sin, y_top, cz + kArcRadius * sc.cos}, colour, part);
    const std::uint32_t bottom = b.vertex({kArcRadius * sc.sin, y_bottom, cz + kArcRadius * sc.cos}, colour, part);
    if (part == Part::teeth_lower) m.jaw_weight[top] = m.jaw_weight[bottom] = 1.0f;
    if (s > 0) b.quad(prev_top, prev_bottom, bottom, top);
    prev_top = top;
    prev_bottom = bottom;
  }
  const glm::vec3 c(0.0f, static_cast<float>(y_top), static_cast<float>(cz));
  b.orient_outward(first_index, [c](const glm::vec3& p) { return glm::vec3(c.x, p.y, c.z); });
}


}  // namespace mien::sim::face_parts
