#include "mien/sim/rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mien::sim {
namespace {

constexpr long long kSubpixel = 256;  // screen positions in 1/256 pixel (the >> 8 below divide by it)

glm::vec3 unit(glm::vec3 v) { return v / std::sqrt(glm::dot(v, v)); }

// How shiny each part is (specular strength).
float shininess(Part p) {
  switch (p) {
    case Part::eye_l:
    case Part::eye_r: return 0.55f;
    case Part::teeth_upper:
    case Part::teeth_lower: return 0.25f;
    case Part::mouth_interior: return 0.05f;
    default: return 0.07f;
  }
}

// x^16 by squaring (no pow: exact and the same everywhere).
float pow16(float x) {
  x *= x;
  x *= x;
  x *= x;
  return x * x;
}

long long min3(long long a, long long b, long long c) { return std::min(a, std::min(b, c)); }
long long max3(long long a, long long b, long long c) { return std::max(a, std::max(b, c)); }

}  // namespace

Rasterizer::Rasterizer(int width, int height, Camera camera, Lighting lighting)
    : width_(width), height_(height), camera_(camera), lighting_(lighting),
      focal_(camera.focal_per_height * static_cast<float>(height)),
      depth_buffer_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height)),
      background_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
  lighting_.key = unit(lighting_.key);
  lighting_.fill = unit(lighting_.fill);
  // A soft vertical gradient, blue-grey.
  for (int y = 0; y < height_; ++y) {
    const float t = static_cast<float>(y) / static_cast<float>(height_ > 1 ? height_ - 1 : 1);
    const auto r = static_cast<std::uint8_t>(92.0f - 40.0f * t);
    const auto g = static_cast<std::uint8_t>(104.0f - 42.0f * t);
    const auto b = static_cast<std::uint8_t>(122.0f - 44.0f * t);
    for (int x = 0; x < width_; ++x) {
      const std::size_t o = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 3;
      background_[o] = r;
      background_[o + 1] = g;
      background_[o + 2] = b;
    }
  }
}

ScreenPoint Rasterizer::project(const glm::vec3& p) const {
  const float depth = camera_.position.z - p.z;
  const float inv = 1.0f / depth;
  return {0.5f * static_cast<float>(width_) + focal_ * (p.x - camera_.position.x) * inv,
          0.5f * static_cast<float>(height_) - focal_ * (p.y - camera_.position.y) * inv, depth};
}

void Rasterizer::project_all(const DeformedFace& face) {
  screen_.resize(face.position.size());
  for (std::size_t v = 0; v < face.position.size(); ++v) {
    ScreenVertex& s = screen_[v];
    const ScreenPoint sp = project(face.position[v]);
    s.visible = sp.depth > 0.1f;
    s.x = static_cast<long long>(std::floor(sp.x * static_cast<float>(kSubpixel) + 0.5f));
    s.y = static_cast<long long>(std::floor(sp.y * static_cast<float>(kSubpixel) + 0.5f));
    s.inv_depth = 1.0f / sp.depth;
  }
}

// In front of the camera, facing it (counter-clockwise in the world is
// clockwise on screen, y down: negative signed area) and overlapping the image.
bool Rasterizer::faces_camera(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) const {
  if (!a.visible || !b.visible || !c.visible) return false;
  if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) >= 0) return false;
  const long long w = static_cast<long long>(width_) * kSubpixel, h = static_cast<long long>(height_) * kSubpixel;
  return max3(a.x, b.x, c.x) >= 0 && min3(a.x, b.x, c.x) < w && max3(a.y, b.y, c.y) >= 0 && min3(a.y, b.y, c.y) < h;
}

void Rasterizer::collect_front_faces(const FaceMesh& mesh) {
  const auto& idx = mesh.indices;
  drawn_.clear();
  used_.assign(screen_.size(), 0);
  for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
    if (!faces_camera(screen_[idx[i]], screen_[idx[i + 1]], screen_[idx[i + 2]])) continue;
    drawn_.push_back(static_cast<std::uint32_t>(i));
    used_[idx[i]] = used_[idx[i + 1]] = used_[idx[i + 2]] = 1;
  }
}

