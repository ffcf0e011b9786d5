// Rendering tests on statistics of the pixels (not stored images): where
// the features are comes from the mesh's landmarks projected by the
// rasterizer's camera; what a pixel shows comes from its colour signature
// (lips red, the mouth cavity dark red, irises blue, pupils black).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "mien/sim/face_renderer.hpp"
#include "mien/sim/muscles.hpp"
#include "mien/sim/png.hpp"
#include "poses.hpp"

namespace mien::sim {
namespace {

constexpr int kWidth = 320, kHeight = 240;

FaceRenderer& renderer() {
  static FaceRenderer r(kWidth, kHeight);
  return r;
}

struct Box {
  int x0, y0, x1, y1;  // inclusive-exclusive
};

// Screen box around a rectangle of the face's rest pose (head units).
Box face_box(double left, double top, double right, double bottom, double z) {
  const Rasterizer& r = renderer().rasterizer();
  const ScreenPoint a = r.project(glm::vec3(static_cast<float>(left), static_cast<float>(top), static_cast<float>(z)));
  const ScreenPoint b = r.project(glm::vec3(static_cast<float>(right), static_cast<float>(bottom), static_cast<float>(z)));
  return {static_cast<int>(std::floor(std::fmin(a.x, b.x))), static_cast<int>(std::floor(std::fmin(a.y, b.y))),
          static_cast<int>(std::ceil(std::fmax(a.x, b.x))), static_cast<int>(std::ceil(std::fmax(a.y, b.y)))};
}

Box mouth_box() {
  const FaceLandmarks& l = renderer().mesh().landmarks;
  const double c = l.mouth_corner_x + 0.1;
  return face_box(-c, l.mouth_y + 0.12, c, l.mouth_y - 0.32, l.mouth_front_z);
}

Box eye_box(int eye) {
  const FaceLandmarks& l = renderer().mesh().landmarks;
  const glm::vec3 c = l.eye_centre[eye];
  const double r = 1.5 * l.eye_radius;
  return face_box(c.x - r, c.y + r, c.x + r, c.y - r, c.z + l.eye_radius);
}

bool is_cavity(Rgb p) { return p.r + p.g + p.b < 170 && p.g * 10 < p.r * 3 && p.r > 10; }
bool is_lip(Rgb p) { return p.r > 70 && p.g * 10 >= p.r * 3 && p.g * 10 < p.r * 6 && p.b * 10 < p.r * 6; }
// The pupil is a dark neutral grey (its catchlight brightens it evenly).
bool is_pupil(Rgb p) { return p.r + p.g + p.b < 240 && std::abs(p.r - p.g) <= 6 && p.b >= p.r && p.b - p.r <= 8; }
bool is_iris_or_pupil(Rgb p) { return p.b > p.r + 12 || is_pupil(p); }

struct Stats {
  long count = 0;
  double mean_x = 0, mean_y = 0;
  int min_x = 1 << 30, max_x = -1;
};

template <typename Pred>
Stats stats(const Image& img, Box b, Pred pred) {
  Stats s;
  for (int y = std::max(0, b.y0); y < std::min(img.height, b.y1); ++y)
    for (int x = std::max(0, b.x0); x < std::min(img.width, b.x1); ++x)
      if (pred(img.at(x, y))) {
        ++s.count;
        s.mean_x += x;
        s.mean_y += y;
        s.min_x = std::min(s.min_x, x);
        s.max_x = std::max(s.max_x, x);
      }
  if (s.count > 0) {
    s.mean_x /= static_cast<double>(s.count);
    s.mean_y /= static_cast<double>(s.count);
  }
  return s;
}

// Mean height of the lip pixels in the outer 15 % of the mouth's width on both sides.
double corner_y(const Image& img) {
  const Box b = mouth_box();
  const Stats all = stats(img, b, is_lip);
  const int band = std::max(2, (all.max_x - all.min_x) * 15 / 100);
  double sum = 0;
  long n = 0;
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x)
      if ((x <= all.min_x + band || x >= all.max_x - band) && is_lip(img.at(x, y))) {
        sum += y;
        ++n;
      }
  return n > 0 ? sum / static_cast<double>(n) : 0;
}

Image render(const Params& p) { return renderer().render(p); }

TEST(SimMesh, HasEnoughTrianglesAndEveryPart) {
  const FaceMesh& m = renderer().mesh();
  EXPECT_GE(m.triangle_count(), 5000u);
  bool seen[kPartCount] = {};
  for (const Part p : m.part) seen[static_cast<std::size_t>(p)] = true;
  for (std::size_t p = 0; p < kPartCount; ++p) EXPECT_TRUE(seen[p]) << "part " << p;
}

TEST(SimMuscles, DefaultFileParsesAndCoversEveryParameter) {
  MuscleSet set;
  std::string error;
  ASSERT_TRUE(parse_muscles(default_muscle_text(), "muscles.txt", set, error)) << error;
  bool covered[kParamCount] = {};
  for (const auto& m : set.linear) covered[m.param] = true;
  for (const auto& m : set.sphincters) covered[m.param] = true;
  for (const auto& m : set.jaws) covered[m.param] = true;
  for (const auto& m : set.eyelids) covered[m.param] = true;
  for (const auto& m : set.gaze) covered[m.param] = true;
  for (const auto& m : set.head) covered[m.param] = true;
  for (std::size_t p = 0; p < kParamCount; ++p) EXPECT_TRUE(covered[p]) << kParamInfo[p].name;
}

TEST(SimMuscles, ErrorsNameTheLine) {
  MuscleSet set;
  std::string error;
  EXPECT_FALSE(parse_muscles("# ok\nlinear zygomatic_majr pair attach 0 0 0 insert 1 1 1 omega 30 rs 0.5 rf 1 k 0.1\n",
                             "m.txt", set, error));
  EXPECT_EQ(error.rfind("m.txt:2: error:", 0), 0u) << error;
  EXPECT_NE(error.find("zygomatic_majr_l"), std::string::npos) << error;
  EXPECT_FALSE(parse_muscles("jaw masseter pivot 0 0 angle 10\n", "m.txt", set, error));
  EXPECT_NE(error.find("m.txt:1: error:"), std::string::npos) << error;
  EXPECT_FALSE(parse_muscles("linear masseter attach 0 0 0 insert 0 1 0 omega 30 rs 0.9 rf 0.5 k 1\n", "m.txt", set, error));
  EXPECT_NE(error.find("rs < rf"), std::string::npos) << error;
  EXPECT_FALSE(parse_muscles("\n\ncrease corrugator_supercilii pair from 0 0 to 1 1 width 0.02 depth 1.5\n", "m.txt", set,
                             error));
  EXPECT_EQ(error.rfind("m.txt:3: error:", 0), 0u) << error;
  EXPECT_NE(error.find("depth < 1"), std::string::npos) << error;
}

TEST(SimRender, EveryParameterChangesTheFace) {
  const Image rest = render(Params{});
  for (std::size_t p = 0; p < kParamCount; ++p) {
    Params params{};
    params[p] = 1.0f;
    const Image moved = render(params);
    long changed = 0;
    for (std::size_t i = 0; i < rest.rgb.size(); ++i) changed += rest.rgb[i] != moved.rgb[i];
    EXPECT_GT(changed, 30) << kParamInfo[p].name;
  }
}

TEST(SimRender, RestMouthClosedEyesOpen) {
  const Image img = render(Params{});
  EXPECT_LT(stats(img, mouth_box(), is_cavity).count, 3) << "mouth interior visible at rest";
  EXPECT_GT(stats(img, mouth_box(), is_lip).count, 150) << "lips";
  for (int eye = 0; eye < 2; ++eye) {
    EXPECT_GT(stats(img, eye_box(eye), is_iris_or_pupil).count, 60) << "eye " << eye;
    EXPECT_GT(stats(img, eye_box(eye), is_pupil).count, 8) << "pupil " << eye;
  }
}

TEST(SimRender, RestIsLeftRightSymmetric) {
  FaceRenderer frontal(kWidth, kHeight, Lighting::frontal());
  const Image img = frontal.render(Params{});
  double diff = 0;
  long big = 0, face = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb a = img.at(x, y), b = img.at(img.width - 1 - x, y);
      const int d = std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
      diff += d;
      big += d > 60;
      face += a.r > a.b + 20;  // skin
    }
  EXPECT_GT(face, img.width * img.height / 8);
  EXPECT_LT(diff / (img.width * img.height), 1.5);
  EXPECT_LT(big, face / 200);
}

