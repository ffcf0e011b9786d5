// The simulator's face as morph targets (for the glTF export, docs/export.md).
//
// A caller describes each target as a recipe over the 40 parameters (the
// ARKit mapping lives with the exporter; sim knows nothing of ARKit) and
// gets back the face split into parts, each with its rest positions and one
// displacement per recipe computed by the muscle model (FaceDeformer).
//
// A sum recipe b (weight = Σ w_i p_i) gets the response of each of its
// parameters p_i at sign(w_i) (D(p_i = ±1) − rest), divided by Σ|w_j| (so
// the target is the face where the weight reaches 1 with its parameters
// moving together), times p_i's share at that vertex when p_i feeds several
// recipes: share = m_b |w_b| / Σ_b' m_b' |w_b'| over the recipes fed by p_i
// with the same sign, m the side mask (unmasked where none of those recipes
// keeps the vertex's side). So a parameter's field is never
// counted twice: rest + Σ weight_b × target_b = D(params) wherever the
// deformation is linear and a recipe's parameters move together.
// A corrective recipe (weight = min of its terms) gets the interaction:
// D(all terms) − rest − Σ responses.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mien/sim/deform.hpp"
#include "mien/sim/face_mesh.hpp"
#include "mien/sim/glm.hpp"

namespace mien::sim {

struct MorphTerm {
  std::size_t param = 0;  // index into the 40 parameters
  float weight = 0;       // its weight in the recipe; the sign picks the response (+1 or −1)
};

enum class MorphKind : std::uint8_t { zero, sum, corrective };
// Which half of the face a recipe keeps: the face's left is +x. The masks
// cross over smoothly within kMorphSideBlend of the midline.
enum class MorphSide : std::uint8_t { both, left, right };
inline constexpr float kMorphSideBlend = 0.05f;  // head units (5 mm)

struct MorphRecipe {
  MorphKind kind = MorphKind::zero;
  std::vector<MorphTerm> terms;
  MorphSide side = MorphSide::both;
};

// One node of the exported face. Lengths in metres (1 head unit = 0.1 m),
// +x the face's left, +y up, the face looking along +z (glTF's frame).
struct MorphPart {
  std::string name;                      // "face", "eye_l", "eye_r", "teeth_upper", "teeth_lower"
  std::vector<glm::vec3> position;       // rest, m
  std::vector<glm::vec3> colour;         // albedo, RGB in [0, 1]
  std::vector<std::uint32_t> indices;    // triangles into this part's vertices, counter-clockwise from outside
  std::vector<std::vector<glm::vec3>> target;  // one per recipe: displacement (m) of every vertex; empty = none
};

inline constexpr float kMetresPerHeadUnit = 0.1f;

// The face (skin, eyelids, mouth interior), both eyeballs and both rows of
// teeth, with one target per recipe (in recipe order).
std::vector<MorphPart> morph_parts(const FaceDeformer& deformer, std::span<const MorphRecipe> recipes);

}  // namespace mien::sim