// The normals FaceDeformer::deform computes (area-weighted sums of face
// normals in index order), for the vertices drawn only: a triangle counts
// if it touches one, so each of those gets the same terms in the same order.
void Rasterizer::normals_of_drawn(const FaceMesh& mesh, const DeformedFace& face) {
  normals_.assign(face.position.size(), glm::vec3(0.0f));
  const auto& idx = mesh.indices;
  for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
    if (!(used_[idx[i]] | used_[idx[i + 1]] | used_[idx[i + 2]])) continue;
    const glm::vec3 a = face.position[idx[i]], b = face.position[idx[i + 1]], c = face.position[idx[i + 2]];
    const glm::vec3 n = glm::cross(b - a, c - a);
    normals_[idx[i]] += n;
    normals_[idx[i + 1]] += n;
    normals_[idx[i + 2]] += n;
  }
  for (std::size_t v = 0; v < normals_.size(); ++v) {
    if (!used_[v]) continue;
    glm::vec3& n = normals_[v];
    const float len2 = glm::dot(n, n);
    n = len2 > 0 ? n / std::sqrt(len2) : glm::vec3(0, 0, 1);
  }
}

// Per-vertex lighting of the vertices drawn (the others are never read).
void Rasterizer::light(const FaceMesh& mesh, const DeformedFace& face, const std::vector<glm::vec3>& normals) {
  for (std::size_t v = 0; v < face.position.size(); ++v) {
    if (!used_[v]) continue;
    const glm::vec3 p = face.position[v];
    const glm::vec3 n = normals[v];
    const glm::vec3 to_eye = unit(camera_.position - p);
    const float key = std::max(0.0f, glm::dot(n, lighting_.key));
    const float fill = std::max(0.0f, glm::dot(n, lighting_.fill));
    const glm::vec3 half = unit(lighting_.key + to_eye);
    const Part part = mesh.part[v];
    float spec = pow16(std::max(0.0f, glm::dot(n, half)));
    if (part == Part::eye_l || part == Part::eye_r) spec = pow16(spec);  // wet: a small, sharp catchlight
    spec *= shininess(part);
    const float diffuse = lighting_.ambient + lighting_.key_strength * key + lighting_.fill_strength * fill;
    const float shade = face.shade.empty() ? 1.0f : face.shade[v];  // a crease takes light, shine too
    const glm::vec3 c = mesh.albedo[v] * (diffuse * shade) + glm::vec3(spec * shade);
    ScreenVertex& s = screen_[v];
    s.r = std::min(255.0f, c.x * 255.0f);
    s.g = std::min(255.0f, c.y * 255.0f);
    s.b = std::min(255.0f, c.z * 255.0f);
  }
}

void Rasterizer::render(const FaceMesh& mesh, const DeformedFace& face, Image& out) {
  if (out.width != width_ || out.height != height_) out = Image(width_, height_);
  std::memcpy(out.rgb.data(), background_.data(), background_.size());
  std::fill(depth_buffer_.begin(), depth_buffer_.end(), 0.0f);
  project_all(face);
  collect_front_faces(mesh);
  const bool has_normals = face.normal.size() == face.position.size();
  if (!has_normals) normals_of_drawn(mesh, face);
  light(mesh, face, has_normals ? face.normal : normals_);
  const auto& idx = mesh.indices;
  for (const std::uint32_t i : drawn_) {
    // Clockwise on screen as given (a front face, y down): swapped to
    // counter-clockwise, the area positive.
    const ScreenVertex &va = screen_[idx[i]], &vb = screen_[idx[i + 2]], &vc = screen_[idx[i + 1]];
    draw_triangle(va, vb, vc, (vb.x - va.x) * (vc.y - va.y) - (vb.y - va.y) * (vc.x - va.x), out);
  }
}

