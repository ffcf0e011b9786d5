// morph_parts: the targets recombine into the muscle model's face
// (rest + sum of weight x target = the deformed face) where the model is
// linear, shared parameters are not counted twice, sides split cleanly,
// and the parts partition the mesh.
#include <gtest/gtest.h>

#include <cmath>

#include "mien/engine/params.hpp"
#include "mien/sim/morph_targets.hpp"

namespace mien::sim {
namespace {

std::size_t P(Param p) { return index(p); }

class MorphTargets : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new FaceMesh(build_face_mesh());
    deformer_ = new FaceDeformer(*mesh_, default_muscles());
    const std::vector<MorphRecipe> recipes = {
        {MorphKind::sum, {{P(Param::zygomatic_major_l), 1}}, MorphSide::left},             // 0
        {MorphKind::sum, {{P(Param::orbicularis_oculi_orbitalis_l), 0.5f}}, MorphSide::left},  // 1
        {MorphKind::sum, {{P(Param::orbicularis_oculi_orbitalis_l), 1}}, MorphSide::left},     // 2
        {MorphKind::sum, {{P(Param::orbicularis_oris_pressor), 1}}, MorphSide::left},          // 3
        {MorphKind::sum, {{P(Param::orbicularis_oris_pressor), 1}}, MorphSide::right},         // 4
        {MorphKind::corrective, {{P(Param::orbicularis_oris_pressor), 1}, {P(Param::masseter), 1}}, MorphSide::both},
        {MorphKind::sum, {{P(Param::masseter), 1}}, MorphSide::both},  // 6
        {MorphKind::zero, {}, MorphSide::both},                        // 7
    };
    parts_ = new std::vector<MorphPart>(morph_parts(*deformer_, recipes));
  }
  static void TearDownTestSuite() {
    delete parts_;
    delete deformer_;
    delete mesh_;
  }

  // Largest distance (m) between rest + sum w_r target_r and the deformed face.
  static double worst(const Params& params, const std::vector<std::pair<std::size_t, float>>& weights) {
    DeformedFace posed;
    deformer_->deform(params, posed);
    std::vector<glm::vec3> recombined;
    for (const MorphPart& part : *parts_) {
      for (std::size_t v = 0; v < part.position.size(); ++v) {
        glm::vec3 p = part.position[v];
        for (const auto& [r, w] : weights)
          if (!part.target[r].empty()) p += part.target[r][v] * w;
        recombined.push_back(p);
      }
    }
    // morph_parts keeps the mesh's vertex order within each part: walk the mesh the same way.
    std::vector<std::size_t> seen(parts_->size(), 0);
    std::size_t offset[8] = {};
    for (std::size_t i = 1; i < parts_->size(); ++i) offset[i] = offset[i - 1] + (*parts_)[i - 1].position.size();
    double w = 0;
    for (std::size_t v = 0; v < mesh_->vertex_count(); ++v) {
      const Part part = mesh_->part[v];
      const std::size_t k = part == Part::eye_l ? 1 : part == Part::eye_r ? 2 : part == Part::teeth_upper ? 3
                            : part == Part::teeth_lower ? 4 : 0;
      const glm::vec3 d = recombined[offset[k] + seen[k]++] - posed.position[v] * kMetresPerHeadUnit;
      w = std::max(w, static_cast<double>(std::sqrt(glm::dot(d, d))));
    }
    return w;
  }

  static FaceMesh* mesh_;
  static FaceDeformer* deformer_;
  static std::vector<MorphPart>* parts_;
};
FaceMesh* MorphTargets::mesh_ = nullptr;
FaceDeformer* MorphTargets::deformer_ = nullptr;
std::vector<MorphPart>* MorphTargets::parts_ = nullptr;

TEST_F(MorphTargets, PartsPartitionTheMesh) {
  ASSERT_EQ(parts_->size(), 5u);
  std::size_t n = 0;
  for (const MorphPart& p : *parts_) {
    n += p.position.size();
    EXPECT_EQ(p.colour.size(), p.position.size());
    EXPECT_EQ(p.target.size(), 8u);
    for (std::uint32_t i : p.indices) EXPECT_LT(i, p.position.size());
  }
  EXPECT_EQ(n, mesh_->vertex_count());
  EXPECT_EQ((*parts_)[0].name, "face");
  EXPECT_EQ((*parts_)[4].name, "teeth_lower");
}

TEST_F(MorphTargets, ALinearMuscleRecombinesExactly) {
  Params p{};
  p[P(Param::zygomatic_major_l)] = 0.5f;
  EXPECT_LT(worst(p, {{0, 0.5f}}), 1e-6);
  EXPECT_TRUE((*parts_)[0].target[0].size() > 0);
}

TEST_F(MorphTargets, AParameterFeedingTwoTargetsIsNotCountedTwice) {
  Params p{};
  p[P(Param::orbicularis_oculi_orbitalis_l)] = 1;
  // The mapping's weights: 0.5 and 1.
  EXPECT_LT(worst(p, {{1, 0.5f}, {2, 1.0f}}), 1e-6);
  EXPECT_GT(worst(p, {{2, 1.0f}}), 1e-4);  // one alone is not the whole field
}

TEST_F(MorphTargets, LeftAndRightHalvesAddUpToTheWhole) {
  Params p{};
  p[P(Param::orbicularis_oris_pressor)] = 1;
  EXPECT_LT(worst(p, {{3, 1.0f}, {4, 1.0f}}), 1e-6);
  // The left target leaves the face's right side (x < -5 mm) alone.
  const MorphPart& face = (*parts_)[0];
  ASSERT_FALSE(face.target[3].empty());
  for (std::size_t v = 0; v < face.position.size(); ++v) {
    if (face.position[v].x < -0.006f) {
      EXPECT_EQ(face.target[3][v], glm::vec3(0.0f));
    }
  }
}

TEST_F(MorphTargets, TheCorrectiveMakesTheCombinationExact) {
  Params p{};
  p[P(Param::orbicularis_oris_pressor)] = 1;
  p[P(Param::masseter)] = 1;
  EXPECT_LT(worst(p, {{3, 1.0f}, {4, 1.0f}, {5, 1.0f}, {6, 1.0f}}), 1e-6);
  // The jaw moves the lower teeth, not the upper ones.
  EXPECT_FALSE((*parts_)[4].target[6].empty());
  EXPECT_TRUE((*parts_)[3].target[6].empty());
}

TEST_F(MorphTargets, AZeroRecipeMovesNothing) {
  for (const MorphPart& part : *parts_) EXPECT_TRUE(part.target[7].empty()) << part.name;
}

}  // namespace
}  // namespace mien::sim
