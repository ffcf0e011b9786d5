#include "mien/sim/rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__ARM_NEON)
#include <arm_neon.h>
#endif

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

// std::max(0.0f, x), NaN and −0 included (0 for both): SSE's maxss is
// exactly x > 0 ? x : 0, where GCC branched on std::max's compare (the
// sign of a vertex's light varies: 2,600 mispredictions a frame).
float positive(float x) {
#if defined(__SSE2__)
  return _mm_cvtss_f32(_mm_max_ss(_mm_set_ss(x), _mm_setzero_ps()));
#else
  return x > 0.0f ? x : 0.0f;
#endif
}

// floor(v) for |v| < 2^31 (exact: truncation, one down for a negative
// fraction), without the library call SSE2 code makes of std::floor.
int floor_to_int(float v) {
  const int t = static_cast<int>(v);
  return static_cast<float>(t) > v ? t - 1 : t;
}

// The top-left rule: pixels exactly on an edge (dx, dy) belong to it only
// if it is a top or left edge (bias −1 on the others). Top or left ⇔
// dy < 0, or dy = 0 and dx > 0 ⇔ dy · 2^32 − dx < 0 (|dx| ≤ 2^31): its sign
// bit, without a branch (the short-circuit form was one of the frame's most
// mispredicted branches) and in half the instructions of the compares.
int top_left_bias(int dx, int dy) {
  const long long key = static_cast<long long>(dy) * 4294967296LL - dx;
  return static_cast<int>(~(key >> 63));
}

using Floats = float __attribute__((vector_size(16)));  // the rasterizer's Attributes
using Ints = std::int32_t __attribute__((vector_size(16)));

// One triangle's attribute interpolation and depth-tested write of a pixel
// from its barycentric weights e1, e2 (edge functions, 1/256-pixel units
// squared): a + l1 (b − a) + l2 (c − a), in this order, in all four lanes.
struct Shader {
  Floats base, d1, d2;
  float inv_area;
  float* depth;
  std::uint8_t* rgb;

  void plot(std::size_t pixel, long long e1, long long e2) const {
    const float l1 = static_cast<float>(e1) * inv_area;
    const float l2 = static_cast<float>(e2) * inv_area;
    const Floats v = base + d1 * l1 + d2 * l2;
    if (v[0] <= depth[pixel]) return;
    depth[pixel] = v[0];
    // Inside the triangle the colour lies between the vertices' (in
    // [0, 255]); + 0.5 rounds as the conversion truncates.
    const Floats half{0.0f, 0.5f, 0.5f, 0.5f};
    const Ints q = __builtin_convertvector(v + half, Ints);
    std::uint8_t* dst = rgb + pixel * 3;
#if defined(__SSE2__)
    // The lanes narrowed to bytes with saturation (the same bytes: r, g, b
    // lie in [0, 255]; the depth lane, byte 0, is shifted out), stored as
    // two bytes and one.
    const __m128i q16 = _mm_packs_epi32(__builtin_bit_cast(__m128i, q), __builtin_bit_cast(__m128i, q));
    const auto bytes = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(q16, q16))) >> 8;
    const auto rg = static_cast<std::uint16_t>(bytes);
    std::memcpy(dst, &rg, sizeof rg);
    dst[2] = static_cast<std::uint8_t>(bytes >> 16);
#else
    dst[0] = static_cast<std::uint8_t>(q[1]);
    dst[1] = static_cast<std::uint8_t>(q[2]);
    dst[2] = static_cast<std::uint8_t>(q[3]);
#endif
  }
};

// Bit i set for each lane i (of 4) whose value is negative: the sign bits
// in one instruction where there is one (SSE2 movmskps, NEON's add across).
unsigned negative_lanes(Ints v) {
#if defined(__SSE2__)
  return static_cast<unsigned>(_mm_movemask_ps(__builtin_bit_cast(__m128, v)));
#elif defined(__ARM_NEON)
  const uint32x4_t sign = vshrq_n_u32(__builtin_bit_cast(uint32x4_t, v), 31);
  const int32x4_t place{0, 1, 2, 3};
  return vaddvq_u32(vshlq_u32(sign, place));
#else
  const Ints bit{1, 2, 4, 8};
  const Ints m = (v >> 31) & bit;
  return static_cast<unsigned>(m[0] | m[1] | m[2] | m[3]);
#endif
}

