// The labelled sheet (stills with their names, for an expression sheet) and
// the contact sheet built on it.
#include <gtest/gtest.h>

#include "mien/sim/bitmap_font.hpp"
#include "mien/sim/contact_sheet.hpp"

namespace mien::sim {
namespace {

long dark_pixels(const Image& img, int x0, int y0, int x1, int y1) {
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += img.at(x, y).r < 100;
  return n;
}

TEST(SimLabelledSheet, LaysOutStillsInRowsWithTheirLabelsUnder) {
  const std::vector<LabelledFrame> frames = {
      {"rest", Image(40, 30, {200, 0, 0})}, {"fear", Image(40, 30, {0, 200, 0})}, {"anger", Image(40, 30, {0, 0, 200})}};
  const Image sheet = labelled_sheet(frames, 2);
  // Two columns of 40 px with 8 px margins; two rows of 30 px + label.
  const int cell_h = 30 + 4 + kGlyphHeight * 2 + 8;
  EXPECT_EQ(sheet.width, 8 + 2 * (40 + 8));
  EXPECT_EQ(sheet.height, 8 + 2 * cell_h);
  EXPECT_EQ(sheet.at(8, 8).r, 200);                     // first still, top left
  EXPECT_EQ(sheet.at(8 + 48, 8).g, 200);                // second, right of it
  EXPECT_EQ(sheet.at(8, 8 + cell_h).b, 200);            // third, next row
  EXPECT_EQ(sheet.at(4, 4).r, 255);                     // white margin
  // Each label is drawn in the band under its still, centred.
  const int label_y = 8 + 30 + 4;
  EXPECT_GT(dark_pixels(sheet, 8, label_y, 48, label_y + 14), 10);
  EXPECT_GT(dark_pixels(sheet, 56, label_y, 96, label_y + 14), 10);
  EXPECT_EQ(dark_pixels(sheet, 8, label_y, 8 + (40 - text_width("rest", 2)) / 2, label_y + 14), 0);
  // The third still's label, on the second row.
  EXPECT_GT(dark_pixels(sheet, 8, label_y + cell_h, 48, label_y + cell_h + 14), 0);
}

TEST(SimLabelledSheet, CropsOrPadsToTheFirstStillsSizeAndHandlesNone) {
  const Image sheet = labelled_sheet({{"a", Image(20, 10, {0, 0, 0})}, {"b", Image(40, 40, {0, 0, 0})}}, 2);
  EXPECT_EQ(sheet.height, 8 + 10 + 4 + kGlyphHeight * 2 + 8);
  EXPECT_EQ(sheet.at(8 + 28 + 19, 8 + 9).r, 0);  // the second cropped to 20×10
  EXPECT_EQ(sheet.at(8 + 28 + 20, 8).r, 255);    // and not past its cell
  const Image none = labelled_sheet({}, 3);
  EXPECT_EQ(none.width, 1);
  EXPECT_EQ(none.height, 1);
}

TEST(SimContactSheet, LabelsEachFrameWithItsTime) {
  const Image a = contact_sheet({{Image(40, 30, {90, 90, 90}), 0.0}, {Image(40, 30, {90, 90, 90}), 1.25}}, 6);
  const Image b = labelled_sheet({{"0.00 s", Image(40, 30, {90, 90, 90})}, {"1.25 s", Image(40, 30, {90, 90, 90})}}, 6);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(format_seconds(1.25), "1.25 s");
}

}  // namespace
}  // namespace mien::sim
