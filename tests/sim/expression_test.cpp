// What each emotion display shows, region by region (Ekman & Friesen's
// three areas, reference-data.md), measured on the face at the display's
// apex (expressions.hpp: played through the front-end and the engine) at
// 640×480: white above the iris from the rendered pixels; brows and mouth
// corners from the posed mesh's vertices projected by the renderer's camera
// (a vertex is where the skin is, whatever its shading). Screen y is down.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "expressions.hpp"
#include "mien/sim/face_renderer.hpp"

namespace mien::sim {
namespace {

constexpr int kWidth = 640, kHeight = 480;

FaceRenderer& renderer() {
  static FaceRenderer r(kWidth, kHeight);
  return r;
}

// The front-most skin vertex within 0.03 head units of (x, y) at rest.
std::uint32_t skin_vertex_near(float x, float y) {
  const FaceMesh& m = renderer().mesh();
  std::uint32_t best = 0;
  float best_z = -1e9f;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::vec3 p = m.position[v];
    if (m.part[v] != Part::skin || std::fabs(p.x - x) > 0.03f || std::fabs(p.y - y) > 0.03f) continue;
    if (p.z > best_z) {
      best_z = p.z;
      best = static_cast<std::uint32_t>(v);
    }
  }
  return best;
}

ScreenPoint projected(std::uint32_t v) { return renderer().rasterizer().project(renderer().posed().position[v]); }

bool is_iris(Rgb p) { return p.b > p.r + 12 || (p.r + p.g + p.b < 200 && std::abs(p.r - p.g) < 12); }
bool is_sclera(Rgb p) { return p.r > 140 && p.b * 100 > p.r * 85 && p.g * 100 > p.r * 85 && !is_iris(p); }

// Sclera pixels directly above the iris, in the three columns through the
// pupil's centre, summed over both eyes.
int white_above_iris(const Image& img) {
  int white = 0;
  for (int eye = 0; eye < 2; ++eye) {
    const glm::vec3 c = renderer().mesh().landmarks.eye_centre[eye];
    const float r = renderer().mesh().landmarks.eye_radius;
    const ScreenPoint centre = renderer().rasterizer().project(c + glm::vec3(0, 0, r));
    const int cx = static_cast<int>(std::lround(centre.x)), cy = static_cast<int>(std::lround(centre.y));
    for (int x = cx - 1; x <= cx + 1; ++x) {
      int top = cy;  // the iris's topmost pixel in this column
      while (top > cy - 40 && is_iris(img.at(x, top - 1))) --top;
      for (int y = top - 1; y >= top - 8; --y) white += is_sclera(img.at(x, y));
    }
  }
  return white;
}

struct Measures {
  int white_above = 0;
  double corner_y = 0;        // mean screen y of the mouth corners
  double inner_brow_y = 0;    // mean screen y of the brows' inner ends
  double outer_brow_y = 0;
  double brow_gap = 0;        // screen x between the inner ends
  double chin_y = 0;          // screen y of the chin boss (the skin over the mentalis)
  double mouth_width = 0;     // screen x between the mouth corners
  double mouth_height = 0;    // screen y between the middles of the lips
  double corner_depth = 0;    // mean z of the corners (head units; < rest: pulled back)
  int see_through = 0;        // background pixels (bluer than red) round the mouth
  float forehead_shade = 1;   // least light left by creases on the forehead (1: no lines)
  float glabella_shade = 1;   // between the brows
};

// The least crease shade over skin vertices in a rest-pose box (head units).
float least_shade(float x0, float y0, float x1, float y1) {
  const FaceMesh& m = renderer().mesh();
  float least = 1;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::vec3 p = m.position[v];
    if (m.part[v] == Part::skin && p.z > 0.3f && p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1)
      least = std::fmin(least, renderer().posed().shade[v]);
  }
  return least;
}

