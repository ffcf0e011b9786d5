// The skin: a grid (columns around the vertical axis, rows down the profile
// of head_profile.hpp) sculpted with compact polynomial bumps, folded over
// the eyeballs and open between the lids, split along the mouth line so the
// jaw can open it; its colours (lips, brows, hair) and the jaw's, the
// head's and the lips' weights.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "face_parts.hpp"
#include "head_profile.hpp"

namespace mien::sim::face_parts {
namespace {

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

// The mouth line's vertical lip extents at |x| (upper, lower), 0 beyond the corners.
double lip_half(double ax, double height) {
  const double u = ax / kMouthCornerX;
  if (u >= 1) return 0;
  return height * std::sqrt(1 - u * u);
}

// Smooth maximum (a blend over about k where a and b cross).
double smooth_max(double a, double b, double k) { return 0.5 * (a + b + std::sqrt((a - b) * (a - b) + k * k)); }

// The skin's depth over the eyes: the sculpted surface, or the globe at
// kSkinOverEye × the eye radius where that is further forward, blended so
// the brow and the cheek fold smoothly onto the eyelids (over 0.03: a fold
// narrower than the grid's triangles is drawn as facets).
double skin_over_eyes(double x, double y, double z) {
  constexpr double kRadius = kSkinOverEye * kEyeRadius, kFold = 0.03;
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
    // The two copies of the mouth line: the lower follows the jaw, the upper
    // stays, and towards each corner they close on each other evenly (both
    // at 0.5, as the shared vertex beyond the corner), so the open mouth
    // tapers to its corners. Through the band alone they met within a
    // column past 0.6 of the corner and left a gap under a pixel wide from
    // there to the corner: a dark seam through the lips.
    const bool upper_copy = !is_lower_copy[v] && std::fabs(d) < 1e-6 && ax < kMouthCornerX && p.z > 0.4f;
    if (is_lower_copy[v] || upper_copy) {
      const double meet = 0.5 * smoothstep(kMouthCornerX * 0.6, kMouthCornerX, ax);
      w = is_lower_copy[v] ? 1 - meet : meet;
    }
    w *= 1 - smoothstep(0.42, 0.62, ax);
    // Under the chin the weight fades over the whole underside, from the
    // chin's front (z 0.62) to past the throat (−0.25): a full opening
    // swings the chin back towards the throat by ~0.27, and a faster fade
    // (from z 0.05) squeezed the skin between them into a pouch.
    w *= smoothstep(-0.25, 0.62, static_cast<double>(p.z));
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

}  // namespace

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
  // Eye sockets, brow ridge, glabella, cheekbones, cheeks. The cheekbone is
  // low and broad: a steeper one cast a grey smudge under itself, at rest.
  dz -= 0.14 * ellipse_bump(ax, y, kEyeX, kEyeY, 0.20, 0.13);
  dz += 0.045 * ellipse_bump(ax, y, 0.28, 0.295, 0.24, 0.08);
  dz += 0.02 * ellipse_bump(x, y, 0, 0.22, 0.10, 0.10);
  dz += 0.03 * ellipse_bump(ax, y, 0.43, -0.08, 0.24, 0.22);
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

}  // namespace mien::sim::face_parts
