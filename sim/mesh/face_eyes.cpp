// The eyes: eyeballs (pupil, iris, sclera rings), the upper and lower lids
// as anatomy (a margin against the globe, a crease, a tail under the skin),
// the upper lashes, and the almond of the opening between the lids that the
// skin leaves out.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "face_parts.hpp"

namespace mien::sim::face_parts {
namespace {

double opening_top(double az_deg);
double opening_bottom(double az_deg);

// The opening's edge: elevation bounds at an azimuth (degrees).
double opening_top(double az_deg) {
  const double u = az_deg / kOpeningAzimuthDeg;
  return kCanthusElevationDeg + (kOpeningTopDeg - kCanthusElevationDeg) * std::sqrt(std::fmax(0.0, 1 - u * u));
}
double opening_bottom(double az_deg) {
  const double u = az_deg / kOpeningAzimuthDeg;
  return kCanthusElevationDeg + (kOpeningBottomDeg - kCanthusElevationDeg) * std::sqrt(std::fmax(0.0, 1 - u * u));
}

struct Ring {
  double polar_deg;  // angle from the eye's forward axis
  Vec colour;
};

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

}  // namespace

// Eye centres sit 0.10 behind the unsculpted surface: the front of the
// eyeball is then 2 mm in front of it, inside the socket, and the skin
// folds from the brow ridge and the cheek over the globe.
Vec eye_centre(int side) {
  const double x = side == 0 ? kEyeX : -kEyeX;
  const double base_z = skin_front_z(kEyeX, kEyeY) - front_relief(kEyeX, kEyeY);
  return {x, kEyeY, base_z - 0.10};
}

EyeAngles eye_angles(const Vec& c, double x, double y, double z) {
  const double dx = x - c.x, dy = y - c.y, dz = z - c.z;
  const double az = math::atan2(dx, std::sqrt(dy * dy + dz * dz)) * 180.0 / math::kPi;
  const double el = math::atan2(dy, dz) * 180.0 / math::kPi;
  return {az, el, dz > 0};
}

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

// Direction in an eye's frame: azimuth about the vertical, then elevation
// about the x axis (degrees), so a lid's rotation is a shift in elevation.
Vec eye_direction(double az_deg, double el_deg) {
  const math::SinCos a = math::sin_cos(math::degrees(az_deg));
  const math::SinCos e = math::sin_cos(math::degrees(el_deg));
  return {a.sin, a.cos * e.sin, a.cos * e.cos};
}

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
    if (!prev.empty() && ring.polar_deg != 0) b.stitch_rings(prev, cur);
    prev = cur;
  }
  const glm::vec3 c = to_vec3(centre);
  b.orient_outward(first_index, [c](const glm::vec3&) { return c; });
}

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
    if (!prev.empty()) b.stitch_rings(prev, cur, false);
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

}  // namespace mien::sim::face_parts