Measures measure(const Params& params) {
  const Image& img = renderer().render(params);
  const FaceLandmarks& l = renderer().mesh().landmarks;
  Measures m;
  m.white_above = white_above_iris(img);
  const float cx = l.mouth_corner_x;
  const std::uint32_t corner_l = skin_vertex_near(cx, l.mouth_y), corner_r = skin_vertex_near(-cx, l.mouth_y);
  m.corner_y = 0.5 * (projected(corner_l).y + projected(corner_r).y);
  {
    const ScreenPoint a = projected(corner_r), b = projected(corner_l);
    for (int y = static_cast<int>(a.y) - 30; y <= static_cast<int>(a.y) + 40; ++y)
      for (int x = static_cast<int>(a.x) - 12; x <= static_cast<int>(b.x) + 12; ++x) {
        const Rgb px = img.at(x, y);
        m.see_through += px.b > px.r + 5;
      }
  }
  m.mouth_width = projected(corner_l).x - projected(corner_r).x;
  m.corner_depth = 0.5 * (renderer().posed().position[corner_l].z + renderer().posed().position[corner_r].z);
  // The lips' middles, 0.04 above and below the mouth line (inside the lips'
  // red, off the split line where an upper and a lower copy coincide).
  m.mouth_height = projected(skin_vertex_near(0.0f, l.mouth_y - 0.04f)).y - projected(skin_vertex_near(0.0f, l.mouth_y + 0.04f)).y;
  const ScreenPoint inner_l = projected(skin_vertex_near(0.14f, 0.32f)), inner_r = projected(skin_vertex_near(-0.14f, 0.32f));
  m.inner_brow_y = 0.5 * (inner_l.y + inner_r.y);
  m.outer_brow_y = 0.5 * (projected(skin_vertex_near(0.42f, 0.32f)).y + projected(skin_vertex_near(-0.42f, 0.32f)).y);
  m.brow_gap = inner_l.x - inner_r.x;
  m.chin_y = projected(skin_vertex_near(0.0f, -0.82f)).y;
  m.forehead_shade = least_shade(-0.3f, 0.42f, 0.3f, 0.66f);
  m.glabella_shade = least_shade(-0.08f, 0.24f, 0.08f, 0.44f);
  return m;
}

const std::map<std::string, Measures>& all() {
  static const std::map<std::string, Measures> measures = [] {
    std::map<std::string, Measures> out;
    for (const auto& e : test::kExpressions) {
      Params p{};
      std::string error;
      EXPECT_TRUE(test::expression_params(e, p, error)) << e.name << ": " << error;
      out[e.name] = measure(p);
    }
    return out;
  }();
  return measures;
}

// Measured: surprise 18 px, fear 12 px of white; every other state 0.
TEST(SimExpression, WhiteAboveTheIrisOnlyInSurpriseAndFear) {
  for (const auto& [name, m] : all()) {
    if (name == "surprise" || name == "fear")
      EXPECT_GE(m.white_above, 6) << name << ": the raised upper lid shows white above the iris (px)";
    else
      EXPECT_LE(m.white_above, 1) << name << ": the upper lid covers the top of the iris (px of white)";
  }
}

TEST(SimExpression, HappinessRaisesAndSadnessLowersTheMouthCorners) {
  const double rest = all().at("rest").corner_y;
  // Measured: happiness 9 px up, sadness 3.6 px down.
  EXPECT_LT(all().at("happiness").corner_y, rest - 4.0) << "rest " << rest;
  EXPECT_GT(all().at("sadness").corner_y, rest + 2.0) << "rest " << rest;
}

// Sadness raises the chin boss (AU17, mentalis; Ekman & Friesen); no other
// display moves it up.
TEST(SimExpression, SadnessRaisesTheChinBoss) {
  const double rest = all().at("rest").chin_y;
  // Measured: sadness 4.5 px up (1.9 px before mentalis's k went from 0.025 to 0.06).
  EXPECT_LT(all().at("sadness").chin_y, rest - 2.0) << "rest " << rest << ", sadness " << all().at("sadness").chin_y;
  for (const char* name : {"happiness", "surprise", "fear", "anger"})
    EXPECT_GE(all().at(name).chin_y, rest - 0.5) << name;
}