TEST(SimRender, MasseterOpensTheMouthOnADarkInterior) {
  const Image img = render(test::pose({{Param::masseter, 1.0f}}));
  EXPECT_GT(stats(img, mouth_box(), is_cavity).count, 150);
}

TEST(SimRender, ClosedEyelidsCoverTheIrises) {
  const Image open = render(Params{});
  const Image closed = render(
      test::pose({{Param::orbicularis_oculi_palpebralis_l, 1.0f}, {Param::orbicularis_oculi_palpebralis_r, 1.0f}}));
  for (int eye = 0; eye < 2; ++eye) {
    const long before = stats(open, eye_box(eye), is_iris_or_pupil).count;
    const long after = stats(closed, eye_box(eye), is_iris_or_pupil).count;
    EXPECT_LT(after, before / 30 + 1) << "eye " << eye << ": " << after << " of " << before;
  }
  // One side only closes one eye.
  const Image wink = render(test::pose({{Param::orbicularis_oculi_palpebralis_l, 1.0f}}));
  EXPECT_GT(stats(wink, eye_box(1), is_iris_or_pupil).count, stats(open, eye_box(1), is_iris_or_pupil).count * 9 / 10);
  EXPECT_LT(stats(wink, eye_box(0), is_iris_or_pupil).count, stats(open, eye_box(0), is_iris_or_pupil).count / 30 + 1);
}

