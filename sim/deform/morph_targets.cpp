// Morph targets from the muscle model (morph_targets.hpp says what each
// target is and why the shares keep a parameter's field from counting twice).
#include "mien/sim/morph_targets.hpp"

#include <array>
#include <cmath>
#include <map>

namespace mien::sim {
namespace {

using Field = std::vector<glm::vec3>;  // one displacement per mesh vertex, head units

// The side mask of a recipe at x (head units): 1 on its side, 0 on the
// other, a smoothstep across the midline.
float side_mask(MorphSide side, float x) {
  if (side == MorphSide::both) return 1;
  float s = (x + kMorphSideBlend) / (2 * kMorphSideBlend);
  s = s < 0 ? 0 : (s > 1 ? 1 : s);
  const float left = s * s * (3 - 2 * s);
  return side == MorphSide::left ? left : 1 - left;
}

Field pose_minus_rest(const FaceDeformer& deformer, const Params& params) {
  DeformedFace posed;
  deformer.deform(params, posed);
  const auto& rest = deformer.mesh().position;
  Field d(rest.size());
  for (std::size_t v = 0; v < rest.size(); ++v) d[v] = posed.position[v] - rest[v];
  return d;
}

// A parameter at +1 or −1: key = param * 2 + (negative ? 1 : 0).
std::size_t response_key(const MorphTerm& t) { return t.param * 2 + (t.weight < 0 ? 1 : 0); }

class TargetBuilder {
 public:
  TargetBuilder(const FaceDeformer& deformer, std::span<const MorphRecipe> recipes)
      : deformer_(deformer), recipes_(recipes) {
    for (const MorphRecipe& r : recipes_) {
      if (r.kind == MorphKind::zero) continue;
      for (const MorphTerm& t : r.terms) response(t);
      if (r.kind == MorphKind::sum) add_to_denominators(r);
    }
  }

  Field target(const MorphRecipe& r) {
    const std::size_t n = deformer_.mesh().vertex_count();
    Field out(n, glm::vec3(0.0f));
    if (r.kind == MorphKind::sum) {
      float total = 0;
      for (const MorphTerm& t : r.terms) total += std::fabs(t.weight);
      if (total <= 0) return out;
      const auto& pos = deformer_.mesh().position;
      for (const MorphTerm& t : r.terms) {
        const Field& resp = response(t);
        const std::vector<float>& den = denominator_.at(response_key(t));
        const float unmasked = unmasked_.at(response_key(t));
        for (std::size_t v = 0; v < n; ++v) {
          // Where no recipe of this parameter keeps the side (a left muscle's
          // field reaching past the midline), its recipes share it unmasked.
          const float share = den[v] > 0 ? side_mask(r.side, pos[v].x) * std::fabs(t.weight) / den[v]
                                         : std::fabs(t.weight) / unmasked;
          out[v] += resp[v] * (share / total);
        }
      }
    } else if (r.kind == MorphKind::corrective) {
      Params all{};
      for (const MorphTerm& t : r.terms) all[t.param] = t.weight < 0 ? -1.0f : 1.0f;
      out = pose_minus_rest(deformer_, all);
      for (const MorphTerm& t : r.terms) {
        const Field& resp = response(t);
        for (std::size_t v = 0; v < n; ++v) out[v] -= resp[v];
      }
    }
    return out;
  }

 private:
  const Field& response(const MorphTerm& t) {
    const std::size_t key = response_key(t);
    auto it = responses_.find(key);
    if (it == responses_.end()) {
      Params p{};
      p[t.param] = t.weight < 0 ? -1.0f : 1.0f;
      it = responses_.emplace(key, pose_minus_rest(deformer_, p)).first;
    }
    return it->second;
  }

  void add_to_denominators(const MorphRecipe& r) {
    const auto& pos = deformer_.mesh().position;
    for (const MorphTerm& t : r.terms) {
      unmasked_[response_key(t)] += std::fabs(t.weight);
      auto& den = denominator_[response_key(t)];
      den.resize(pos.size(), 0.0f);
      for (std::size_t v = 0; v < pos.size(); ++v) den[v] += side_mask(r.side, pos[v].x) * std::fabs(t.weight);
    }
  }

  const FaceDeformer& deformer_;
  std::span<const MorphRecipe> recipes_;
  std::map<std::size_t, Field> responses_;
  std::map<std::size_t, std::vector<float>> denominator_;  // per vertex: sum of mask x |weight|
  std::map<std::size_t, float> unmasked_;                  // sum of |weight|
};

// Which exported part a mesh part belongs to.
constexpr std::array<const char*, 5> kPartNames = {"face", "eye_l", "eye_r", "teeth_upper", "teeth_lower"};

std::size_t export_part(Part p) {
  switch (p) {
    case Part::eye_l: return 1;
    case Part::eye_r: return 2;
    case Part::teeth_upper: return 3;
    case Part::teeth_lower: return 4;
    default: return 0;  // skin, eyelids, mouth interior
  }
}

bool all_zero(const std::vector<glm::vec3>& d) {
  for (const glm::vec3& v : d)
    if (v.x != 0 || v.y != 0 || v.z != 0) return false;
  return true;
}

}  // namespace

std::vector<MorphPart> morph_parts(const FaceDeformer& deformer, std::span<const MorphRecipe> recipes) {
  const FaceMesh& mesh = deformer.mesh();
  std::vector<MorphPart> parts(kPartNames.size());
  std::vector<std::uint32_t> local(mesh.vertex_count());
  for (std::size_t i = 0; i < parts.size(); ++i) parts[i].name = kPartNames[i];
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    MorphPart& part = parts[export_part(mesh.part[v])];
    local[v] = static_cast<std::uint32_t>(part.position.size());
    part.position.push_back(mesh.position[v] * kMetresPerHeadUnit);
    part.colour.push_back(mesh.albedo[v]);
  }
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    MorphPart& part = parts[export_part(mesh.part[mesh.indices[i]])];
    for (std::size_t k = 0; k < 3; ++k) part.indices.push_back(local[mesh.indices[i + k]]);
  }

  TargetBuilder builder(deformer, recipes);
  for (MorphPart& part : parts) part.target.resize(recipes.size());
  for (std::size_t r = 0; r < recipes.size(); ++r) {
    const Field field = builder.target(recipes[r]);
    for (MorphPart& part : parts) part.target[r].assign(part.position.size(), glm::vec3(0.0f));
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      glm::vec3 d = field[v] * kMetresPerHeadUnit;
      // Rounding noise of the rotations that leave a vertex where it was
      // (below 0.1 µm) is no displacement: it would make sparse data dense.
      if (std::fabs(d.x) < 1e-7f && std::fabs(d.y) < 1e-7f && std::fabs(d.z) < 1e-7f) d = glm::vec3(0.0f);
      parts[export_part(mesh.part[v])].target[r][local[v]] = d;
    }
    for (MorphPart& part : parts)
      if (all_zero(part.target[r])) part.target[r].clear();
  }
  return parts;
}

}  // namespace mien::sim
