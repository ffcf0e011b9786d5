// A software rasterizer for the face: perspective camera, z-buffer, Gouraud
// shading with a key and a fill light and a small specular term. Screen
// positions are snapped to 1/256 pixel and triangles are scanned with
// integer edge functions (top-left rule: no gaps, no double-drawn pixels),
// so coverage is exact and the same on every machine.
#pragma once
#include <vector>

#include "mien/sim/deform.hpp"
#include "mien/sim/face_mesh.hpp"
#include "mien/sim/glm.hpp"
#include "mien/sim/image.hpp"

namespace mien::sim {

// A pinhole camera on the +z axis looking at −z (head units).
struct Camera {
  glm::vec3 position{0.0f, -0.06f, 8.0f};
  // Focal length as a multiple of the image height: at the default distance
  // the head (crown to chin ≈ 2.2 units) fills about 85 % of the height.
  float focal_per_height = 2.9f;
};

struct Lighting {
  glm::vec3 key{-0.45f, 0.50f, 0.74f};  // towards the light; upper left of the viewer
  float key_strength = 0.78f;
  glm::vec3 fill{0.65f, 0.05f, 0.76f};
  float fill_strength = 0.22f;
  float ambient = 0.26f;

  // A light straight from the camera: symmetric shading (tests of symmetry).
  static Lighting frontal() {
    Lighting l;
    l.key = {0.0f, 0.3f, 1.0f};
    l.fill = {0.0f, 0.0f, 1.0f};
    return l;
  }
};

struct ScreenPoint {
  float x, y;   // pixels, y down
  float depth;  // distance along the view axis
};

class Rasterizer {
 public:
  Rasterizer(int width, int height, Camera camera = {}, Lighting lighting = {});

  // Renders the posed face; the image lives until the next call (each frame
  // repaints only the rectangle the previous one drew).
  // Uses face.normal when it holds one per vertex; otherwise (a face posed
  // by FaceDeformer::pose) computes the normals of the vertices it draws,
  // the same values deform() would give.
  const Image& render(const FaceMesh& mesh, const DeformedFace& face);

  ScreenPoint project(const glm::vec3& p) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  // Four floats in one SSE/NEON register (GCC and clang vector extension):
  // the attributes a pixel interpolates, lane for lane as four scalars would.
  using Attributes = float __attribute__((vector_size(16)));
  struct ScreenVertex {
    Attributes attr;  // 1 / depth (screen-linear), then the shaded r, g, b in [0, 255]
    int x, y;         // 1/256 pixel (|x|, |y| < 2^31 / 256 checked in project_all)
    bool visible;     // in front of the camera and within the fixed-point range
  };
  // A front face: vertex indices counter-clockwise on screen, twice its
  // area in 1/256-pixel units squared (> 0).
  struct Triangle {
    std::uint32_t a, b, c;
    long long area;
  };
  struct Rect {
    int x0, y0, x1, y1;  // inclusive; empty when x0 > x1
  };
  void clear();
  void project_all(const DeformedFace& face);
  void collect_front_faces(const FaceMesh& mesh);
  void build_adjacency(const FaceMesh& mesh);
  void normals_of_drawn(const FaceMesh& mesh, const DeformedFace& face);
  void light(const FaceMesh& mesh, const DeformedFace& face, const std::vector<glm::vec3>& normals);
  void draw_triangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, long long area);

  int width_, height_;
  Camera camera_;
  Lighting lighting_;
  float focal_;
  std::vector<float> depth_buffer_;  // 1/depth, 0 = empty (larger is nearer)
  std::vector<std::uint8_t> background_;
  std::vector<ScreenVertex> screen_;
  // Per frame: the triangles that face the camera on screen, which vertices
  // they use, and those vertices' normals when computed here.
  std::vector<Triangle> drawn_;  // the first drawn_count_ (sized once: no per-frame initialisation)
  std::size_t drawn_count_ = 0;
  std::vector<std::uint8_t> used_;
  std::vector<glm::vec3> face_normals_;  // per triangle: cross product, length 2 × area
  std::vector<glm::vec3> normals_;
  // Per mesh: the triangles of each vertex, in index order (CSR).
  const FaceMesh* adjacency_mesh_ = nullptr;
  std::vector<std::uint32_t> adjacency_start_, adjacency_;
  // The frame, and the rectangle its triangles covered (the next frame
  // repaints only that).
  Image image_;
  Rect dirty_{0, 0, -1, -1};
};

}  // namespace mien::sim