// The edge functions of one triangle at its box's pixel centres, for a box
// at most 8 pixels wide and 16 high with vertices within 32 pixels of each
// other: then every value fits 32 bits (|e| < 2 · 8192 · 10240 < 2^28, the
// eighth column included), the same integers as the 64-bit stepping.
// e*: at the box's top-left centre; *_dx, *_dy: per pixel right and down.
struct SmallEdges {
  std::int32_t e0, e1, e2, e0_dx, e1_dx, e2_dx, e0_dy, e1_dy, e2_dy;
};

// {0, d, 2d, 3d}, from masks (SSE2 has no 32-bit vector multiply).
Ints steps(std::int32_t d) {
  const Ints v = Ints{} + d;
  return (v & Ints{0, -1, -1, -1}) + (v & Ints{0, 0, -1, -1}) + (v & Ints{0, 0, 0, -1});
}

// Up to 8 rows of the box from row `first`: which pixels are covered, as
// one 64-bit mask (bit 8 · row + column), so they are visited in one loop
// over its set bits instead of two data-dependent loops a row (each row's
// skip to its run and the run's end were a mispredicted branch apiece);
// and the weights e1, e2 of every pixel, at the same index. kWide: the box
// has 5 to 8 columns (else 1 to 4: one vector a row).
struct Coverage {
  std::uint64_t mask;
  alignas(16) std::int32_t e1[64], e2[64];
};

template <bool kWide>
void cover(const SmallEdges& s, int first, int columns, int rows, Coverage& out) {
  Ints l0 = (s.e0 + first * s.e0_dy) + steps(s.e0_dx), l1 = (s.e1 + first * s.e1_dy) + steps(s.e1_dx);
  Ints l2 = (s.e2 + first * s.e2_dy) + steps(s.e2_dx);
  Ints h0 = l0 + 4 * s.e0_dx, h1 = l1 + 4 * s.e1_dx, h2 = l2 + 4 * s.e2_dx;
  const Ints d0 = Ints{} + s.e0_dy, d1 = Ints{} + s.e1_dy, d2 = Ints{} + s.e2_dy;
  const unsigned row_mask = (1u << columns) - 1;
  std::uint64_t mask = 0;
  for (int r = 0; r < rows; ++r) {
    unsigned outside = negative_lanes(l0 | l1 | l2);
    std::memcpy(&out.e1[8 * r], &l1, sizeof l1);
    std::memcpy(&out.e2[8 * r], &l2, sizeof l2);
    l0 += d0;
    l1 += d1;
    l2 += d2;
    if (kWide) {
      outside |= negative_lanes(h0 | h1 | h2) << 4;
      std::memcpy(&out.e1[8 * r + 4], &h1, sizeof h1);
      std::memcpy(&out.e2[8 * r + 4], &h2, sizeof h2);
      h0 += d0;
      h1 += d1;
      h2 += d2;
    }
    mask |= static_cast<std::uint64_t>(~outside & row_mask) << (8 * r);
  }
  out.mask = mask;
}

// The covered pixels of a small triangle's box (columns ≤ 8, rows ≤ 16)
// whose top-left pixel is at origin in an image w pixels wide.
void draw_small(const Shader& shader, const SmallEdges& s, std::size_t origin, std::size_t w, int columns, int rows) {
  Coverage cov;
  for (int first = 0; first < rows; first += 8) {
    const int n = std::min(8, rows - first);
    if (columns > 4)
      cover<true>(s, first, columns, n, cov);
    else
      cover<false>(s, first, columns, n, cov);
    const std::size_t chunk = origin + static_cast<std::size_t>(first) * w;
    for (std::uint64_t mask = cov.mask; mask != 0; mask &= mask - 1) {
      const auto bit = static_cast<unsigned>(__builtin_ctzll(mask));
      shader.plot(chunk + (bit >> 3) * w + (bit & 7), cov.e1[bit], cov.e2[bit]);
    }
  }
}

}  // namespace

