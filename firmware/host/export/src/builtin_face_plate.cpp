// The built-in stand-in face for the glTF export (morph_mesh.hpp). Each
// blendshape moves one or two round regions of a curved plate: a vertex at
// distance d from a region's centre moves by displacement * (1 - (d/r)^2)^2
// (smooth, zero at the rim). Lengths in metres; the character's left is +x.
#include <cmath>

#include "mien/exporter/morph_mesh.hpp"

namespace mien::exporter {
namespace {

struct Region {
  float x, y, r;     // centre and radius, m
  float dx, dy, dz;  // displacement at the centre, m
};
struct Shape {
  const char* arkit;
  Region a;
  bool mirrored_pair;  // also b = a mirrored (cheekPuff)
};

// Left-side (and centre) shapes; "...Right" ones are their mirror images.
constexpr Shape kShapes[] = {
    {"eyeBlinkLeft", {0.030f, 0.028f, 0.014f, 0, -0.008f, 0}, false},
    {"eyeLookDownLeft", {0.030f, 0.025f, 0.008f, 0, -0.003f, 0}, false},
    {"eyeLookInLeft", {0.030f, 0.025f, 0.008f, -0.003f, 0, 0}, false},
    {"eyeLookOutLeft", {0.030f, 0.025f, 0.008f, 0.003f, 0, 0}, false},
    {"eyeLookUpLeft", {0.030f, 0.025f, 0.008f, 0, 0.003f, 0}, false},
    {"eyeSquintLeft", {0.030f, 0.018f, 0.012f, 0, 0.004f, 0}, false},
    {"eyeWideLeft", {0.030f, 0.032f, 0.012f, 0, 0.004f, 0}, false},
    {"jawForward", {0, -0.075f, 0.040f, 0, 0, 0.010f}, false},
    {"jawLeft", {0, -0.075f, 0.040f, 0.010f, 0, 0}, false},
    {"jawOpen", {0, -0.080f, 0.050f, 0, -0.025f, 0}, false},
    {"mouthClose", {0, -0.050f, 0.020f, 0, 0.010f, 0}, false},
    {"mouthFunnel", {0, -0.045f, 0.025f, 0, 0, 0.008f}, false},
    {"mouthPucker", {0, -0.045f, 0.020f, 0, 0, 0.012f}, false},
    {"mouthLeft", {0, -0.045f, 0.030f, 0.008f, 0, 0}, false},
    {"mouthSmileLeft", {0.025f, -0.045f, 0.015f, 0.006f, 0.008f, 0}, false},
    {"mouthFrownLeft", {0.025f, -0.045f, 0.015f, 0.002f, -0.008f, 0}, false},
    {"mouthDimpleLeft", {0.025f, -0.045f, 0.012f, 0.004f, 0, -0.004f}, false},
    {"mouthStretchLeft", {0.025f, -0.048f, 0.015f, 0.008f, -0.003f, 0}, false},
    {"mouthRollLower", {0, -0.052f, 0.015f, 0, 0.003f, -0.005f}, false},
    {"mouthRollUpper", {0, -0.040f, 0.015f, 0, -0.003f, -0.005f}, false},
    {"mouthShrugLower", {0, -0.055f, 0.020f, 0, 0.006f, 0.003f}, false},
    {"mouthShrugUpper", {0, -0.040f, 0.015f, 0, 0.003f, 0.002f}, false},
    {"mouthPressLeft", {0.010f, -0.045f, 0.012f, 0, 0, -0.003f}, false},
    {"mouthLowerDownLeft", {0.010f, -0.052f, 0.015f, 0, -0.006f, 0}, false},
    {"mouthUpperUpLeft", {0.010f, -0.038f, 0.015f, 0, 0.006f, 0}, false},
    {"browDownLeft", {0.030f, 0.050f, 0.020f, -0.002f, -0.008f, 0}, false},
    {"browInnerUp", {0, 0.050f, 0.025f, 0, 0.010f, 0}, false},
    {"browOuterUpLeft", {0.040f, 0.050f, 0.020f, 0, 0.010f, 0}, false},
    {"cheekPuff", {0.040f, -0.030f, 0.025f, 0.004f, 0, 0.012f}, true},
    {"cheekSquintLeft", {0.040f, 0.005f, 0.018f, 0, 0.006f, 0.002f}, false},
    {"noseSneerLeft", {0.012f, 0.005f, 0.012f, 0, 0.005f, 0.002f}, false},
    {"tongueOut", {0, -0.050f, 0.010f, 0, 0, 0.015f}, false},
};

constexpr Region mirror(Region g) { return {-g.x, g.y, g.r, -g.dx, g.dy, g.dz}; }

void add(std::vector<std::array<float, 3>>& target, const std::vector<std::array<float, 3>>& positions,
         const Region& g) {
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const float ex = positions[v][0] - g.x, ey = positions[v][1] - g.y;
    const float q = (ex * ex + ey * ey) / (g.r * g.r);
    if (q >= 1) continue;
    const float w = (1 - q) * (1 - q);
    target[v][0] += g.dx * w;
    target[v][1] += g.dy * w;
    target[v][2] += g.dz * w;
  }
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

MorphMesh builtin_face_plate() {
  constexpr int kColumns = 15, kRows = 19;
  constexpr float kHalfWidth = 0.08f, kHalfHeight = 0.10f;  // m
  MorphMesh mesh;
  mesh.name = "mien-face-plate";
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      const float x = -kHalfWidth + 2 * kHalfWidth * static_cast<float>(c) / (kColumns - 1);
      const float y = -kHalfHeight + 2 * kHalfHeight * static_cast<float>(r) / (kRows - 1);
      const float u = x / kHalfWidth, w = y / kHalfHeight;
      mesh.positions.push_back({x, y, 0.04f * (1 - 0.6f * u * u - 0.3f * w * w)});  // bulging towards the viewer
    }
  }
  for (int r = 0; r + 1 < kRows; ++r) {
    for (int c = 0; c + 1 < kColumns; ++c) {
      const auto at = [&](int rr, int cc) { return static_cast<std::uint16_t>(rr * kColumns + cc); };
      mesh.triangles.insert(mesh.triangles.end(), {at(r, c), at(r, c + 1), at(r + 1, c + 1)});
      mesh.triangles.insert(mesh.triangles.end(), {at(r, c), at(r + 1, c + 1), at(r + 1, c)});
    }
  }
  for (auto& t : mesh.targets) t.assign(mesh.positions.size(), {0, 0, 0});
  for (const Shape& s : kShapes) {
    const std::string_view name = s.arkit;
    const std::size_t i = arkit_index(name);
    if (i == kBlendshapeCount) continue;  // (a typo here fails the export test: every target must move)
    add(mesh.targets[i], mesh.positions, s.a);
    if (s.mirrored_pair) add(mesh.targets[i], mesh.positions, mirror(s.a));
    if (ends_with(name, "Left")) {
      const std::string right = std::string(name.substr(0, name.size() - 4)) + "Right";
      const std::size_t j = arkit_index(right);
      if (j < kBlendshapeCount) add(mesh.targets[j], mesh.positions, mirror(s.a));
    }
  }
  return mesh;
}

}  // namespace mien::exporter
