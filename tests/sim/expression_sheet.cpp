// Renders the seven states of expressions.hpp (rest and the six emotion
// displays at their apex) and writes NAME.png for each and sheet.png, the
// seven side by side with their names, and eyes.png, their eye regions, into DIR:
//   build/host/bin/mien_sim_expressions DIR [WIDTH]   (default 640; height 3/4 of it)
// Each image is cropped to the head (the middle 5/8 of the width).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "expressions.hpp"
#include "mien/sim/contact_sheet.hpp"
#include "mien/sim/face_renderer.hpp"
#include "mien/sim/png.hpp"

namespace {

mien::sim::Image crop_to_head(const mien::sim::Image& image) {
  const int w = image.width * 5 / 8, x0 = (image.width - w) / 2;
  mien::sim::Image out(w, image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < w; ++x) out.set(x, y, image.at(x0 + x, y));
  return out;
}

// The band of both eyes and brows (for a close look at the lids).
mien::sim::Image crop_to_eyes(const mien::sim::Image& image) {
  const int w = image.width * 3 / 8, h = image.height / 5;
  const int x0 = (image.width - w) / 2, y0 = image.height * 30 / 100;
  mien::sim::Image out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.set(x, y, image.at(x0 + x, y0 + y));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: mien_sim_expressions DIR [WIDTH]\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int width = argc > 2 ? std::atoi(argv[2]) : 640;
  mien::sim::FaceRenderer renderer(width, width * 3 / 4);
  std::vector<mien::sim::LabelledFrame> sheet, eyes;
  std::string error;
  for (const auto& e : mien::sim::test::kExpressions) {
    mien::sim::Params params{};
    if (!mien::sim::test::expression_params(e, params, error)) {
      std::fprintf(stderr, "%s: %s\n", e.name, error.c_str());
      return 1;
    }
    const mien::sim::Image& image = renderer.render(params);
    if (!mien::sim::write_png(dir + "/" + e.name + ".png", image, error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    sheet.push_back({e.name, crop_to_head(image)});
    eyes.push_back({e.name, crop_to_eyes(image)});
  }
  if (!mien::sim::write_png(dir + "/sheet.png", mien::sim::labelled_sheet(sheet, 7), error) ||
      !mien::sim::write_png(dir + "/eyes.png", mien::sim::labelled_sheet(eyes, 4), error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  return 0;
}