TEST(SimRender, ZygomaticMajorsRaiseTheMouthCorners) {
  const double rest = corner_y(render(Params{}));
  const double smile = corner_y(render(test::pose({{Param::zygomatic_major_l, 1.0f}, {Param::zygomatic_major_r, 1.0f}})));
  EXPECT_LT(smile, rest - 1.5) << "screen y of the corners (down is +): rest " << rest << ", smile " << smile;
}

TEST(SimRender, FunnelerNarrowsTheMouth) {
  const Stats rest = stats(render(Params{}), mouth_box(), is_lip);
  const Stats funnel = stats(render(test::pose({{Param::orbicularis_oris_funneler, 1.0f}})), mouth_box(), is_lip);
  const int w0 = rest.max_x - rest.min_x, w1 = funnel.max_x - funnel.min_x;
  EXPECT_LT(w1, w0 * 9 / 10) << "lip width rest " << w0 << " px, funnel " << w1 << " px";
}

TEST(SimRender, GazeMovesThePupils) {
  const Image rest = render(Params{});
  const Image right = render(test::pose({{Param::eye_yaw, 1.0f}}));
  const Image up = render(test::pose({{Param::eye_pitch, 1.0f}}));
  for (int eye = 0; eye < 2; ++eye) {
    const Stats a = stats(rest, eye_box(eye), is_pupil);
    const Stats b = stats(right, eye_box(eye), is_pupil);
    const Stats c = stats(up, eye_box(eye), is_pupil);
    ASSERT_GT(a.count, 0);
    EXPECT_GT(b.mean_x, a.mean_x + 2.0) << "eye_yaw > 0 looks towards the face's left (screen right)";
    EXPECT_LT(c.mean_y, a.mean_y - 1.0) << "eye_pitch > 0 looks up";
  }
}

TEST(SimRender, HeadYawTurnsTheFace) {
  const Box wide{0, 0, kWidth, kHeight};
  const Stats rest = stats(render(Params{}), wide, is_lip);
  const Stats turned = stats(render(test::pose({{Param::head_yaw, 1.0f}})), wide, is_lip);
  const Stats other = stats(render(test::pose({{Param::head_yaw, -1.0f}})), wide, is_lip);
  EXPECT_GT(turned.mean_x, rest.mean_x + 10) << "head_yaw > 0 turns towards the face's left (screen right)";
  EXPECT_LT(other.mean_x, rest.mean_x - 10);
  EXPECT_NEAR(turned.mean_x - rest.mean_x, rest.mean_x - other.mean_x, 2.0) << "symmetric turn";
}

TEST(SimRender, ByteIdenticalTwice) {
  std::size_t count = 0;
  const test::NamedPose* all = test::poses(count);
  FaceRenderer a(160, 120), b(160, 120);
  for (std::size_t i = 0; i < count; ++i) {
    std::string pa, pb, error;
    ASSERT_TRUE(encode_png(a.render(all[i].params), pa, error)) << error;
    ASSERT_TRUE(encode_png(b.render(all[i].params), pb, error)) << error;
    EXPECT_EQ(pa, pb) << all[i].name;
  }
}

}  // namespace
}  // namespace mien::sim