Rasterizer::Rasterizer(int width, int height, Camera camera, Lighting lighting)
    : width_(width), height_(height), camera_(camera), lighting_(lighting),
      focal_(camera.focal_per_height * static_cast<float>(height)),
      depth_buffer_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height)),
      background_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3), image_(width, height) {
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
  image_.rgb = background_;
}

ScreenPoint Rasterizer::project(const glm::vec3& p) const {
  const float depth = camera_.position.z - p.z;
  const float inv = 1.0f / depth;
  return {0.5f * static_cast<float>(width_) + focal_ * (p.x - camera_.position.x) * inv,
          0.5f * static_cast<float>(height_) - focal_ * (p.y - camera_.position.y) * inv, depth};
}

void Rasterizer::project_all(const DeformedFace& face) {
  // Screen positions beyond ±2^22 pixels (far outside any image) would not
  // fit the 1/256-pixel ints: such a vertex counts as not visible.
  constexpr float kLimit = 4194304.0f * static_cast<float>(kSubpixel);
  const float cx = 0.5f * static_cast<float>(width_), cy = 0.5f * static_cast<float>(height_);
  screen_.resize(face.position.size());
  for (std::size_t v = 0; v < face.position.size(); ++v) {
    // project(), keeping its 1/depth.
    const glm::vec3 p = face.position[v];
    const float depth = camera_.position.z - p.z;
    const float inv = 1.0f / depth;
    const float x = cx + focal_ * (p.x - camera_.position.x) * inv;
    const float y = cy - focal_ * (p.y - camera_.position.y) * inv;
    const float sx = x * static_cast<float>(kSubpixel) + 0.5f;
    const float sy = y * static_cast<float>(kSubpixel) + 0.5f;
    ScreenVertex& s = screen_[v];
    s.visible = depth > 0.1f && std::fabs(sx) < kLimit && std::fabs(sy) < kLimit;
    s.x = s.visible ? floor_to_int(sx) : 0;
    s.y = s.visible ? floor_to_int(sy) : 0;
    s.attr = Attributes{inv, 0.0f, 0.0f, 0.0f};
  }
}

// The triangles in front of the camera, facing it (counter-clockwise in the
// world is clockwise on screen, y down: negative signed area); b and c
// swapped to counter-clockwise on screen. Those outside the image are left
// to draw_triangle, whose clipped box is empty for them: testing here cost
// 0.6 M instructions a frame for the few there are (their vertices are lit
// for nothing).
void Rasterizer::collect_front_faces(const FaceMesh& mesh) {
  const auto& idx = mesh.indices;
  if (drawn_.size() < idx.size() / 3) drawn_.resize(idx.size() / 3);
  used_.assign(screen_.size(), 0);
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < idx.size(); i += 3) {
    const std::uint32_t ia = idx[i], ib = idx[i + 1], ic = idx[i + 2];
    const ScreenVertex &a = screen_[ia], &b = screen_[ib], &c = screen_[ic];
    if (!(a.visible & b.visible & c.visible)) continue;
    const long long cross =
        static_cast<long long>(b.x - a.x) * (c.y - a.y) - static_cast<long long>(b.y - a.y) * (c.x - a.x);
    if (cross >= 0) continue;
    drawn_[n++] = {ia, ic, ib, -cross};
    used_[ia] = used_[ib] = used_[ic] = 1;
  }
  drawn_count_ = n;
}