// a, b, c counter-clockwise on screen (the front face's b and c swapped);
// area: twice their area, > 0 (1/256-pixel units squared).
void Rasterizer::draw_triangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, long long area,
                               Image& out) {
  // The pixels whose centres (x·256 + 128) lie in the triangle's bounding
  // box, within the image: no other pixel can pass the edge test. (>> 8 is
  // floor division by 256, negative values included.)
  constexpr long long kHalf = kSubpixel / 2;
  const long long min_x = std::max<long long>(0, -((kHalf - min3(a.x, b.x, c.x)) >> 8));
  const long long max_x = std::min<long long>(width_ - 1, (max3(a.x, b.x, c.x) - kHalf) >> 8);
  const long long min_y = std::max<long long>(0, -((kHalf - min3(a.y, b.y, c.y)) >> 8));
  const long long max_y = std::min<long long>(height_ - 1, (max3(a.y, b.y, c.y) - kHalf) >> 8);
  if (min_x > max_x || min_y > max_y) return;  // no pixel centre (most of the small triangles)

  // Edge function of edge (p, q) at s: (q − p) × (s − p); inside when all ≥ 0.
  // Top-left rule: pixels exactly on an edge belong to it only if it is a
  // top or left edge (bias −1 on the others).
  auto bias = [](const ScreenVertex& p, const ScreenVertex& q) {
    const long long dx = q.x - p.x, dy = q.y - p.y;
    const bool top_left = (dy < 0) || (dy == 0 && dx > 0);
    return top_left ? 0LL : -1LL;
  };
  const long long px0 = min_x * kSubpixel + kSubpixel / 2, py0 = min_y * kSubpixel + kSubpixel / 2;
  auto edge_at = [](const ScreenVertex& p, const ScreenVertex& q, long long sx, long long sy) {
    return (q.x - p.x) * (sy - p.y) - (q.y - p.y) * (sx - p.x);
  };
  long long e0_row = edge_at(b, c, px0, py0) + bias(b, c);  // weight of a
  long long e1_row = edge_at(c, a, px0, py0) + bias(c, a);  // weight of b
  long long e2_row = edge_at(a, b, px0, py0) + bias(a, b);  // weight of c
  const long long e0_dx = -(c.y - b.y) * kSubpixel, e0_dy = (c.x - b.x) * kSubpixel;
  const long long e1_dx = -(a.y - c.y) * kSubpixel, e1_dy = (a.x - c.x) * kSubpixel;
  const long long e2_dx = -(b.y - a.y) * kSubpixel, e2_dy = (b.x - a.x) * kSubpixel;

  // Attributes (1/depth, r, g, b) from the barycentric weights of the
  // pixels that pass the edge test only (most of a small triangle's box is
  // outside it).
  const float inv_area = 1.0f / static_cast<float>(area);
  const float dz1 = b.inv_depth - a.inv_depth, dz2 = c.inv_depth - a.inv_depth;
  const float dr1 = b.r - a.r, dr2 = c.r - a.r;
  const float dg1 = b.g - a.g, dg2 = c.g - a.g;
  const float db1 = b.b - a.b, db2 = c.b - a.b;
  const auto w = static_cast<std::size_t>(width_);
  auto plot = [&](std::size_t pixel, long long e1, long long e2) {
    const float l1 = static_cast<float>(e1) * inv_area;
    const float l2 = static_cast<float>(e2) * inv_area;
    const float z = a.inv_depth + l1 * dz1 + l2 * dz2;
    if (z <= depth_buffer_[pixel]) return;
    depth_buffer_[pixel] = z;
    // Inside the triangle the colour lies between the vertices' (in
    // [0, 255]); + 0.5 rounds as the conversion truncates.
    std::uint8_t* dst = out.rgb.data() + pixel * 3;
    dst[0] = static_cast<std::uint8_t>(a.r + l1 * dr1 + l2 * dr2 + 0.5f);
    dst[1] = static_cast<std::uint8_t>(a.g + l1 * dg1 + l2 * dg2 + 0.5f);
    dst[2] = static_cast<std::uint8_t>(a.b + l1 * db1 + l2 * db2 + 0.5f);
  };
  // Each row's inside pixels are one run (the triangle is convex): a row
  // ends at the first outside pixel after its run. (Rows with pixels need
  // not be consecutive: a sliver can miss every pixel centre of a row.)
  for (long long y = min_y; y <= max_y; ++y) {
    long long e0 = e0_row, e1 = e1_row, e2 = e2_row;
    const std::size_t row = static_cast<std::size_t>(y) * w;
    long long x = min_x;
    for (; x <= max_x && (e0 | e1 | e2) < 0; ++x) {
      e0 += e0_dx;
      e1 += e1_dx;
      e2 += e2_dx;
    }
    for (; x <= max_x && (e0 | e1 | e2) >= 0; ++x) {
      plot(row + static_cast<std::size_t>(x), e1, e2);
      e1 += e1_dx;
      e2 += e2_dx;
      e0 += e0_dx;
    }
    e0_row += e0_dy;
    e1_row += e1_dy;
    e2_row += e2_dy;
  }
}

}  // namespace mien::sim
