// The fuzzy emotion system (firmware/host/script/src/emotion.cpp, docs/emotion.md).
#include <gtest/gtest.h>

#include <string>

#include "mien/script/emotion.hpp"

namespace mien::script {

using script::EmotionIntensities;
using script::emotion_by_name;
using script::emotion_targets;
using script::kEmotionCount;
using script::kEmotionNames;
namespace {

EmotionIntensities only(Emotion e, double x) {
  EmotionIntensities v{};
  v[static_cast<std::size_t>(e)] = x;
  return v;
}

double at(const std::array<double, kParamCount>& t, Param p) { return t[index(p)]; }

// The facial area of a muscle parameter: 0 brows/forehead, 1 eyes/lids, 2 lower face.
int area(std::size_t p) {
  const int m = kParamInfo[p].muscle;
  if (m == 9 || m == 10 || m == 13 || m == 14 || m == 15) return 0;
  if (m == 16 || m == 17 || m == 18) return 1;
  return 2;
}

TEST(Emotion, NamesAreCaseInsensitive) {
  EXPECT_EQ(emotion_by_name("Happiness"), Emotion::happiness);
  EXPECT_EQ(emotion_by_name("SURPRISE"), Emotion::surprise);
  EXPECT_EQ(emotion_by_name("disgust"), Emotion::disgust);
  EXPECT_FALSE(emotion_by_name("joy"));
}

TEST(Emotion, EveryMuscleIsMonotoneInIntensityAndInRange) {
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    std::array<double, kParamCount> prev{};
    for (int i = 0; i <= 100; ++i) {
      const auto t = emotion_targets(only(static_cast<Emotion>(e), i / 100.0));
      for (std::size_t p = 0; p < kParamCount; ++p) {
        ASSERT_GE(t[p], prev[p] - 1e-12) << kEmotionNames[e] << " " << kParamInfo[p].name << " at " << i / 100.0;
        ASSERT_LE(t[p], 1.0);
        ASSERT_GE(t[p], 0.0);
      }
      prev = t;
    }
  }
}

TEST(Emotion, FullIntensityActivatesTheFacsPrototype) {
  const auto full = [](Emotion e) { return emotion_targets(only(e, 1.0)); };
  const auto h = full(Emotion::happiness);  // AU6 + 12
  EXPECT_GE(at(h, Param::zygomatic_major_l), 0.9);
  EXPECT_GE(at(h, Param::zygomatic_major_r), 0.9);
  EXPECT_GE(at(h, Param::orbicularis_oculi_orbitalis_l), 0.5);
  const auto sa = full(Emotion::sadness);  // AU1 + 4 + 15
  EXPECT_GE(at(sa, Param::frontalis_medialis_l), 0.5);
  EXPECT_GE(at(sa, Param::corrugator_supercilii_r), 0.5);
  EXPECT_GE(at(sa, Param::triangularis_l), 0.5);
  const auto su = full(Emotion::surprise);  // AU1 + 2 + 5 + 26
  EXPECT_GE(at(su, Param::frontalis_medialis_l), 0.9);
  EXPECT_GE(at(su, Param::frontalis_lateralis_r), 0.9);
  EXPECT_GE(at(su, Param::levator_palpebrae_superioris_l), 0.8);
  EXPECT_GE(at(su, Param::masseter), 0.5);
  const auto f = full(Emotion::fear);  // AU1 + 2 + 4 + 5 + 20 + 26
  for (const Param p : {Param::frontalis_medialis_l, Param::frontalis_lateralis_l, Param::corrugator_supercilii_l,
                        Param::levator_palpebrae_superioris_l, Param::risorius_l, Param::masseter})
    EXPECT_GE(at(f, p), 0.4) << kParamInfo[index(p)].name;
  const auto a = full(Emotion::anger);  // AU4 + 5 + 24
  EXPECT_GE(at(a, Param::corrugator_supercilii_l), 0.9);
  EXPECT_GE(at(a, Param::levator_palpebrae_superioris_l), 0.5);
  EXPECT_GE(at(a, Param::orbicularis_oris_pressor), 0.7);
  const auto d = full(Emotion::disgust);  // AU9 + 10 + 15 + 16
  for (const Param p : {Param::levator_labii_nasi_l, Param::levator_labii_superioris_l, Param::triangularis_l, Param::depressor_labii_l})
    EXPECT_GE(at(d, p), 0.4) << kParamInfo[index(p)].name;
}

TEST(Emotion, LowIntensityShowsInOneAreaAndMoreAreasJoinAsItGrows) {
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    const auto areas_at = [&](double x) {
      const auto t = emotion_targets(only(static_cast<Emotion>(e), x));
      bool shown[3] = {};
      for (std::size_t p = 0; p < kMuscleParamCount; ++p) shown[area(p)] |= t[p] > 0;
      return static_cast<int>(shown[0]) + shown[1] + shown[2];
    };
    EXPECT_EQ(areas_at(0.2), 1) << kEmotionNames[e];
    EXPECT_GE(areas_at(0.45), areas_at(0.2)) << kEmotionNames[e];
    EXPECT_GE(areas_at(1.0), 2) << kEmotionNames[e];
    EXPECT_GT(areas_at(1.0), areas_at(0.2)) << kEmotionNames[e];
  }
}

TEST(Emotion, IntensityChangesWhichMusclesTakePartNotOnlyTheirScale) {
  // Surprise: brows at 0.2, the jaw only from "strong" on.
  const auto low = emotion_targets(only(Emotion::surprise, 0.2));
  const auto high = emotion_targets(only(Emotion::surprise, 0.9));
  EXPECT_GT(at(low, Param::frontalis_medialis_l), 0);
  EXPECT_EQ(at(low, Param::masseter), 0);
  EXPECT_GT(at(high, Param::masseter), 0.3);
}

TEST(Emotion, InABlendEachEmotionHoldsItsOwnArea) {
  EmotionIntensities v{};
  v[static_cast<std::size_t>(Emotion::surprise)] = 0.8;
  v[static_cast<std::size_t>(Emotion::happiness)] = 0.8;
  const auto t = emotion_targets(v);
  for (const double x : t) {
    EXPECT_GE(x, 0);
    EXPECT_LE(x, 1);
  }
  EXPECT_GT(at(t, Param::frontalis_medialis_l), 0.5) << "surprise keeps the brows";
  EXPECT_GT(at(t, Param::zygomatic_major_l), 0.5) << "happiness keeps the mouth";
  EXPECT_EQ(at(t, Param::masseter), 0) << "surprise's jaw yields the lower face to the smile";
  EXPECT_NE(at(t, Param::levator_palpebrae_superioris_l) > 0, at(t, Param::orbicularis_oculi_orbitalis_l) > 0)
      << "the eyes shown by one of them, not mixed";

  EmotionIntensities w{};
  w[static_cast<std::size_t>(Emotion::sadness)] = 0.7;
  w[static_cast<std::size_t>(Emotion::anger)] = 0.7;
  const auto u = emotion_targets(w);  // both want the brows first: the stronger claim holds them
  const bool sad_brows = at(u, Param::frontalis_medialis_l) > 0, angry_brows = at(u, Param::depressor_glabellae_l) > 0;
  EXPECT_NE(sad_brows, angry_brows) << "one emotion holds an area";
}

}  // namespace
}  // namespace mien::script
