// A mesh with one morph target per ARKit blendshape, for the glTF export.
//
// The glTF writer takes any MorphMeshes (one node each), so the face the
// simulator builds (sim/ morph_parts, converted by the CLI) replaces the
// built-in one without the exporter depending on sim: positions in metres,
// y up, the face looking along +z (glTF's frame).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mien/exporter/arkit.hpp"

namespace mien::exporter {

struct MorphMesh {
  std::string name;
  std::vector<std::array<float, 3>> positions;  // m
  std::vector<std::uint16_t> triangles;         // 3 indices each, counter-clockwise seen from the front
  std::vector<std::array<float, 3>> colours;    // RGB in [0, 1] per vertex (glTF COLOR_0), or empty
  // targets[i]: blendshape i's displacement of every vertex (m), as many as
  // positions, or empty when blendshape i does not move this mesh.
  std::array<std::vector<std::array<float, 3>>, kBlendshapeCount> targets;
};

// A small stand-in face: a curved plate of 15 x 19 vertices (about 16 x 20 cm)
// whose 52 targets move the regions of the face each blendshape names (lids,
// brows, mouth corners, lips, jaw, cheeks, nose). Enough to see the animation
// in any glTF viewer; not an anatomical model.
MorphMesh builtin_face_plate();

}  // namespace mien::exporter