TEST(SimExpression, SadnessAndFearRaiseTheInnerBrows) {
  const Measures& rest = all().at("rest");
  // Measured: sadness 4.8 px, fear 5.6 px up; sadness's outer ends stay.
  for (const char* name : {"sadness", "fear"}) {
    EXPECT_LT(all().at(name).inner_brow_y, rest.inner_brow_y - 3.0) << name;
  }
  // Sadness's oblique line: the inner ends rise more than the outer.
  const Measures& sad = all().at("sadness");
  EXPECT_GT((rest.inner_brow_y - sad.inner_brow_y) - (rest.outer_brow_y - sad.outer_brow_y), 2.0);
}

TEST(SimExpression, AngerDrawsTheBrowsTogether) {
  // Measured: the gap 23 px narrower, the inner ends 6 px lower.
  const double rest = all().at("rest").brow_gap, anger = all().at("anger").brow_gap;
  EXPECT_LT(anger, rest - 4.0) << "gap between the inner brows, px: rest " << rest << ", anger " << anger;
  EXPECT_GT(all().at("anger").inner_brow_y, all().at("rest").inner_brow_y + 1.5) << "and lowers them";
}

// Disgust lowers the inner brows (AU4 beside AU9+10, Ekman & Friesen): the
// depressor glabellae draws them and the skin between them down towards the
// root of the nose. Only anger and disgust lower them; sadness, fear and
// surprise raise them (above); happiness leaves them alone.
TEST(SimExpression, DisgustLowersTheInnerBrows) {
  const Measures& rest = all().at("rest");
  // Measured: disgust 2.2 px lower and 2.5 px closer (0.0 and 0.0 when the
  // muscle's zone ended short of the brows); anger 6.1 px lower.
  const Measures& disgust = all().at("disgust");
  EXPECT_GT(disgust.inner_brow_y, rest.inner_brow_y + 1.0) << "rest " << rest.inner_brow_y << ", disgust " << disgust.inner_brow_y;
  EXPECT_LT(disgust.brow_gap, rest.brow_gap - 1.0) << "and draws them slightly together";
  EXPECT_NEAR(all().at("happiness").inner_brow_y, rest.inner_brow_y, 0.5);
  EXPECT_NEAR(all().at("happiness").brow_gap, rest.brow_gap, 0.5);
}

// Fear's lips are stretched back (AU20, risorius) over a lowered jaw: a
// wide mouth, not surprise's open oval (AU26 alone); the corners go back
// and sideways, not up as in a smile.
TEST(SimExpression, FearStretchesTheLipsBack) {
  const Measures &rest = all().at("rest"), &fear = all().at("fear"), &surprise = all().at("surprise");
  const double fear_ratio = fear.mouth_width / fear.mouth_height, surprise_ratio = surprise.mouth_width / surprise.mouth_height;
  std::printf("mouth width/height: rest %.1f/%.1f, surprise %.1f/%.1f = %.2f, fear %.1f/%.1f = %.2f; corner y rest %.1f fear %.1f; corner z rest %.3f fear %.3f\n",
              rest.mouth_width, rest.mouth_height, surprise.mouth_width, surprise.mouth_height, surprise_ratio,
              fear.mouth_width, fear.mouth_height, fear_ratio, rest.corner_y, fear.corner_y, rest.corner_depth, fear.corner_depth);
  // Measured: width/height surprise 1.69, fear 2.42 (1.95 when the
  // risorius's zone peaked half-way to its attachment); fear's mouth 21 px
  // wider than at rest (2.2), its corners 5.4 px lower and 0.061 further
  // back (0.007).
  EXPECT_GT(fear_ratio, surprise_ratio + 0.4);
  EXPECT_GT(fear.mouth_width, rest.mouth_width + 12.0) << "corners stretched sideways (px)";
  EXPECT_GE(fear.corner_y, rest.corner_y - 0.5) << "the corners not raised (px, y down)";
  EXPECT_LT(fear.corner_depth, rest.corner_depth - 0.03) << "the corners pulled back (head units)";
}

