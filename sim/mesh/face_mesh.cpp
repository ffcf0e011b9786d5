// Generates the simulator's face: a skin grid (columns around the vertical
// axis, rows down the profile of head_profile.hpp) sculpted with compact
// polynomial bumps, split along the mouth line so the jaw can open it; and
// eyeballs, eyelids, a mouth cavity and teeth as separate parts. Everything
// is computed in double with + − × ÷ sqrt and portable_math, so the mesh is
// the same bits on every machine.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "head_profile.hpp"
#include "mien/sim/face_mesh.hpp"
#include "mien/sim/portable_math.hpp"

namespace mien::sim {
namespace {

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

glm::vec3 to_vec3(const Vec& v) { return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}; }

// Cubic Hermite through the profile keys, parametrised by height, with
// finite-difference tangents: smooth and free of overshoot at this spacing.
struct ProfileAt {
  double half_width, front, back;
};

double hermite(double p0, double p1, double m0, double m1, double h, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * h * m0 + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * h * m1;
}

double key_value(int i, int field) {
  const auto& k = profile::kKeys[i];
  return field == 0 ? k.half_width : (field == 1 ? k.front : k.back);
}

double tangent(int i, int field) {
  const int a = i > 0 ? i - 1 : i;
  const int b = i < profile::kKeyCount - 1 ? i + 1 : i;
  return (key_value(b, field) - key_value(a, field)) / (profile::kKeys[b].y - profile::kKeys[a].y);
}

ProfileAt profile_at(double y) {
  int i = 0;
  while (i < profile::kKeyCount - 2 && y < profile::kKeys[i + 1].y) ++i;
  const double y0 = profile::kKeys[i].y, y1 = profile::kKeys[i + 1].y;
  const double h = y1 - y0;
  const double t = math::clamp((y - y0) / h, 0.0, 1.0);
  double v[3];
  for (int f = 0; f < 3; ++f) v[f] = hermite(key_value(i, f), key_value(i + 1, f), tangent(i, f), tangent(i + 1, f), h, t);
  return {v[0] < 0 ? 0 : v[0], v[1] < 0 ? 0 : v[1], v[2] < 0 ? 0 : v[2]};
}

// How densely rows are spaced at height y (relative): the face gets most.
double row_density(double y) {
  const double face = smoothstep(-1.12, -0.95, y) * smoothstep(0.62, 0.40, y);
  const double neck = smoothstep(-1.35, -1.6, y);
  return 1.0 + 2.6 * face - 0.5 * neck;
}

// Row heights: equal steps of density-weighted arc length along the front
// profile, with the row nearest the mouth line moved onto it exactly.
std::vector<double> row_heights() {
  constexpr int kSamples = 4000;
  const double top = profile::kKeys[0].y, bottom = profile::kKeys[profile::kKeyCount - 1].y;
  std::vector<double> ys(kSamples + 1), arc(kSamples + 1, 0.0);
  for (int s = 0; s <= kSamples; ++s) ys[static_cast<std::size_t>(s)] = top + (bottom - top) * s / kSamples;
  for (int s = 1; s <= kSamples; ++s) {
    const auto us = static_cast<std::size_t>(s);
    const ProfileAt a = profile_at(ys[us - 1]), b = profile_at(ys[us]);
    const double dy = ys[us] - ys[us - 1];
    const double df = b.front - a.front, dw = b.half_width - a.half_width;
    const double ds = 0.5 * (std::sqrt(dy * dy + df * df) + std::sqrt(dy * dy + dw * dw));
    arc[us] = arc[us - 1] + ds * row_density(0.5 * (ys[us] + ys[us - 1]));
  }
  std::vector<double> rows(kRows);
  std::size_t s = 0;
  for (int r = 0; r < kRows; ++r) {
    const double target = arc[kSamples] * r / (kRows - 1);
    while (s < static_cast<std::size_t>(kSamples) && arc[s + 1] < target) ++s;
    const double span = arc[s + 1] - arc[s];
    const double t = span > 0 ? math::clamp((target - arc[s]) / span, 0.0, 1.0) : 0.0;
    rows[static_cast<std::size_t>(r)] = ys[s] + (ys[s + 1] - ys[s]) * t;
  }
  rows.front() = top;
  rows.back() = bottom;
  std::size_t nearest = 0;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (std::fabs(rows[r] - kMouthY) < std::fabs(rows[nearest] - kMouthY)) nearest = r;
  rows[nearest] = kMouthY;
  return rows;
}

// Column angles around the vertical axis: θ = 0 faces +z; the cubic warp
// puts 2.5× more columns at the front than a uniform grid would.
double column_angle(int j) {
  const double t = -1.0 + 2.0 * j / kColumns;
  return math::kPi * (0.4 * t + 0.6 * t * t * t);
}

double ellipse_bump(double x, double y, double cx, double cy, double rx, double ry) {
  const double u = (x - cx) / rx, v = (y - cy) / ry;
  return bump(u * u + v * v);
}

// The mouth line's vertical lip extents at |x| (upper, lower), 0 beyond the corners.
double lip_half(double ax, double height) {
  const double u = ax / kMouthCornerX;
  if (u >= 1) return 0;
  return height * std::sqrt(1 - u * u);
}

// Front features as a depth offset (+z) at (x, y) of the base surface.
double front_relief(double x, double y) {
  const double ax = std::fabs(x);
  double dz = 0;
  // Nose: a ridge from the bridge to the tip, a rounded tip, the wings.
  {
    const double t = math::clamp((0.14 - y) / 0.44, 0.0, 1.0);
    const double height = 0.03 + 0.19 * t * t;
    const double width = 0.05 + 0.035 * t;
    const double fade = smoothstep(0.26, 0.10, y) * smoothstep(-0.385, -0.30, y);
    dz += height * bump((x / width) * (x / width)) * fade;
    dz += 0.035 * ellipse_bump(x, y, 0, -0.285, 0.07, 0.06) * smoothstep(-0.39, -0.31, y);
    dz += 0.085 * ellipse_bump(ax, y, 0.075, -0.315, 0.055, 0.045) * smoothstep(-0.39, -0.33, y);
  }
  // Eye sockets, brow ridge, glabella, cheekbones, cheeks.
  dz -= 0.14 * ellipse_bump(ax, y, kEyeX, kEyeY, 0.20, 0.13);
  dz += 0.045 * ellipse_bump(ax, y, 0.28, 0.295, 0.24, 0.08);
  dz += 0.02 * ellipse_bump(x, y, 0, 0.22, 0.10, 0.10);
  dz += 0.05 * ellipse_bump(ax, y, 0.43, -0.10, 0.18, 0.14);
  dz += 0.03 * ellipse_bump(ax, y, 0.33, -0.32, 0.20, 0.20);
  // Muzzle, lips, the groove of the closed mouth, philtrum, chin.
  dz += 0.05 * ellipse_bump(x, y, 0, -0.55, 0.34, 0.30);
  dz += 0.045 * ellipse_bump(x, y, 0, kMouthY + 0.03, 0.27, 0.045);
  dz += 0.05 * ellipse_bump(x, y, 0, kMouthY - 0.035, 0.25, 0.05);
  dz -= 0.012 * ellipse_bump(x, y, 0, kMouthY, 0.26, 0.014);
  dz -= 0.02 * ellipse_bump(ax, y, kMouthCornerX, kMouthY, 0.045, 0.04);
  dz -= 0.007 * ellipse_bump(x, y, 0, -0.43, 0.022, 0.05);
  dz -= 0.02 * ellipse_bump(x, y, 0, -0.71, 0.14, 0.035);
  dz += 0.045 * ellipse_bump(x, y, 0, -0.86, 0.16, 0.10);
  return dz;
}

double skin_front_z(double x, double y) {
  const ProfileAt pr = profile_at(y);
  const double u = x / pr.half_width;
  return pr.front * std::sqrt(1 - u * u) + front_relief(x, y);
}

// Eye centres sit 0.10 behind the unsculpted surface: the front of the
// eyeball is then 2 mm in front of it, inside the socket, and the skin
// folds from the brow ridge and the cheek over the globe.
Vec eye_centre(int side) {
  const double x = side == 0 ? kEyeX : -kEyeX;
  const double base_z = skin_front_z(kEyeX, kEyeY) - front_relief(kEyeX, kEyeY);
  return {x, kEyeY, base_z - 0.10};
}

// A point's direction from an eye centre: azimuth about the vertical and
// elevation about the x axis, degrees (the inverse of eye_direction).
struct EyeAngles {
  double azimuth, elevation;
  bool front;  // in front of the eye's centre
};

EyeAngles eye_angles(const Vec& c, double x, double y, double z) {
  const double dx = x - c.x, dy = y - c.y, dz = z - c.z;
  const double az = math::atan2(dx, std::sqrt(dy * dy + dz * dz)) * 180.0 / math::kPi;
  const double el = math::atan2(dy, dz) * 180.0 / math::kPi;
  return {az, el, dz > 0};
}

// Smooth maximum (a blend over about k where a and b cross).
double smooth_max(double a, double b, double k) { return 0.5 * (a + b + std::sqrt((a - b) * (a - b) + k * k)); }

// The skin's depth over the eyes: the sculpted surface, or the globe at
// kSkinOverEye × the eye radius where that is further forward, blended so
// the brow and the cheek fold smoothly onto the eyelids.
double skin_over_eyes(double x, double y, double z) {
  constexpr double kRadius = kSkinOverEye * kEyeRadius, kFold = 0.006;
  for (int side = 0; side < 2; ++side) {
    const Vec c = eye_centre(side);
    const double r2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
    // The socket behind the lids is pressed in further, so the globe (not
    // the sculpted surface) is the skin over the whole opening of the lids.
    z -= 0.12 * ellipse_bump(x, y, c.x, c.y, 1.5 * kRadius, 1.3 * kRadius);
    if (r2 >= kRadius * kRadius) continue;
    z = smooth_max(z, c.z + std::sqrt(kRadius * kRadius - r2), kFold);
  }
  return z;
}

double opening_top(double az_deg);
double opening_bottom(double az_deg);
Vec eye_direction(double az_deg, double el_deg);

// Whether a rest-pose skin point lies over the opening between the lids.
bool over_eye_opening(const glm::vec3& p) {
  for (int side = 0; side < 2; ++side) {
    const Vec c = eye_centre(side);
    const double dx = p.x - c.x, dy = p.y - c.y, dz = p.z - c.z;
    if (dx * dx + dy * dy + dz * dz > 1.2 * 1.2 * kEyeRadius * kEyeRadius) continue;  // not on this globe
    const EyeAngles a = eye_angles(c, p.x, p.y, p.z);
    if (a.front && std::fabs(a.azimuth) < kOpeningAzimuthDeg && a.elevation < opening_top(a.azimuth) &&
        a.elevation > opening_bottom(a.azimuth))
      return true;
  }
  return false;
}

// The opening's edge: elevation bounds at an azimuth (degrees).
double opening_top(double az_deg) {
  const double u = az_deg / kOpeningAzimuthDeg;
  return kCanthusElevationDeg + (kOpeningTopDeg - kCanthusElevationDeg) * std::sqrt(std::fmax(0.0, 1 - u * u));
}
double opening_bottom(double az_deg) {
  const double u = az_deg / kOpeningAzimuthDeg;
  return kCanthusElevationDeg + (kOpeningBottomDeg - kCanthusElevationDeg) * std::sqrt(std::fmax(0.0, 1 - u * u));
}

// A skin point by an eye's opening moved onto the nearer edge of its almond,
// on the skin over the globe (vertically, or to the corner beyond it).
glm::vec3 onto_opening_edge(const glm::vec3& p) {
  const int side = p.x >= 0 ? 0 : 1;
  const Vec c = eye_centre(side);
  const EyeAngles a = eye_angles(c, p.x, p.y, p.z);
  const double limit = 0.98 * kOpeningAzimuthDeg;
  const double az = math::clamp(a.azimuth, -limit, limit);
  const double el = a.elevation > kCanthusElevationDeg ? opening_top(az) : opening_bottom(az);
  const Vec d = eye_direction(az, el);
  const double r = kSkinOverEye * kEyeRadius;
  return to_vec3({c.x + r * d.x, c.y + r * d.y, c.z + r * d.z});
}

// Skin colours.
constexpr Vec kSkin{0.87, 0.67, 0.56};
constexpr Vec kLip{0.70, 0.33, 0.34};
constexpr Vec kBrow{0.15, 0.09, 0.06};  // dark enough to read at thumbnail size
constexpr Vec kHair{0.22, 0.14, 0.09};
constexpr Vec kCheekBlush{0.88, 0.58, 0.52};

Vec mix(const Vec& a, const Vec& b, double t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
}

double hairline(double theta) {
  const double a = std::fabs(theta);
  return 0.80 - 0.42 * smoothstep(0.35, 1.25, a) - 0.95 * smoothstep(1.7, 2.7, a);
}

Vec skin_albedo(double x, double y, double theta, bool front) {
  const double ax = std::fabs(x);
  Vec c = kSkin;
  c = mix(c, kCheekBlush, 0.5 * ellipse_bump(ax, y, 0.38, -0.22, 0.16, 0.14));
  if (front) {
    // Lips: between the lip outlines above and below the mouth line.
    const double up = lip_half(ax, 0.058) + 0.012 * ellipse_bump(ax, 0, 0.05, 0, 0.035, 1);
    const double down = lip_half(ax, 0.065);
    double lip = 0;
    if (y >= kMouthY) lip = smoothstep(kMouthY + up + 0.006, kMouthY + up - 0.006, y);
    else lip = smoothstep(kMouthY - down - 0.006, kMouthY - down + 0.006, y);
    if (ax > kMouthCornerX + 0.01) lip = 0;
    c = mix(c, kLip, lip);
    // Brows: arcs above the eyes, thick at the inner end.
    const double brow_y = 0.295 + 0.035 * (1 - ((ax - 0.29) / 0.2) * ((ax - 0.29) / 0.2));
    const double along = (ax - 0.29) / 0.21;
    const double thick = 0.05 - 0.016 * math::clamp((ax - 0.12) / 0.36, 0.0, 1.0);
    const double across = (y - brow_y) / thick;
    const double brow = math::clamp(3.0 * bump(along * along) * bump(across * across), 0.0, 1.0);
    c = mix(c, kBrow, brow);
  }
  const double hair = smoothstep(hairline(theta) - 0.05, hairline(theta) + 0.05, y);
  c = mix(c, kHair, hair);
  return c;
}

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

// Jaw weights, head weights and lip sides of the skin from the rest
// positions; lower_lip holds the mouth row's lower copies (UINT32_MAX: none).
void skin_weights(FaceMesh& m, const std::vector<std::uint32_t>& lower_lip) {
  std::vector<bool> is_lower_copy(m.position.size(), false);
  for (const auto v : lower_lip)
    if (v != UINT32_MAX) is_lower_copy[v] = true;
  for (std::size_t v = 0; v < m.position.size(); ++v) {
    if (m.part[v] != Part::skin) continue;
    const glm::vec3 p = m.position[v];
    const double ax = std::fabs(p.x);
    const double d = is_lower_copy[v] ? 0.001 : kMouthY - static_cast<double>(p.y);  // > 0 below the line
    const double lateral = smoothstep(kMouthCornerX * 0.6, kMouthCornerX + 0.06, ax);
    const double band = 0.12 * lateral;
    double w = smoothstep(-band, band, d);
    w *= 1 - smoothstep(0.42, 0.62, ax);
    // Under the chin the weight fades over the whole underside, from the
    // chin's front to the throat, so a full opening stretches it evenly
    // instead of folding a pouch below the chin.
    w *= smoothstep(0.05, 0.62, static_cast<double>(p.z));
    w *= smoothstep(-1.3, -0.98, static_cast<double>(p.y));
    m.jaw_weight[v] = static_cast<float>(w);
    m.head_weight[v] = static_cast<float>(smoothstep(-1.75, -1.05, static_cast<double>(p.y)));
    double side = 0;
    if (d < 0 || (d == 0 && ax < kMouthCornerX)) side = 1;
    if (d > 0) side = -1;
    side *= (1 - smoothstep(kMouthCornerX, kMouthCornerX + 0.1, ax)) * smoothstep(0.2, 0.1, std::fabs(d)) *
            (p.z > 0.4f ? 1.0 : 0.0);
    m.lip_side[v] = static_cast<float>(side);
  }
}

void build_skin(Builder& b) {
  FaceMesh& m = b.mesh();
  const std::vector<double> rows = row_heights();
  std::size_t mouth_row = 0;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r] == kMouthY) mouth_row = r;
  const std::size_t first_index = m.indices.size();
  std::vector<std::uint32_t> grid(rows.size() * kColumns);
  std::vector<std::uint32_t> lower_lip(kColumns, UINT32_MAX);  // the mouth row's lower copies
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = rows[r];
    const ProfileAt pr = profile_at(y);
    for (int j = 0; j < kColumns; ++j) {
      const double theta = column_angle(j);
      const math::SinCos sc = math::sin_cos(theta);
      double x = pr.half_width * sc.sin;
      double z = (sc.cos >= 0 ? pr.front : pr.back) * sc.cos;
      const double front = smoothstep(0.15, 0.55, sc.cos);
      z += front * front_relief(x, y);
      if (sc.cos > 0.3) z = skin_over_eyes(x, y, z);
      // Ears: flat lobes on the sides.
      const double ear = 0.09 * ellipse_bump(y, z, 0.05, -0.04, 0.17, 0.11) * smoothstep(0.6, 0.9, std::fabs(sc.sin));
      x += (x >= 0 ? ear : -ear);
      // Hair stands off the scalp a little.
      const double hair = smoothstep(hairline(theta) - 0.03, hairline(theta) + 0.05, y);
      x += sc.sin * 0.03 * hair;
      z += sc.cos * 0.03 * hair;
      if (r == 0) x = z = 0;  // the crown is one point
      const Vec p{x, y, z};
      const Vec albedo = skin_albedo(x, y, theta, sc.cos > 0.3);
      const std::uint32_t v = b.vertex(p, albedo, Part::skin);
      grid[r * kColumns + static_cast<std::size_t>(j)] = v;
      if (r == mouth_row && sc.cos > 0 && std::fabs(x) < kMouthCornerX) {
        lower_lip[static_cast<std::size_t>(j)] = b.vertex(p, albedo, Part::skin);
      }
    }
  }
  // Quads; the one row below the mouth line takes the lower copies. Those
  // over an eye's opening are left out, and the vertices on the edge of
  // what is left move onto the opening's almond (a smooth edge, not the
  // grid's steps, where a closed lid meets the skin).
  const auto corners = [&](std::size_t r, int j) {
    const auto uj = static_cast<std::size_t>(j), uk = static_cast<std::size_t>((j + 1) % kColumns);
    std::array<std::uint32_t, 4> q{grid[r * kColumns + uj], grid[(r + 1) * kColumns + uj],
                                   grid[(r + 1) * kColumns + uk], grid[r * kColumns + uk]};
    if (r == mouth_row) {
      if (lower_lip[uj] != UINT32_MAX) q[0] = lower_lip[uj];
      if (lower_lip[uk] != UINT32_MAX) q[3] = lower_lip[uk];
    }
    return q;
  };
  std::vector<bool> open(rows.size() * kColumns, false), in_open(m.position.size(), false),
      in_kept(m.position.size(), false);
  for (std::size_t r = 0; r + 1 < rows.size(); ++r)
    for (int j = 0; j < kColumns; ++j) {
      const auto q = corners(r, j);
      const glm::vec3 centroid = 0.25f * (m.position[q[0]] + m.position[q[1]] + m.position[q[2]] + m.position[q[3]]);
      open[r * kColumns + static_cast<std::size_t>(j)] = over_eye_opening(centroid);
      for (const auto v : q) (over_eye_opening(centroid) ? in_open : in_kept)[v] = true;
    }
  for (std::size_t v = 0; v < m.position.size(); ++v)
    if (in_open[v] && in_kept[v]) m.position[v] = onto_opening_edge(m.position[v]);
  for (std::size_t r = 0; r + 1 < rows.size(); ++r)
    for (int j = 0; j < kColumns; ++j) {
      if (open[r * kColumns + static_cast<std::size_t>(j)]) continue;
      const auto q = corners(r, j);
      // Split along mirrored diagonals on the two sides of the face, so the
      // mesh (and where the lids and the skin over the eyes meet) is
      // left-right symmetric.
      if (j < kColumns / 2) {
        b.triangle(q[0], q[1], q[3]);
        b.triangle(q[1], q[2], q[3]);
      } else {
        b.quad(q[0], q[1], q[2], q[3]);
      }
    }
  b.orient_outward(first_index, [](const glm::vec3& c) {
    return glm::vec3(0.0f, glm::clamp(c.y, -1.9f, 0.7f), c.y < -1.0f ? -0.03f : 0.0f);
  });
  skin_weights(m, lower_lip);
}

