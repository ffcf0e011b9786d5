// The simulator's face as the glTF exporter's meshes: the ARKit mapping
// (exporter) turned into recipes for sim's morph_parts, and sim's parts
// turned into MorphMeshes. Here, in the CLI, so that export/ and sim/ stay
// independent of each other.
#pragma once
#include <vector>

#include "mien/exporter/morph_mesh.hpp"
#include "mien/sim/morph_targets.hpp"

namespace mien::cli {

// One recipe per ARKit blendshape, in ARKit order: a sum mapping is a sum
// recipe over its terms, min (mouthClose) the corrective of its two terms,
// unmapped zero; names ending in Left/Right keep that half of the face.
std::vector<sim::MorphRecipe> arkit_recipes();

// The default face's parts (face, eyes, teeth), each with its 52 targets.
std::vector<exporter::MorphMesh> simulator_face_meshes();

}  // namespace mien::cli
