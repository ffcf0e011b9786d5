// The skin stays smooth where the muscles move it: no fold under the lower
// lip, no dent at the jawline where the triangularis is attached, a
// hairline that stays a smooth curve when the frontalis raises the brows,
// a raised cheek without a band of shade across it, a nasolabial crease
// that is a line rather than a row of dots, no pouch under the open jaw. Measured on each
// emotion display at its apex (expressions.hpp) at 640×480, from the posed
// mesh (skin folds and dents) and the rendered pixels (shading).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "expressions.hpp"
#include "mien/sim/face_renderer.hpp"

namespace mien::sim {
namespace {

constexpr int kWidth = 640, kHeight = 480;

FaceRenderer& renderer() {
  static FaceRenderer r(kWidth, kHeight);
  return r;
}

Params params_of(const char* name) {
  for (const auto& e : test::kExpressions) {
    if (std::string(e.name) != name) continue;
    Params p{};
    std::string error;
    EXPECT_TRUE(test::expression_params(e, p, error)) << name << ": " << error;
    return p;
  }
  ADD_FAILURE() << "no expression " << name;
  return {};
}

struct Box {
  float x0, y0, x1, y1;  // rest-pose head units, |x| (both sides of the face)
  bool holds(const glm::vec3& p) const {
    const float ax = std::fabs(p.x);
    return ax >= x0 && ax <= x1 && p.y >= y0 && p.y <= y1;
  }
};

// The least ratio of posed to rest front-view (x, y) area over the skin's
// front triangles whose rest centroid lies in the box: 1 where the skin only
// moves, ½ where it is squeezed to half, ≤ 0 where it folds over itself.
double least_area_ratio(const Box& box) {
  const FaceMesh& m = renderer().mesh();
  const std::vector<glm::vec3>& posed = renderer().posed().position;
  const auto area = [](glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    return static_cast<double>((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
  };
  double least = 1e9;
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const std::uint32_t a = m.indices[i], b = m.indices[i + 1], c = m.indices[i + 2];
    if (m.part[a] != Part::skin) continue;
    const glm::vec3 centroid = (m.position[a] + m.position[b] + m.position[c]) / 3.0f;
    if (centroid.z < 0.4f || !box.holds(centroid)) continue;
    const double rest = area(m.position[a], m.position[b], m.position[c]);
    // Triangles facing the viewer at rest only (normal within 60° of +z): the
    // front view of one seen edge-on flips with any motion.
    const glm::vec3 n = glm::cross(m.position[b] - m.position[a], m.position[c] - m.position[a]);
    if (std::fabs(rest) < 0.5 * static_cast<double>(glm::length(n))) continue;
    least = std::min(least, area(posed[a], posed[b], posed[c]) / rest);
  }
  return least;
}

// The steepest step of a line of skin across the face: the skin vertices
// `on_line` picks (rest pose), sorted across the face; the largest change in
// their vertical displacement from one to the next (at least 0.01 head
// units apart), per unit of x. 0 where the line moves as a whole; a zigzag
// of peaks over each muscle is ≈ 1.
template <typename OnLine>
double steepest_step(OnLine on_line, const char* what) {
  const FaceMesh& m = renderer().mesh();
  const std::vector<glm::vec3>& posed = renderer().posed().position;
  struct Point {
    float x, dy;
  };
  std::vector<Point> line;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::vec3 p = m.position[v];
    if (m.part[v] == Part::skin && p.z > 0.3f && on_line(v)) line.push_back({p.x, posed[v].y - p.y});
  }
  std::sort(line.begin(), line.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  double steepest = 0;
  for (std::size_t i = 0; i < line.size(); ++i)
    for (std::size_t j = i + 1; j < line.size() && line[j].x - line[i].x < 0.05f; ++j) {
      if (line[j].x - line[i].x < 0.01f) continue;
      steepest = std::max(steepest, std::fabs(static_cast<double>(line[j].dy - line[i].dy)) /
                                        static_cast<double>(line[j].x - line[i].x));
    }
  EXPECT_GT(line.size(), 20u) << what << " vertices found";
  return steepest;
}

// The hairline: the forehead's vertices at the hair's edge (the albedo
// halfway between skin, red 0.87, and hair, 0.22).
double hairline_steepest_step() {
  const FaceMesh& m = renderer().mesh();
  return steepest_step(
      [&](std::size_t v) {
        const glm::vec3 p = m.position[v];
        const float hair = (0.87f - m.albedo[v].x) / (0.87f - 0.22f);
        return p.y >= 0.55f && std::fabs(p.x) <= 0.6f && hair > 0.1f && hair < 0.9f;
      },
      "hairline");
}

// The forehead's lowest line (the crease at y ≈ 0.45), between the temples.
double forehead_line_steepest_step() {
  const FaceMesh& m = renderer().mesh();
  return steepest_step(
      [&](std::size_t v) {
        const glm::vec3 p = m.position[v];
        return p.y >= 0.44f && p.y <= 0.47f && std::fabs(p.x) <= 0.4f;
      },
      "forehead line");
}

// The sharpest line of shade across the cheek: the largest vertical second
// difference of pixel brightness (r + g + b, 2 px apart) in the cheeks' box
// below the eyes, both sides. A soft bulge's shadow changes over many
// pixels; a fold in the skin is a line a few pixels wide.
int cheek_sharpest_line(const Image& img) {
  int sharpest = 0;
  for (const float side : {1.0f, -1.0f}) {
    const ScreenPoint a = renderer().rasterizer().project(glm::vec3(side * 0.34f, -0.04f, 0.8f));
    const ScreenPoint b = renderer().rasterizer().project(glm::vec3(side * 0.54f, -0.26f, 0.8f));
    const int x0 = static_cast<int>(std::min(a.x, b.x)), x1 = static_cast<int>(std::max(a.x, b.x));
    const int y0 = static_cast<int>(std::min(a.y, b.y)), y1 = static_cast<int>(std::max(a.y, b.y));
    const auto luma = [&](int x, int y) {
      const Rgb p = img.at(x, y);
      return p.r + p.g + p.b;
    };
    for (int x = x0; x <= x1; ++x)
      for (int y = y0 + 2; y <= y1 - 2; ++y)
        sharpest = std::max(sharpest, std::abs(luma(x, y - 2) - 2 * luma(x, y) + luma(x, y + 2)));
  }
  return sharpest;
}

// The soft shadow in the cheek: in the cheeks' box below the eyes, each
// row's mean brightness (r + g + b over the box's columns, both sides);
// the deepest dip of a row below the mean of the rows 12 px above and
// below it. The underside of a bump standing out of the cheek is a dip;
// a cheek that is rounded evenly has none.
int cheek_shadow_dip(const Image& img) {
  int deepest = 0;
  for (const float side : {1.0f, -1.0f}) {
    const ScreenPoint a = renderer().rasterizer().project(glm::vec3(side * 0.34f, -0.04f, 0.8f));
    const ScreenPoint b = renderer().rasterizer().project(glm::vec3(side * 0.54f, -0.26f, 0.8f));
    const int x0 = static_cast<int>(std::min(a.x, b.x)), x1 = static_cast<int>(std::max(a.x, b.x));
    const int y0 = static_cast<int>(std::min(a.y, b.y)) - 12, y1 = static_cast<int>(std::max(a.y, b.y)) + 12;
    std::vector<int> row;
    for (int y = y0; y <= y1; ++y) {
      int sum = 0;
      for (int x = x0; x <= x1; ++x) {
        const Rgb p = img.at(x, y);
        sum += p.r + p.g + p.b;
      }
      row.push_back(sum / (x1 - x0 + 1));
    }
    for (std::size_t i = 12; i + 12 < row.size(); ++i)
      deepest = std::max(deepest, (row[i - 12] + row[i + 12]) / 2 - row[i]);
  }
  return deepest;
}

// The sharpest edge of shade in the skin below each eye (between the lower
// lid and the cheek, where the socket curves back into the face) at
// 1280×960, where a triangle of the skin grid spans ~4 px: the largest
// second difference of brightness (r + g + b, 2 px apart, across and
// down). A smooth socket's shading bends over many pixels; a faceted one
// steps at each triangle's edge.
int socket_sharpest_edge(const Params& p) {
  static FaceRenderer big(1280, 960);
  const Image& img = big.render(p);
  int sharpest = 0;
  for (const float side : {1.0f, -1.0f}) {
    const ScreenPoint a = big.rasterizer().project(glm::vec3(side * 0.19f, 0.02f, 0.8f));
    const ScreenPoint b = big.rasterizer().project(glm::vec3(side * 0.42f, -0.05f, 0.8f));
    const int x0 = static_cast<int>(std::min(a.x, b.x)), x1 = static_cast<int>(std::max(a.x, b.x));
    const int y0 = static_cast<int>(std::min(a.y, b.y)), y1 = static_cast<int>(std::max(a.y, b.y));
    const auto luma = [&](int x, int y) {
      const Rgb q = img.at(x, y);
      return q.r + q.g + q.b;
    };
    for (int x = x0 + 2; x <= x1 - 2; ++x)
      for (int y = y0 + 2; y <= y1 - 2; ++y) {
        const int c = 2 * luma(x, y);
        sharpest = std::max({sharpest, std::abs(luma(x, y - 2) - c + luma(x, y + 2)),
                             std::abs(luma(x - 2, y) - c + luma(x + 2, y))});
      }
  }
  return sharpest;
}

// The least ratio of posed to rest (3-D) area over the skin's triangles
// under the chin (rest centroid below the jaw line, facing down): a full
// opening swings the chin down and back towards the throat, squeezing the
// skin between them: into a pouch (→ 0) where the jaw's weight falls too
// fast.
double least_under_chin_area_ratio() {
  const FaceMesh& m = renderer().mesh();
  const std::vector<glm::vec3>& posed = renderer().posed().position;
  double least = 1e9;
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const std::uint32_t a = m.indices[i], b = m.indices[i + 1], c = m.indices[i + 2];
    if (m.part[a] != Part::skin) continue;
    const glm::vec3 centroid = (m.position[a] + m.position[b] + m.position[c]) / 3.0f;
    const glm::vec3 n = glm::cross(m.position[b] - m.position[a], m.position[c] - m.position[a]);
    const float rest = glm::length(n);
    if (rest <= 0 || centroid.y > -0.9f || centroid.y < -1.4f || centroid.z < 0.1f || std::fabs(centroid.x) > 0.35f ||
        n.y > -0.5f * rest)
      continue;
    const float posed_area = glm::length(glm::cross(posed[b] - posed[a], posed[c] - posed[a]));
    least = std::min(least, static_cast<double>(posed_area / rest));
  }
  return least;
}

// How unevenly a crease darkens along its length: the crease from
// `from` to `to` (rest x, y; the +x side) as rendered, followed
// down its middle half row by row on the screen (its centre: a line fitted
// to the posed, projected vertices it darkens most). In each row, how much
// darker its darkest pixel within 8 px of the centre is than the pixels
// 8 px either side; the result is the largest jump of that darkness from
// the rows 2 px above and below (luma r + g + b). A line drawn through the
// skin grid's vertices one by one is a row of dots: a jump at each row.
int crease_jaggedness(const Image& img, glm::vec2 from, glm::vec2 to) {
  const FaceMesh& m = renderer().mesh();
  const DeformedFace& posed = renderer().posed();
  std::vector<ScreenPoint> line;
  const glm::vec2 axis = to - from;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::vec3 p = m.position[v];
    if (m.part[v] != Part::skin || p.z < 0.3f) continue;
    const float t = glm::dot(glm::vec2(p.x, p.y) - from, axis) / glm::dot(axis, axis);
    const glm::vec2 off = glm::vec2(p.x, p.y) - (from + axis * t);
    if (t > 0.25f && t < 0.65f && glm::length(off) < 0.015f) line.push_back(renderer().rasterizer().project(posed.position[v]));
  }
  EXPECT_GT(line.size(), 6u) << "crease vertices found";
  if (line.size() < 2) return 0;
  // x = a + b·y through the points (least squares).
  double sy = 0, sx = 0, syy = 0, sxy = 0;
  for (const ScreenPoint& q : line) {
    sy += q.y, sx += q.x, syy += double(q.y) * q.y, sxy += double(q.x) * q.y;
  }
  const double n = double(line.size()), b = (n * sxy - sx * sy) / (n * syy - sy * sy), a = (sx - b * sy) / n;
  float y0 = line[0].y, y1 = line[0].y;
  for (const ScreenPoint& q : line) y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  const auto luma = [&](int x, int y) {
    const Rgb p = img.at(x, y);
    return p.r + p.g + p.b;
  };
  std::vector<int> dark;
  for (int y = static_cast<int>(y0); y <= static_cast<int>(y1); ++y) {
    const int xc = static_cast<int>(a + b * y);
    int least = 1 << 20;
    for (int x = xc - 6; x <= xc + 6; ++x) least = std::min(least, luma(x, y));
    dark.push_back((luma(xc - 6, y) + luma(xc + 6, y)) / 2 - least);
  }
  int jag = 0;
  for (std::size_t i = 2; i + 2 < dark.size(); ++i) jag = std::max(jag, std::abs(2 * dark[i] - dark[i - 2] - dark[i + 2]));
  return jag;
}

struct Smoothness {
  double chin = 0, jaw = 0, hairline = 0, forehead = 0;
  int cheek = 0;
};

Smoothness measure(const char* name) {
  const Image& img = renderer().render(params_of(name));
  Smoothness s;
  s.chin = least_area_ratio({0.0f, -0.86f, 0.2f, -0.6f});
  s.jaw = least_area_ratio({0.2f, -1.0f, 0.5f, -0.8f});
  s.hairline = hairline_steepest_step();
  s.forehead = forehead_line_steepest_step();
  s.cheek = cheek_sharpest_line(img);
  return s;
}

// Measured: under the lower lip the least ratio was 0.25 in sadness (the
// mentalis drew the skin below the lip into a sharp fold at its
// attachment), now 0.45; at the jawline −1.19 (the triangularis pulled the
// skin round its attachment over itself: a dent), now 0.42. The jaw's
// opening (surprise) leaves 0.65.
TEST(SimSmoothness, NoFoldUnderTheLipNorDentAtTheJaw) {
  for (const auto& e : test::kExpressions) {
    const Smoothness s = measure(e.name);
    EXPECT_GT(s.chin, 0.35) << e.name << ": least posed/rest skin area under the lower lip";
    EXPECT_GT(s.jaw, 0.3) << e.name << ": least posed/rest skin area at the jawline";
  }
}

// Measured: 1.26 in surprise, 1.13 in fear, 1.0 in sadness when the
// frontalis, attached above the hairline, raised it in a peak over each of
// its four parts; 0.0 now that they are attached at the hairline.
TEST(SimSmoothness, TheHairlineStaysACurve) {
  for (const char* name : {"rest", "surprise", "fear", "sadness"})
    EXPECT_LT(measure(name).hairline, 0.3) << name << ": steepest step of the hairline's displacement";
}

// The forehead's lines follow the skin: where the frontalis's parts meet
// (medialis and lateralis) a narrow zone raised it in waves. Measured: 0.46
// in surprise, 0.52 in fear, 0.64 in sadness with the first attachments;
// 0.70, 0.63, 0.70 with the frontalis at the hairline and Ω 30° / 25°;
// 0.32, 0.33, 0.46 with Ω 38° / 35° (and k 0.12 / 0.075). Sadness raises
// the middle only, so its line rises from the sides by design.
TEST(SimSmoothness, TheForeheadLinesRiseWithoutWaves) {
  EXPECT_LT(measure("surprise").forehead, 0.45) << "steepest step of the forehead's lowest line";
  EXPECT_LT(measure("fear").forehead, 0.45);
  EXPECT_LT(measure("sadness").forehead, 0.6);
  EXPECT_EQ(measure("rest").forehead, 0.0);
}

// Measured: 131 in happiness when the zygomatic major's zone ended in a
// kink and it pulled the cheek into an attachment deep under the
// cheekbone (a dark band across the cheek), 52 now; 15 at rest.
TEST(SimSmoothness, TheRaisedCheekHasNoBand) {
  EXPECT_LT(measure("happiness").cheek, 75) << "sharpest line of shade across the cheek";
  EXPECT_LT(measure("rest").cheek, 30);
}

// Measured: 72 at rest and 122 in happiness when the cheekbone was a bump
// 0.05 high over 0.18 × 0.14 (its underside a grey smudge across the
// cheek, at rest as much as in a smile: it read as a dirty mark, not as a
// raised cheek); 16 and 24 with 0.03 over 0.24 × 0.22.
TEST(SimSmoothness, TheCheekHasNoShadowAtRest) {
  EXPECT_LT(cheek_shadow_dip(renderer().render(params_of("rest"))), 30) << "deepest dip of the cheek's rows";
  EXPECT_LT(cheek_shadow_dip(renderer().render(params_of("happiness"))), 40);
}

// Measured: 0.003 when the jaw's weight under the chin faded out over
// z 0.05–0.62 (the chin swung back onto a band of skin that stayed: a
// pouch below the chin, seen from the side), 0.16 once it faded from
// z −0.25, over the whole underside to the throat, 0.35 now that the jaw
// also slides 0.15 forward as it opens (the condyles' glide): the chin
// drops with less of the hinge's swing back towards the throat.
TEST(SimSmoothness, AFullJawStretchesTheUndersideOfTheChinWithoutAPouch) {
  Params p{};
  p[index(Param::masseter)] = 1.0f;
  renderer().render(p);
  const double least = least_under_chin_area_ratio();
  EXPECT_GT(least, 0.3) << "least posed/rest area of the skin under the chin";
}

// Measured: 46 in happiness and 36 in disgust when the nasolabial creases
// were 0.022–0.024 wide, about one column of the skin grid (0.023): the
// vertices each darkened alone, a row of dots; 16 and 19 at 0.04, two
// columns, the light taken a little less (0.22, 0.18) over the wider line.
TEST(SimSmoothness, TheNasolabialCreaseIsALine) {
  const Image& happy = renderer().render(params_of("happiness"));
  EXPECT_LT(crease_jaggedness(happy, {0.14f, -0.29f}, {0.30f, -0.62f}), 28) << "happiness";
  const Image& disgust = renderer().render(params_of("disgust"));
  EXPECT_LT(crease_jaggedness(disgust, {0.12f, -0.27f}, {0.26f, -0.50f}), 28) << "disgust";
}

// Measured: 110 at rest and 185 in happiness when the skin met the globe
// over the eye in a fold 0.006 wide (smooth_max's k: narrower than a
// triangle, so the fold was drawn as facets) and the line below the lower
// lid was 0.016 wide (under two rows of the grid: a row of dots); 85 and
// 145 with the fold 0.03 and the line 0.026. Softer, not gone: at 1280×960
// the socket still shows the grid's triangles faintly.
TEST(SimSmoothness, TheEyeSocketIsSmooth) {
  EXPECT_LT(socket_sharpest_edge(params_of("rest")), 95) << "rest: sharpest edge of shade below the eye";
  EXPECT_LT(socket_sharpest_edge(params_of("happiness")), 160) << "happiness";
}

}  // namespace
}  // namespace mien::sim