// Direction in an eye's frame: azimuth about the vertical, then elevation
// about the x axis (degrees), so a lid's rotation is a shift in elevation.
Vec eye_direction(double az_deg, double el_deg) {
  const math::SinCos a = math::sin_cos(math::degrees(az_deg));
  const math::SinCos e = math::sin_cos(math::degrees(el_deg));
  return {a.sin, a.cos * e.sin, a.cos * e.cos};
}

struct Ring {
  double polar_deg;  // angle from the eye's forward axis
  Vec colour;
};

void build_eyeball(Builder& b, const Vec& centre, Part part) {
  constexpr Vec kPupil{0.03, 0.03, 0.035};
  constexpr Vec kIrisInner{0.33, 0.47, 0.60};
  constexpr Vec kIrisOuter{0.18, 0.30, 0.43};
  constexpr Vec kSclera{0.95, 0.93, 0.90};
  constexpr Vec kScleraBack{0.80, 0.70, 0.68};
  const Ring rings[] = {{0, kPupil},        {6, kPupil},        {12, kPupil},  {12, kIrisInner}, {19, kIrisInner},
                        {25, kIrisOuter},   {28, kIrisOuter},   {28, kSclera}, {36, kSclera},    {46, kSclera},
                        {58, kSclera},      {72, kSclera},      {88, kSclera}, {110, kScleraBack}, {140, kScleraBack},
                        {180, kScleraBack}};
  constexpr int kSegments = 36;
  FaceMesh& m = b.mesh();
  const std::size_t first_index = m.indices.size();
  std::vector<std::uint32_t> prev, cur;
  for (const Ring& ring : rings) {
    cur.clear();
    const math::SinCos pc = math::sin_cos(math::degrees(ring.polar_deg));
    for (int s = 0; s < kSegments; ++s) {
      const math::SinCos sc = math::sin_cos(2 * math::kPi * s / kSegments);
      const Vec p{centre.x + kEyeRadius * pc.sin * sc.cos, centre.y + kEyeRadius * pc.sin * sc.sin,
                  centre.z + kEyeRadius * pc.cos};
      cur.push_back(b.vertex(p, ring.colour, part));
    }
    if (!prev.empty() && ring.polar_deg != 0) {
      for (int s = 0; s < kSegments; ++s) {
        const auto u = static_cast<std::size_t>(s), w = static_cast<std::size_t>((s + 1) % kSegments);
        b.quad(prev[u], cur[u], cur[w], prev[w]);
      }
    }
    prev = cur;
  }
  const glm::vec3 c = to_vec3(centre);
  b.orient_outward(first_index, [c](const glm::vec3&) { return c; });
}

