// The parts of the simulator's face mesh, built in face_skin.cpp (the
// skin grid: head, features, hair, the jaw's and the lips' weights),
// face_eyes.cpp (eyeballs, lids, lashes and the opening between the lids)
// and face_mouth.cpp (mouth cavity, teeth); face_mesh.cpp puts them
// together. Internal to sim/mesh. Everything is computed in double with
// + − × ÷ sqrt and portable_math, so the mesh is the same bits on every
// machine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "mien/sim/face_mesh.hpp"
#include "mien/sim/portable_math.hpp"

namespace mien::sim::face_parts {

using math::bump;
using math::smoothstep;

// Grid resolution: columns around the head (denser at the front), rows from
// the crown down the neck (denser over the face).
constexpr int kColumns = 96;
constexpr int kRows = 136;

// Feature placement (head units).
constexpr double kEyeX = 0.30, kEyeY = 0.115;
constexpr double kEyeRadius = 0.122;
constexpr double kMouthY = -0.52;
constexpr double kMouthCornerX = 0.225;
// The lids (reference-data.md "The eye at rest"): the iris's edge is at 28°
// from the eye's forward axis, so an upper margin at 19° in the middle of
// the lid covers the top ~15 % of the iris (1.4 mm of 11.5) and a lower
// margin at −27° meets its lower edge: no white above or below. The
// margins meet at the corners (azimuth ±70°, elevation −3°), which with the
// eyeball's curvature makes the almond of a 9.6 mm × 24 mm fissure.
constexpr double kUpperLidRestDeg = 19.0;  // margin elevation in the lid's middle, degrees
constexpr double kLowerLidRestDeg = -27.0;
constexpr double kCanthusAzimuthDeg = 70.0, kCanthusElevationDeg = -3.0;
// Radii as multiples of the eyeball's: the skin over the eye lies on the
// globe at 1.04 (so the eyeball never pokes through it, and the skin's
// flat triangles, which cut up to 0.02 inside the sphere where it is
// oblique to the grid, stay outside the lids). A lid stands off the eyeball
// at its margin (1.065 upper, 1.055 lower: in front of that skin) and
// within 25° (upper) or 15° (lower) sinks to 1.012 or 1.008, behind the
// skin: the rim by the margin is all of a lid that shows, and where it
// slides under the skin it has the skin's colour and (on the same globe)
// the skin's shading. The upper lid passes over the lower where they meet.
constexpr double kSkinOverEye = 1.04;
constexpr double kUpperLidRadius = 1.065, kLowerLidRadius = 1.055;
constexpr double kUpperLidTail = 1.012, kLowerLidTail = 1.008;
// The skin over the opening between the lids is left out: an almond over
// each eye from −34° to 40° elevation in the middle, meeting at ±72°
// azimuth, a little beyond where the lids meet (±70°), so the lids always
// cover its edge.
constexpr double kOpeningAzimuthDeg = 72.0, kOpeningTopDeg = 40.0, kOpeningBottomDeg = -34.0;

struct Vec {
  double x, y, z;
};

inline glm::vec3 to_vec3(const Vec& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

inline double ellipse_bump(double x, double y, double cx, double cy, double rx, double ry) {
  const double u = (x - cx) / rx, v = (y - cy) / ry;
  return bump(u * u + v * v);
}

inline Vec mix(const Vec& a, const Vec& b, double t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
}

// Skin colours (the lids' skin is the same).
inline constexpr Vec kSkin{0.87, 0.67, 0.56};
inline constexpr Vec kLip{0.70, 0.33, 0.34};
inline constexpr Vec kBrow{0.15, 0.09, 0.06};  // dark enough to read at thumbnail size
inline constexpr Vec kHair{0.22, 0.14, 0.09};
inline constexpr Vec kCheekBlush{0.88, 0.58, 0.52};

class Builder {
 public:
  explicit Builder(FaceMesh& m) : m_(m) {}

  std::uint32_t vertex(const Vec& p, const Vec& albedo, Part part) {
    m_.position.push_back(to_vec3(p));
    m_.albedo.push_back(to_vec3(albedo));
    m_.part.push_back(part);
    m_.jaw_weight.push_back(0.0f);
    m_.head_weight.push_back(1.0f);
    m_.lip_side.push_back(0.0f);
    return static_cast<std::uint32_t>(m_.position.size() - 1);
  }

  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m_.indices.push_back(a);
    m_.indices.push_back(b);
    m_.indices.push_back(c);
  }

  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }

  // Joins two rings of vertices of the same length with a band of quads,
  // vertex u of one to vertex u of the other; a closed ring also joins its
  // last vertex to its first, an open one (a strip's rows) does not.
  void stitch_rings(const std::vector<std::uint32_t>& prev, const std::vector<std::uint32_t>& cur,
                    bool closed = true) {
    const std::size_t n = cur.size(), bands = closed ? n : n - 1;
    for (std::size_t u = 0; u < bands; ++u) {
      const std::size_t w = (u + 1) % n;
      quad(prev[u], cur[u], cur[w], prev[w]);
    }
  }

  // Flips triangles from first_index on whose normal points towards centre_of(centroid).
  template <typename Centre>
  void orient_outward(std::size_t first_index, Centre centre_of) {
    for (std::size_t i = first_index; i + 2 < m_.indices.size(); i += 3) {
      const glm::vec3 a = m_.position[m_.indices[i]], b = m_.position[m_.indices[i + 1]],
                      c = m_.position[m_.indices[i + 2]];
      const glm::vec3 n = glm::cross(b - a, c - a);
      const glm::vec3 centroid = (a + b + c) / 3.0f;
      if (glm::dot(n, centroid - centre_of(centroid)) < 0) std::swap(m_.indices[i + 1], m_.indices[i + 2]);
    }
  }

  FaceMesh& mesh() { return m_; }

 private:
  FaceMesh& m_;
};

// face_skin.cpp: front features as a depth offset (+z) at (x, y) of the
// base surface; the sculpted surface's depth at (x, y); the skin grid.
double front_relief(double x, double y);
double skin_front_z(double x, double y);
void build_skin(Builder& b);

// A point's direction from an eye centre: azimuth about the vertical and
// elevation about the x axis, degrees (the inverse of eye_direction).
struct EyeAngles {
  double azimuth, elevation;
  bool front;  // in front of the eye's centre
};

// face_eyes.cpp: an eye's centre (side 0 at +x), a point's direction from
// it, a direction from its angles; whether a rest-pose skin point lies over
// the opening between the lids, and such a point moved onto its edge.
Vec eye_centre(int side);
EyeAngles eye_angles(const Vec& c, double x, double y, double z);
Vec eye_direction(double az_deg, double el_deg);
bool over_eye_opening(const glm::vec3& p);
glm::vec3 onto_opening_edge(const glm::vec3& p);
void build_eyeball(Builder& b, const Vec& centre, Part part);
void build_lid(Builder& b, const Vec& centre, Part part, bool upper);
void build_lashes(Builder& b, const Vec& centre, Part part);

// face_mouth.cpp: the mouth cavity (an ellipsoid) and a row of teeth.
void build_cavity(Builder& b, const Vec& centre, const Vec& radii);
void build_teeth(Builder& b, double front_z, double y_top, double y_bottom, Part part);

}  // namespace mien::sim::face_parts
