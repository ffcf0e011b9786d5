#include "commands/face_morph.hpp"

#include <cstdlib>
#include <cstdio>
#include <limits>

#include "mien/exporter/mapping.hpp"
#include "mien/sim/deform.hpp"
#include "mien/sim/face_mesh.hpp"
#include "mien/sim/muscles.hpp"

namespace mien::cli {
namespace {

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

std::array<float, 3> to_array(const glm::vec3& v) { return {v.x, v.y, v.z}; }

exporter::MorphMesh to_morph_mesh(const sim::MorphPart& part) {
  // The writer's indices are 16-bit; the generated face has 16,219 vertices.
  if (part.position.size() > std::numeric_limits<std::uint16_t>::max()) {
    std::fprintf(stderr, "mien: internal error: %s has %zu vertices, more than 16-bit indices hold\n",
                 part.name.c_str(), part.position.size());
    std::abort();
  }
  exporter::MorphMesh mesh;
  mesh.name = part.name;
  for (const auto& p : part.position) mesh.positions.push_back(to_array(p));
  for (const auto& c : part.colour) mesh.colours.push_back(to_array(c));
  for (std::uint32_t i : part.indices) mesh.triangles.push_back(static_cast<std::uint16_t>(i));
  for (std::size_t b = 0; b < exporter::kBlendshapeCount && b < part.target.size(); ++b)
    for (const auto& d : part.target[b]) mesh.targets[b].push_back(to_array(d));
  return mesh;
}

}  // namespace

std::vector<sim::MorphRecipe> arkit_recipes() {
  std::vector<sim::MorphRecipe> recipes;
  for (const exporter::BlendshapeMapping& m : exporter::kArkitMapping) {
    sim::MorphRecipe r;
    r.kind = m.combine == exporter::Combine::sum   ? sim::MorphKind::sum
             : m.combine == exporter::Combine::min ? sim::MorphKind::corrective
                                                   : sim::MorphKind::zero;
    for (std::size_t t = 0; t < m.term_count; ++t)
      if (m.terms[t].weight != 0) r.terms.push_back({index(m.terms[t].param), m.terms[t].weight});
    r.side = ends_with(m.arkit, "Left") ? sim::MorphSide::left
             : ends_with(m.arkit, "Right") ? sim::MorphSide::right
                                           : sim::MorphSide::both;
    recipes.push_back(std::move(r));
  }
  return recipes;
}

std::vector<exporter::MorphMesh> simulator_face_meshes() {
  const sim::FaceMesh mesh = sim::build_face_mesh();
  const sim::FaceDeformer deformer(mesh, sim::default_muscles());
  const std::vector<sim::MorphRecipe> recipes = arkit_recipes();
  std::vector<exporter::MorphMesh> meshes;
  for (const sim::MorphPart& part : sim::morph_parts(deformer, recipes)) meshes.push_back(to_morph_mesh(part));
  return meshes;
}

}  // namespace mien::cli
