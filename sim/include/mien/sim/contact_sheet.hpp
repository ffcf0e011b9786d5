// A contact sheet like the paper's Figure 7: frames in a grid, each
// labelled with its time; or stills labelled with any text (an expression
// sheet: "rest", "happiness", ...).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "mien/sim/image.hpp"

namespace mien::sim {

struct ContactFrame {
  Image thumbnail;
  double time_s = 0;
};

// Which of frame_count frames go on a sheet of at most max_frames: evenly
// spaced, the first and the last included.
std::vector<std::size_t> contact_indices(std::size_t frame_count, std::size_t max_frames);

// "1.20 s"
std::string format_seconds(double seconds);

// The sheet: columns per row, white background, labels under each frame.
Image contact_sheet(const std::vector<ContactFrame>& frames, int columns);

struct LabelledFrame {
  std::string label;  // the bitmap font's characters (bitmap_font.hpp)
  Image image;
};

// Stills in a grid, columns per row, each with its label centred under it.
// Every image takes the size of the first (larger ones are cropped, smaller
// ones padded with white); no frames give a 1×1 white image.
Image labelled_sheet(const std::vector<LabelledFrame>& frames, int columns);

}  // namespace mien::sim