// Which triangles touch each vertex, in index order (built once per mesh).
void Rasterizer::build_adjacency(const FaceMesh& mesh) {
  const auto& idx = mesh.indices;
  adjacency_mesh_ = &mesh;
  adjacency_start_.assign(mesh.vertex_count() + 1, 0);
  for (const std::uint32_t v : idx) ++adjacency_start_[v + 1];
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) adjacency_start_[v + 1] += adjacency_start_[v];
  adjacency_.resize(idx.size());
  std::vector<std::uint32_t> fill(adjacency_start_.begin(), adjacency_start_.end() - 1);
  for (std::size_t i = 0; i < idx.size(); ++i) adjacency_[fill[idx[i]]++] = static_cast<std::uint32_t>(i / 3);
}

// The normals FaceDeformer::deform computes (area-weighted sums of face
// normals in index order, from zero), for the vertices drawn only: each face
// normal once, then each vertex sums its triangles' in index order, so the
// same terms in the same order give the same bits.
void Rasterizer::normals_of_drawn(const FaceMesh& mesh, const DeformedFace& face) {
  if (adjacency_mesh_ != &mesh || adjacency_.size() != mesh.indices.size() ||
      adjacency_start_.size() != mesh.vertex_count() + 1)
    build_adjacency(mesh);
  // Plain floats, not glm::vec3 temporaries (GCC spills those through the
  // stack in mismatched pieces, a store-forwarding stall per vertex); the
  // same operations in the same order as glm::cross and glm::dot.
  const auto& idx = mesh.indices;
  const glm::vec3* const pos = face.position.data();
  face_normals_.resize(idx.size() / 3);
  for (std::size_t t = 0; t < face_normals_.size(); ++t) {
    const std::uint32_t ia = idx[3 * t], ib = idx[3 * t + 1], ic = idx[3 * t + 2];
    if (!(used_[ia] | used_[ib] | used_[ic])) continue;
    const float ax = pos[ia].x, ay = pos[ia].y, az = pos[ia].z;
    const float ux = pos[ib].x - ax, uy = pos[ib].y - ay, uz = pos[ib].z - az;  // b − a
    const float vx = pos[ic].x - ax, vy = pos[ic].y - ay, vz = pos[ic].z - az;  // c − a
    float* n = &face_normals_[t].x;
    n[0] = uy * vz - vy * uz;
    n[1] = uz * vx - vz * ux;
    n[2] = ux * vy - vx * uy;
  }
  normals_.resize(face.position.size());
  const std::uint32_t* const start = adjacency_start_.data();
  const std::uint32_t* const adjacent = adjacency_.data();
  const glm::vec3* const fn = face_normals_.data();
  for (std::size_t v = 0; v < normals_.size(); ++v) {
    if (!used_[v]) continue;
    float x = 0.0f, y = 0.0f, z = 0.0f;
    for (std::uint32_t k = start[v]; k < start[v + 1]; ++k) {
      const glm::vec3& f = fn[adjacent[k]];
      x += f.x;
      y += f.y;
      z += f.z;
    }
    const float len2 = x * x + y * y + z * z;
    float* n = &normals_[v].x;
    if (len2 > 0) {
      const float len = std::sqrt(len2);
      n[0] = x / len;
      n[1] = y / len;
      n[2] = z / len;
    } else {
      n[0] = 0.0f;
      n[1] = 0.0f;
      n[2] = 1.0f;
    }
  }
}

