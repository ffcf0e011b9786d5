// Waters (1987) deformation, linearised about the rest pose: each muscle's
// displacement field at contraction 1 is computed once from the rest
// positions; a frame adds contraction × field, then applies the rotations
// (jaw, eyelids, eyeballs, head) with matrices built once per frame.
#include <cmath>
#include <cstddef>

#include "mien/sim/deform.hpp"
#include "mien/sim/portable_math.hpp"
#include "mien/sim/rotation.hpp"

namespace mien::sim {
namespace {

// The rotation a vertex with weight w follows: a linear blend between its
// position and the rotated one (skinning), about pivot.
glm::vec3 blend_rotate(const glm::vec3& p, const glm::mat3& r, const glm::vec3& pivot, float w,
                       const glm::vec3& shift = glm::vec3(0.0f)) {
  const glm::vec3 rotated = pivot + r * (p - pivot) + shift;
  return p + (rotated - p) * w;
}

std::size_t part_index(Part p) { return static_cast<std::size_t>(p); }

// The most a linear muscle moves a vertex, as a fraction of its distance
// from the muscle's attachment.
constexpr double kMaxPullOfDistance = 0.5;

// Waters's falloff cos(u·π/2) with a zero slope at u = 1 too: × (1 − u⁴),
// which leaves the middle of the zone nearly as it was (−6 % at u = ½).
double soft_cosine(double u) {
  const double u2 = u * u;
  return math::cos(u * math::kPi / 2) * (1 - u2 * u2);
}

}  // namespace

FaceDeformer::FaceDeformer(const FaceMesh& mesh, const MuscleSet& muscles) : mesh_(mesh), muscles_(muscles) {
  for (const auto& m : muscles_.linear) add_linear(m);
  for (const auto& s : muscles_.sphincters) add_sphincter(s);
  for (const auto& c : muscles_.creases) add_crease(c);
  for (std::size_t v = 0; v < mesh_.vertex_count(); ++v) {
    const auto uv = static_cast<std::uint32_t>(v);
    if (mesh_.jaw_weight[v] > 0) jaw_vertices_.push_back(uv);
    parts_[part_index(mesh_.part[v])].vertices.push_back(uv);
  }
}

void FaceDeformer::add_linear(const LinearMuscle& m) {
  const glm::dvec3 axis = m.insertion - m.attachment;
  const double length = glm::length(axis);
  const double rs = m.rs * length, rf = m.rf * length;
  const double omega = math::degrees(m.omega_deg);
  for (std::size_t v = 0; v < mesh_.vertex_count(); ++v) {
    if (mesh_.part[v] != Part::skin) continue;
    const glm::dvec3 p(mesh_.position[v]);
    const glm::dvec3 to_p = p - m.attachment;
    const double d = glm::length(to_p);
    if (d >= rf || d <= 0) continue;
    const double mu = math::atan2(glm::length(glm::cross(to_p, axis)), glm::dot(to_p, axis));
    if (mu >= omega) continue;
    // At the zone's edges (the cone's side at Ω, the sphere at Rf) Waters's
    // cosine meets zero with a slope: a kink in the displacement, which the
    // shading shows as a line across the skin. soft_cosine meets it flat.
    const double angular = soft_cosine(mu / omega);
    // Inside Rs the pull rises from V1 as sin² (Waters: sin), flat at V1, so
    // the skin right by the attachment is not drawn into it.
    const double rising = math::cos((1 - d / rs) * math::kPi / 2);
    const double radial = d < rs ? rising * rising : soft_cosine((d - rs) / (rf - rs));
    // The skin over the eyeballs is the lids' (they slide over the globe):
    // a muscle there would pull it off the globe, in front of a lid or
    // behind the eyeball. Full effect from 1.5 eye radii out.
    double free = 1;
    for (const glm::vec3& c : mesh_.landmarks.eye_centre) {
      const double r = glm::length(p - glm::dvec3(c)) / mesh_.landmarks.eye_radius;
      free = std::fmin(free, math::smoothstep(1.1, 1.5, r));
    }
    double lip = free;
    const double side = mesh_.lip_side[v];
    if (m.lips == LipFilter::upper && side < 0) lip *= 1 + side;
    if (m.lips == LipFilter::lower && side > 0) lip *= 1 - side;
    // Waters's field pulls a vertex at distance d from V1 by up to k·π/(2·rs)·d
    // near V1, which for a short, strong muscle (mentalis, triangularis) is
    // about d itself: the skin round the attachment collapses into a point
    // or folds over it (a dent, a sharp crease). A soft limit keeps the pull
    // under half the distance, so the skin there compresses at most to half
    // and never folds; further out (pull ≪ d/2) the field is Waters's.
    const double waters = m.k * angular * radial * lip;
    const double ratio = waters / (kMaxPullOfDistance * d);
    const double amount = waters / std::sqrt(1 + ratio * ratio);
    if (amount <= 1e-6) continue;
    const glm::dvec3 towards = -to_p / d;  // towards V1
    influences_[m.param].push_back({static_cast<std::uint32_t>(v), glm::vec3(towards * amount)});
  }
}

void FaceDeformer::add_sphincter(const Sphincter& s) {
  for (std::size_t v = 0; v < mesh_.vertex_count(); ++v) {
    if (mesh_.part[v] != Part::skin) continue;
    const glm::dvec3 p(mesh_.position[v]);
    if (p.z < s.centre.z - 0.3) continue;  // the front of the face only
    const double x = p.x - s.centre.x, y = p.y - s.centre.y;
    const double r = std::sqrt(x * x / (s.lx * s.lx) + y * y / (s.ly * s.ly));
    if (r >= 1) continue;
    const double f = 1 - r;
    const glm::dvec3 d(-s.squeeze_x * f * x, -s.squeeze_y * f * y, s.push_z * f);
    influences_[s.param].push_back({static_cast<std::uint32_t>(v), glm::vec3(d)});
  }
}

void FaceDeformer::add_crease(const Crease& c) {
  const glm::dvec2 axis = c.to - c.from;
  const double length2 = glm::dot(axis, axis);
  for (std::size_t v = 0; v < mesh_.vertex_count(); ++v) {
    if (mesh_.part[v] != Part::skin || mesh_.position[v].z < 0.3f) continue;  // the face's front only
    const glm::dvec2 p(mesh_.position[v].x, mesh_.position[v].y);
    const double t = length2 > 0 ? math::clamp(glm::dot(p - c.from, axis) / length2, 0.0, 1.0) : 0.0;
    const glm::dvec2 off = p - (c.from + axis * t);
    // Across: a soft line of half-width `width`; along: fading over each
    // outer quarter, so a line ends in the skin rather than stopping.
    const double across = math::bump(glm::dot(off, off) / (c.width * c.width));
    const double along = math::smoothstep(0.0, 0.25, t) * math::smoothstep(1.0, 0.75, t);
    const double depth = c.depth * across * along;
    if (depth > 1e-3) creases_[c.param].push_back({static_cast<std::uint32_t>(v), static_cast<float>(depth)});
  }
}

void FaceDeformer::apply_creases(const Params& params, DeformedFace& out) const {
  out.shade.assign(mesh_.vertex_count(), 1.0f);
  for (std::size_t p = 0; p < kMuscleParamCount; ++p) {
    const float c = params[p];
    if (c == 0.0f) continue;
    for (const Darkening& d : creases_[p]) out.shade[d.vertex] -= c * d.depth;
  }
  // Lines that cross (frown lines over a forehead line) darken no further
  // than the deepest crease.
  for (float& s : out.shade) s = s < 0.35f ? 0.35f : s;
}

void FaceDeformer::deform(const Params& params, DeformedFace& out) const {
  pose(params, out);
  compute_normals(out);
}

void FaceDeformer::pose(const Params& params, DeformedFace& out) const {
  out.normal.clear();
  out.position = mesh_.position;
  std::vector<glm::vec3>& pos = out.position;

  // Muscles and sphincters.
  for (std::size_t p = 0; p < kMuscleParamCount; ++p) {
    const float c = params[p];
    if (c == 0.0f) continue;
    for (const Influence& in : influences_[p]) pos[in.vertex] += in.displacement * c;
  }

  // Jaw.
  for (const JawRotation& jaw : muscles_.jaws) {
    const float c = params[jaw.param];
    if (c == 0.0f) continue;
    const glm::mat3 r = rotation_x(math::degrees(jaw.angle_deg * static_cast<double>(c)));
    const glm::vec3 pivot(jaw.pivot), shift(jaw.slide * static_cast<double>(c));
    for (const std::uint32_t v : jaw_vertices_) pos[v] = blend_rotate(pos[v], r, pivot, mesh_.jaw_weight[v], shift);
  }

  // Gaze: both eyeballs; pitch up is a negative rotation about x.
  double yaw_deg = 0, pitch_deg = 0;
  for (const GazeRotation& g : muscles_.gaze) {
    const double a = g.angle_deg * static_cast<double>(params[g.param]);
    if (g.axis == Axis::yaw) yaw_deg += a;
    if (g.axis == Axis::pitch) pitch_deg += a;
  }
  const glm::mat3 eye_rotation = rotation_y(math::degrees(yaw_deg)) * rotation_x(math::degrees(-pitch_deg));

  // Eyelids: the upper lid closes downwards, the lower lid rises; both follow
  // vertical gaze a little, and the upper edge never passes far below the lower.
  for (int eye = 0; eye < 2; ++eye) {
    double close = 0, raise = 0;
    for (const EyelidMuscle& e : muscles_.eyelids) {
      if (e.eye != eye) continue;
      close += e.upper_deg * static_cast<double>(params[e.param]);
      raise += e.lower_deg * static_cast<double>(params[e.param]);
    }
    close -= 0.6 * pitch_deg;
    raise += 0.3 * pitch_deg;
    const double upper_edge = mesh_.landmarks.upper_lid_rest_deg - close;
    const double lower_edge = mesh_.landmarks.lower_lid_rest_deg + raise;
    if (upper_edge < lower_edge - 4) close = mesh_.landmarks.upper_lid_rest_deg - (lower_edge - 4);
    const glm::vec3 centre = mesh_.landmarks.eye_centre[eye];
    const glm::mat3 upper = rotation_x(math::degrees(close));
    const glm::mat3 lower = rotation_x(math::degrees(-raise));
    const Part upper_part = eye == 0 ? Part::upper_lid_l : Part::upper_lid_r;
    const Part lower_part = eye == 0 ? Part::lower_lid_l : Part::lower_lid_r;
    const Part ball = eye == 0 ? Part::eye_l : Part::eye_r;
    for (const std::uint32_t v : parts_[part_index(upper_part)].vertices) pos[v] = centre + upper * (pos[v] - centre);
    for (const std::uint32_t v : parts_[part_index(lower_part)].vertices) pos[v] = centre + lower * (pos[v] - centre);
    for (const std::uint32_t v : parts_[part_index(ball)].vertices) pos[v] = centre + eye_rotation * (pos[v] - centre);
  }

  // Head: yaw · pitch · roll about the neck, blended out down the neck.
  glm::mat3 head(1.0f);
  glm::vec3 pivot(0.0f);
  bool turned = false;
  for (const HeadRotation& h : muscles_.head) {
    const double a = math::degrees(h.angle_deg * static_cast<double>(params[h.param]));
    if (a == 0) continue;
    turned = true;
    pivot = glm::vec3(h.pivot);
    if (h.axis == Axis::yaw) head = head * rotation_y(a);
    if (h.axis == Axis::pitch) head = head * rotation_x(-a);  // positive: chin up
    if (h.axis == Axis::roll) head = head * rotation_z(-a);   // positive: towards the face's left
  }
  if (turned) {
    for (std::size_t v = 0; v < pos.size(); ++v) pos[v] = blend_rotate(pos[v], head, pivot, mesh_.head_weight[v]);
  }
  apply_creases(params, out);
}

void FaceDeformer::compute_normals(DeformedFace& out) const {
  out.normal.assign(out.position.size(), glm::vec3(0.0f));
  const auto& idx = mesh_.indices;
  for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
    const glm::vec3 a = out.position[idx[i]], b = out.position[idx[i + 1]], c = out.position[idx[i + 2]];
    const glm::vec3 n = glm::cross(b - a, c - a);  // length = 2 × area: area weighting
    out.normal[idx[i]] += n;
    out.normal[idx[i + 1]] += n;
    out.normal[idx[i + 2]] += n;
  }
  for (auto& n : out.normal) {
    const float len2 = glm::dot(n, n);
    n = len2 > 0 ? n / std::sqrt(len2) : glm::vec3(0, 0, 1);
  }
}

}  // namespace mien::sim