// A lid margin's elevation at an azimuth (degrees): the rest value in the
// lid's middle, falling to the corner's elevation at ±kCanthusAzimuthDeg
// (and staying there beyond, where the two lids overlap).
double margin_elevation(double az_deg, bool upper) {
  const double u = math::clamp(az_deg / kCanthusAzimuthDeg, -1.0, 1.0);
  const double middle = upper ? kUpperLidRestDeg : kLowerLidRestDeg;
  return kCanthusElevationDeg + (middle - kCanthusElevationDeg) * std::sqrt(1 - u * u);
}

Vec on_eye(const Vec& centre, double radius, double az_deg, double el_deg) {
  const Vec d = eye_direction(az_deg, el_deg);
  return {centre.x + radius * d.x, centre.y + radius * d.y, centre.z + radius * d.z};
}

constexpr int kLidAzimuths = 28;
double lid_azimuth(int a) { return -84.0 + 168.0 * a / kLidAzimuths; }

// A lid: a shell just outside the skin over the globe, from its margin
// (tucked against the eyeball, where the lash line is) over the top (or
// bottom) of the eye, where it slides under the skin of the brow or cheek.
// Skin-coloured, so only the margin, the crease and the lashes show; the
// upper lid's crease is a darker band 30–40° (8–10 mm) above its margin.
void build_lid(Builder& b, const Vec& centre, Part part, bool upper) {
  constexpr Vec kLidSkin = kSkin;
  constexpr Vec kTarsus{0.86, 0.62, 0.54};  // the rim by the margin, a little pinker
  constexpr Vec kCrease{0.60, 0.42, 0.36};
  constexpr Vec kLashLine{0.10, 0.06, 0.05};
  constexpr Vec kLowerRim{0.74, 0.50, 0.46};
  constexpr int kBands = 16;
  FaceMesh& m = b.mesh();
  const std::size_t first_index = m.indices.size();
  const double margin_radius = upper ? kUpperLidRadius : kLowerLidRadius;
  const double tail_radius = upper ? kUpperLidTail : kLowerLidTail;
  const double sink_end_deg = upper ? 25.0 : 15.0;
  const double away = upper ? 1.0 : -1.0;  // towards the lid's far side
  std::vector<std::uint32_t> prev, cur;
  for (int band = -1; band <= kBands; ++band) {
    cur.clear();
    for (int a = 0; a <= kLidAzimuths; ++a) {
      const double az = lid_azimuth(a), edge = margin_elevation(az, upper);
      // band −1: the margin against the eyeball; 0: the margin's front; then
      // the lid, finely near the margin (the crease) and coarser beyond.
      const double t = band < 0 ? 0.0 : static_cast<double>(band) / kBands;
      const double el = band < 0 ? edge - away * 0.5 : edge + away * 150.0 * t * t * 0.6 + away * 60.0 * t;
      const double above = std::fabs(el - edge);
      Vec colour = kLidSkin;
      if (band <= 0) colour = upper ? kLashLine : kLowerRim;
      else {
        colour = mix(kTarsus, kLidSkin, smoothstep(4.0, sink_end_deg, above));
        if (upper) colour = mix(colour, kCrease, 0.6 * ellipse_bump(above, 0, 30.0, 0, 7.0, 1));
      }
      const double radius =
          band < 0 ? 1.003 : margin_radius + (tail_radius - margin_radius) * smoothstep(3.0, sink_end_deg, above);
      cur.push_back(b.vertex(on_eye(centre, radius * kEyeRadius, az, el), colour, part));
    }
    if (!prev.empty()) {
      for (int a = 0; a < kLidAzimuths; ++a) {
        const auto u = static_cast<std::size_t>(a), w = static_cast<std::size_t>(a + 1);
        b.quad(prev[u], cur[u], cur[w], prev[w]);
      }
    }
    prev = cur;
  }
  const glm::vec3 c = to_vec3(centre);
  b.orient_outward(first_index, [c](const glm::vec3&) { return c; });
}

