#include "mien/script/emotion.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "mien/text.hpp"

namespace mien::script {
namespace {

// A fuzzy rule system (docs/emotion.md), mien's own: the paper's (Bui et al.
// 2001) tables are not published. Grounded in Ekman & Friesen's "Unmasking
// the Face": at low intensity an emotion shows in one facial area, more
// areas join as it grows, and in a blend each emotion holds its own area.
enum Area : std::uint8_t { brows, eyes, lower_face };
constexpr std::size_t kAreaCount = 3;

struct Level {
  Param param;  // a left-side parameter stands for both sides
  double level; // at full intensity
};
struct Prototype {
  Area order[kAreaCount];  // the areas in the order they show as intensity grows
  std::size_t area_count;
  std::vector<Level> muscles[kAreaCount];  // by Area
};

// EMFACS prototypes (reference-data.md: happiness 6+12, sadness 1+4+15 (+17),
// surprise 1+2+5+26, fear 1+2+4+5+20+26, anger 4+5+7+23/24, disgust 9+15+16
// with 10) through the FACS column of paper-notes §1; levels are mien's.
const Prototype kPrototypes[kEmotionCount] = {
    /* happiness: the smile first, then the cheeks raise the lower lids (AU6) */
    {{lower_face, eyes, brows}, 2,
     {{}, {{Param::orbicularis_oculi_orbitalis_l, 0.7}}, {{Param::zygomatic_major_l, 1.0}, {Param::zygomatic_minor_l, 0.6}}}},
    /* sadness: the inner brows first (AU1+4), then the mouth corners down (AU15) with the chin boss
       raised (AU17: Ekman & Friesen, "Unmasking the Face", on sadness's lower face) */
    {{brows, lower_face, eyes}, 2,
     {{{Param::frontalis_medialis_l, 0.8}, {Param::corrugator_supercilii_l, 0.6}, {Param::depressor_supercilii_l, 0.4}},
      {},
      {{Param::triangularis_l, 0.8}, {Param::mentalis_l, 0.6}}}},
    /* surprise: brows (AU1+2), then the eyes wide (AU5), then the jaw (AU26) */
    {{brows, eyes, lower_face}, 3,
     {{{Param::frontalis_medialis_l, 1.0}, {Param::frontalis_lateralis_l, 1.0}},
      {{Param::levator_palpebrae_superioris_l, 0.9}},
      {{Param::masseter, 0.6}}}},
    /* fear: the eyes (AU5), then the brows (AU1+2+4), then the mouth stretched (AU20+26) */
    {{eyes, brows, lower_face}, 3,
     {{{Param::frontalis_medialis_l, 0.9}, {Param::frontalis_lateralis_l, 0.6}, {Param::corrugator_supercilii_l, 0.6},
       {Param::depressor_supercilii_l, 0.4}},
      {{Param::levator_palpebrae_superioris_l, 1.0}},
      {{Param::risorius_l, 0.8}, {Param::masseter, 0.5}}}},
    /* anger: the brows lowered and drawn together (AU4), then the lips pressed (AU24), then the glare (AU5) */
    {{brows, lower_face, eyes}, 3,
     {{{Param::corrugator_supercilii_l, 1.0}, {Param::depressor_supercilii_l, 0.8}, {Param::depressor_glabellae_l, 0.7}},
      {{Param::levator_palpebrae_superioris_l, 0.6}},
      {{Param::orbicularis_oris_pressor, 0.8}}}},
    /* disgust: the nose and upper lip (AU9+10) with the lower lip (AU15+16), then the cheeks (AU6), then the brows (AU4) */
    {{lower_face, eyes, brows}, 3,
     {{{Param::depressor_glabellae_l, 0.4}},
      {{Param::orbicularis_oculi_orbitalis_l, 0.4}},
      {{Param::levator_labii_nasi_l, 0.9}, {Param::triangularis_l, 0.5}, {Param::depressor_labii_l, 0.6},
       {Param::levator_labii_superioris_l, 0.5}}}},
};

// Fuzzy sets on an intensity: none, slight, moderate, strong, extreme,
// triangles peaking at 0, 0.25, 0.5, 0.75, 1 (a partition of unity: the
// memberships of any intensity sum to 1).
constexpr std::size_t kSetCount = 5;
constexpr double kPeaks[kSetCount] = {0.0, 0.25, 0.5, 0.75, 1.0};

void memberships(double x, double (&mu)[kSetCount]) {
  for (std::size_t k = 0; k < kSetCount; ++k) {
    const double d = std::abs(x - kPeaks[k]) / 0.25;
    mu[k] = d < 1 ? 1 - d : 0;
  }
}

// The rules: IF intensity IS <set> THEN the n-th area of the emotion shows
// at this fraction of its prototype (rows: sets; columns: first, second,
// third area). The first area shows from "slight" on, the second from
// "moderate", the third from "strong"; "extreme" is the full prototype.
constexpr double kRules[kSetCount][kAreaCount] = {
    /* none     */ {0.0, 0.0, 0.0},
    /* slight   */ {0.45, 0.0, 0.0},
    /* moderate */ {0.7, 0.4, 0.0},
    /* strong   */ {0.88, 0.72, 0.45},
    /* extreme  */ {1.0, 1.0, 1.0},
};

// How much of each area an emotion shows at intensity x: the rules'
// consequents weighted by the memberships (zero-order Sugeno; with a
// partition of unity no normalisation is needed). Monotone in x because
// every column of kRules is non-decreasing.
void area_levels(const Prototype& e, double x, double (&out)[kAreaCount]) {
  double mu[kSetCount];
  memberships(x < 0 ? 0 : (x > 1 ? 1 : x), mu);
  for (auto& v : out) v = 0;
  for (std::size_t n = 0; n < e.area_count; ++n)
    for (std::size_t k = 0; k < kSetCount; ++k) out[e.order[n]] += mu[k] * kRules[k][n];
}

// In a blend each area goes to the emotion that shows it most, an
// emotion's earlier areas weighing a little more (its characteristic area
// wins a tie: surprise keeps the brows, happiness the mouth).
constexpr double kRankWeight[kAreaCount] = {1.0, 0.9, 0.8};

}  // namespace

const char* const kEmotionNames[kEmotionCount] = {"happiness", "sadness", "surprise", "fear", "anger", "disgust"};

std::optional<Emotion> emotion_by_name(std::string_view name) {
  const std::string lower = ascii_lower(name);
  for (std::size_t e = 0; e < kEmotionCount; ++e)
    if (lower == kEmotionNames[e]) return static_cast<Emotion>(e);
  return std::nullopt;
}

std::array<double, kParamCount> emotion_targets(const EmotionIntensities& intensities) {
  double level[kEmotionCount][kAreaCount];
  for (std::size_t e = 0; e < kEmotionCount; ++e) area_levels(kPrototypes[e], intensities[e], level[e]);
  std::array<double, kParamCount> out{};
  for (std::size_t a = 0; a < kAreaCount; ++a) {
    std::size_t holder = kEmotionCount;
    double best = 0;
    for (std::size_t e = 0; e < kEmotionCount; ++e) {
      const Prototype& p = kPrototypes[e];
      std::size_t rank = 0;
      while (rank < p.area_count && p.order[rank] != a) ++rank;
      if (rank == p.area_count || p.muscles[a].empty()) continue;
      const double claim = level[e][a] * kRankWeight[rank];
      if (claim > best) {
        best = claim;
        holder = e;
      }
    }
    if (holder == kEmotionCount) continue;
    for (const Level& l : kPrototypes[holder].muscles[a]) {
      const std::size_t p = index(l.param);
      const std::size_t sides = kParamInfo[p].side == Side::left ? 2 : 1;
      for (std::size_t s = 0; s < sides; ++s) out[p + s] = std::min(1.0, level[holder][a] * l.level);
    }
  }
  return out;
}

}  // namespace mien::script
