// Waters-style deformation of the face by the 40 parameters: linear muscles
// and sphincters displace skin vertices (weights precomputed from the rest
// pose), the jaw rotates the lower face, eyelids and eyeballs rotate about
// the eye centres, and the whole head turns on the neck. Deterministic:
// float arithmetic without transcendental functions per vertex.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mien/engine/params.hpp"
#include "mien/sim/face_mesh.hpp"
#include "mien/sim/glm.hpp"
#include "mien/sim/muscles.hpp"

namespace mien::sim {

// The 40 parameters as floats: muscles in [0, 1], eye/head in [−1, 1].
using Params = std::array<float, kParamCount>;

struct DeformedFace {
  std::vector<glm::vec3> position;
  std::vector<glm::vec3> normal;  // unit vertex normals (area-weighted face normals)
  std::vector<float> shade;       // light left by the creases, in [0.35, 1] (1: none)
};

class FaceDeformer {
 public:
  FaceDeformer(const FaceMesh& mesh, const MuscleSet& muscles);

  // Poses the face; out is resized on first use and reused after.
  void deform(const Params& params, DeformedFace& out) const;
  // The same without the normals (out.normal left empty): the rasterizer
  // computes those of the vertices it draws, about half of them.
  void pose(const Params& params, DeformedFace& out) const;

  const FaceMesh& mesh() const { return mesh_; }
  // Skin vertices a parameter's muscles move (for tests and docs).
  std::size_t influence_count(std::size_t param) const { return influences_[param].size(); }

 private:
  struct Influence {
    std::uint32_t vertex;
    glm::vec3 displacement;  // at contraction 1
  };
  struct RigidPart {
    std::vector<std::uint32_t> vertices;
  };

  void add_linear(const LinearMuscle& m);
  void add_sphincter(const Sphincter& s);
  void add_crease(const Crease& c);
  void apply_creases(const Params& params, DeformedFace& out) const;
  void compute_normals(DeformedFace& out) const;

  const FaceMesh& mesh_;
  MuscleSet muscles_;
  std::array<std::vector<Influence>, kParamCount> influences_;
  struct Darkening {
    std::uint32_t vertex;
    float depth;  // at contraction 1
  };
  std::array<std::vector<Darkening>, kParamCount> creases_;
  std::vector<std::uint32_t> jaw_vertices_;
  std::array<RigidPart, kPartCount> parts_;
};

}  // namespace mien::sim