// Upper lashes: a dark fringe from the margin, out and up, longest in the
// middle (about 2 mm in projection); both windings, so both sides draw.
void build_lashes(Builder& b, const Vec& centre, Part part) {
  constexpr Vec kLash{0.06, 0.04, 0.035};
  constexpr double kLength = 0.022;
  const double root = kUpperLidRadius * kEyeRadius;
  std::uint32_t prev_root = 0, prev_tip = 0;
  for (int a = 0; a <= kLidAzimuths; ++a) {
    const double az = lid_azimuth(a), edge = margin_elevation(az, true);
    const double u = math::clamp(az / kCanthusAzimuthDeg, -1.0, 1.0);
    const double length = kLength * (0.35 + 0.65 * (1 - u * u));
    const std::uint32_t r = b.vertex(on_eye(centre, root, az, edge), kLash, part);
    const std::uint32_t t = b.vertex(on_eye(centre, root + length, az, edge + 9.0), kLash, part);
    if (a > 0) {
      b.quad(prev_root, r, t, prev_tip);
      b.quad(prev_root, prev_tip, t, r);
    }
    prev_root = r;
    prev_tip = t;
  }
}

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
    if (!prev.empty()) {
      for (int s = 0; s < kSegments; ++s) {
        const auto u = static_cast<std::size_t>(s), w = static_cast<std::size_t>((s + 1) % kSegments);
        b.quad(prev[u], cur[u], cur[w], prev[w]);
      }
    }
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

}  // namespace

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
  build_cavity(b, {0, kMouthY - 0.03, lips_z - 0.36}, {0.27, 0.15, 0.22});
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