// Per-vertex lighting of the vertices drawn (the others are never read), in
// plain floats: the operations of glm's dot, normalize and vec3 arithmetic
// in their order (the same bits), without its temporaries.
void Rasterizer::light(const FaceMesh& mesh, const DeformedFace& face, const std::vector<glm::vec3>& normals) {
  const bool creased = !face.shade.empty();
  const glm::vec3 k = lighting_.key, f = lighting_.fill, eye = camera_.position;
  auto dot = [](float ax, float ay, float az, const glm::vec3& b) { return ax * b.x + ay * b.y + az * b.z; };
  for (std::size_t v = 0; v < face.position.size(); ++v) {
    if (!used_[v]) continue;
    const glm::vec3& p = face.position[v];
    const float nx = normals[v].x, ny = normals[v].y, nz = normals[v].z;
    float tx = eye.x - p.x, ty = eye.y - p.y, tz = eye.z - p.z;  // to the eye
    const float tl = std::sqrt(tx * tx + ty * ty + tz * tz);
    tx = tx / tl;
    ty = ty / tl;
    tz = tz / tl;
    const float key = positive(dot(nx, ny, nz, k));
    const float fill = positive(dot(nx, ny, nz, f));
    float hx = k.x + tx, hy = k.y + ty, hz = k.z + tz;  // half vector
    const float hl = std::sqrt(hx * hx + hy * hy + hz * hz);
    hx = hx / hl;
    hy = hy / hl;
    hz = hz / hl;
    const Part part = mesh.part[v];
    float spec = pow16(positive(nx * hx + ny * hy + nz * hz));
    if (part == Part::eye_l || part == Part::eye_r) spec = pow16(spec);  // wet: a small, sharp catchlight
    spec *= shininess(part);
    const float diffuse = lighting_.ambient + lighting_.key_strength * key + lighting_.fill_strength * fill;
    const float shade = creased ? face.shade[v] : 1.0f;  // a crease takes light, shine too
    const float lit = diffuse * shade, shine = spec * shade;
    const glm::vec3& albedo = mesh.albedo[v];
    ScreenVertex& s = screen_[v];
    s.attr[1] = std::min(255.0f, (albedo.x * lit + shine) * 255.0f);
    s.attr[2] = std::min(255.0f, (albedo.y * lit + shine) * 255.0f);
    s.attr[3] = std::min(255.0f, (albedo.z * lit + shine) * 255.0f);
  }
}

// Background and empty depth where the last frame drew: the rest of the
// image and the depth buffer are still empty.
void Rasterizer::clear() {
  const auto w = static_cast<std::size_t>(width_);
  for (int y = dirty_.y0; y <= dirty_.y1; ++y) {
    const std::size_t o = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(dirty_.x0);
    const auto n = static_cast<std::size_t>(dirty_.x1 - dirty_.x0 + 1);
    std::memcpy(image_.rgb.data() + 3 * o, background_.data() + 3 * o, 3 * n);
    std::fill_n(depth_buffer_.begin() + static_cast<std::ptrdiff_t>(o), n, 0.0f);
  }
  dirty_ = {width_, height_, -1, -1};  // empty: grown by each triangle drawn
}

const Image& Rasterizer::render(const FaceMesh& mesh, const DeformedFace& face) {
  clear();
  project_all(face);
  collect_front_faces(mesh);
  const bool has_normals = face.normal.size() == face.position.size();
  if (!has_normals) normals_of_drawn(mesh, face);
  light(mesh, face, has_normals ? face.normal : normals_);
  for (std::size_t i = 0; i < drawn_count_; ++i) {
    const Triangle& t = drawn_[i];
    draw_triangle(screen_[t.a], screen_[t.b], screen_[t.c], t.area);
  }
  return image_;
}