// The open mouth's height in screen px between the two copies of the mouth
// line (the upper stays, the lower rides on the jaw) in the grid column
// nearest x, for the pose last rendered.
double mouth_gap_at(float x) {
  const FaceMesh& m = renderer().mesh();
  double top = 1e9, bottom = -1e9;
  float best_dx = 1;
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    if (m.part[v] == Part::skin && m.position[v].z > 0.4f && std::fabs(m.position[v].y - m.landmarks.mouth_y) < 1e-4f)
      best_dx = std::fmin(best_dx, std::fabs(m.position[v].x - x));
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::vec3 p = m.position[v];
    if (m.part[v] != Part::skin || p.z <= 0.4f || std::fabs(p.y - m.landmarks.mouth_y) >= 1e-4f) continue;
    if (std::fabs(p.x - x) > best_dx + 1e-5f) continue;
    const double y = projected(static_cast<std::uint32_t>(v)).y;
    top = std::fmin(top, y);
    bottom = std::fmax(bottom, y);
  }
  return bottom - top;
}

// The open mouth tapers to its corners: the lips part evenly less towards
// each corner, with no stretch of a gap under a pixel (a dark seam through
// the lips) between where they part and the corner.
TEST(SimExpression, TheOpenMouthTapersToItsCorners) {
  Params p{};
  std::string error;
  for (const auto& e : test::kExpressions)
    if (std::string(e.name) == "surprise") {
      ASSERT_TRUE(test::expression_params(e, p, error)) << error;
    }
  renderer().render(p);
  const float c = renderer().mesh().landmarks.mouth_corner_x;
  const double middle = mouth_gap_at(0), at_70 = mouth_gap_at(0.7f * c), at_85 = mouth_gap_at(0.85f * c);
  std::printf("surprise's mouth open at x = 0: %.1f px, 0.7 corner %.1f, 0.85 corner %.1f\n", middle, at_70, at_85);
  // Measured: 31.5, 26.2, 7.2 px (31.5, 4.3, 0.5 when the lips met within a
  // column past 0.6 of the corner and left a seam to it).
  EXPECT_GT(at_70, 0.5 * middle);
  EXPECT_GT(at_85, 2.5) << "px";
  EXPECT_LT(at_85, at_70);
}

// No display opens a hole through the lips: where they part, the mouth's
// cavity is behind them, never the background.
TEST(SimExpression, NothingShowsThroughTheMouth) {
  // Measured: 0 px in every state; happiness 30 px through its parted
  // corners and fear 24 px through its stretched ones when the cavity was
  // 0.27 x 0.15 (happiness 10 px at 0.32 x 0.15).
  for (const auto& [name, m] : all()) EXPECT_EQ(m.see_through, 0) << name;
}

// Forehead lines when the brows are raised (surprise, fear, sadness's inner
// brows), frown lines between them in anger; none at rest.
TEST(SimExpression, CreasesShowWhereTheMusclesFold) {
  for (const char* name : {"surprise", "fear", "sadness"})
    EXPECT_LT(all().at(name).forehead_shade, 0.85f) << name << ": forehead lines";
  EXPECT_LT(all().at("anger").glabella_shade, 0.7f) << "vertical lines between the brows";
  EXPECT_EQ(all().at("rest").forehead_shade, 1.0f);
  EXPECT_EQ(all().at("rest").glabella_shade, 1.0f);
  EXPECT_EQ(all().at("happiness").glabella_shade, 1.0f);
}

}  // namespace
}  // namespace mien::sim