// a, b, c counter-clockwise on screen (the front face's b and c swapped);
// area: twice their area, > 0 (1/256-pixel units squared).
void Rasterizer::draw_triangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, long long area) {
  // The pixels whose centres (x·256 + 128) lie in the triangle's bounding
  // box, within the image: no other pixel can pass the edge test. (>> 8 is
  // floor division by 256, negative values included.) In ints: |x|, |y| <
  // 2^30 (project_all). The coordinates are copied to locals once: the
  // stores to dirty_ (ints) would otherwise make the compiler reload them.
  constexpr int kHalf = static_cast<int>(kSubpixel) / 2;
  const int ax = a.x, ay = a.y, bx = b.x, by = b.y, cx = c.x, cy = c.y;
  // (The minimum and maximum compare different pairs first: sharing one
  // compare, GCC branched on it, 9,000 mispredictions a frame.)
  const int lo_x = std::min(std::min(ax, bx), cx), hi_x = std::max(ax, std::max(bx, cx));
  const int lo_y = std::min(std::min(ay, by), cy), hi_y = std::max(ay, std::max(by, cy));
  const int min_x = std::max(0, -((kHalf - lo_x) >> 8)), max_x = std::min(width_ - 1, (hi_x - kHalf) >> 8);
  const int min_y = std::max(0, -((kHalf - lo_y) >> 8)), max_y = std::min(height_ - 1, (hi_y - kHalf) >> 8);
  if (min_x > max_x || min_y > max_y) return;  // no pixel centre (a sliver between them)
  Rect d = dirty_;
  d.x0 = std::min(d.x0, min_x);
  d.y0 = std::min(d.y0, min_y);
  d.x1 = std::max(d.x1, max_x);
  d.y1 = std::max(d.y1, max_y);
  dirty_ = d;

  // Edge function of edge (p, q) at s: (q − p) × (s − p), plus the top-left
  // bias; inside when all ≥ 0.
  const int px0 = min_x * static_cast<int>(kSubpixel) + kHalf, py0 = min_y * static_cast<int>(kSubpixel) + kHalf;
  // Attributes (1/depth, r, g, b) from the barycentric weights of the
  // pixels that pass the edge test only (most of a small triangle's box is
  // outside it).
  const Shader shader{a.attr, b.attr - a.attr, c.attr - a.attr, 1.0f / static_cast<float>(area),
                      depth_buffer_.data(), image_.rgb.data()};
  const auto w = static_cast<std::size_t>(width_);
  constexpr int kNear = 32 * static_cast<int>(kSubpixel);  // the small path's vertex extent
  if (max_x - min_x < 8 && max_y - min_y < 16 && hi_x - lo_x < kNear && hi_y - lo_y < kNear) {
    // In 32 bits: every difference below is < kNear + 256 (the box's
    // centres lie within the vertices' extent), each product < 2^27.
    auto edge = [&](int p_x, int p_y, int q_x, int q_y) {
      return (q_x - p_x) * (py0 - p_y) - (q_y - p_y) * (px0 - p_x) + top_left_bias(q_x - p_x, q_y - p_y);
    };
    constexpr int kS = static_cast<int>(kSubpixel);
    const SmallEdges s{edge(bx, by, cx, cy), edge(cx, cy, ax, ay), edge(ax, ay, bx, by),
                       -(cy - by) * kS,      -(ay - cy) * kS,      -(by - ay) * kS,
                       (cx - bx) * kS,       (ax - cx) * kS,       (bx - ax) * kS};
    draw_small(shader, s, static_cast<std::size_t>(min_y) * w + static_cast<std::size_t>(min_x), w, max_x - min_x + 1,
               max_y - min_y + 1);
    return;
  }
  auto edge_at = [](const ScreenVertex& p, const ScreenVertex& q, long long sx, long long sy) {
    return static_cast<long long>(q.x - p.x) * (sy - p.y) - static_cast<long long>(q.y - p.y) * (sx - p.x);
  };
  long long e0_row = edge_at(b, c, px0, py0) + top_left_bias(cx - bx, cy - by);  // weight of a
  long long e1_row = edge_at(c, a, px0, py0) + top_left_bias(ax - cx, ay - cy);  // weight of b
  long long e2_row = edge_at(a, b, px0, py0) + top_left_bias(bx - ax, by - ay);  // weight of c
  const long long e0_dx = -static_cast<long long>(c.y - b.y) * kSubpixel, e0_dy = static_cast<long long>(c.x - b.x) * kSubpixel;
  const long long e1_dx = -static_cast<long long>(a.y - c.y) * kSubpixel, e1_dy = static_cast<long long>(a.x - c.x) * kSubpixel;
  const long long e2_dx = -static_cast<long long>(b.y - a.y) * kSubpixel, e2_dy = static_cast<long long>(b.x - a.x) * kSubpixel;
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
      shader.plot(row + static_cast<std::size_t>(x), e1, e2);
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
