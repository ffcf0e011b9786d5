#include "mien/sim/contact_sheet.hpp"

#include <cstdio>

#include "mien/sim/bitmap_font.hpp"

namespace mien::sim {

std::vector<std::size_t> contact_indices(std::size_t frame_count, std::size_t max_frames) {
  std::vector<std::size_t> out;
  if (frame_count == 0 || max_frames == 0) return out;
  if (frame_count <= max_frames) {
    for (std::size_t i = 0; i < frame_count; ++i) out.push_back(i);
    return out;
  }
  if (max_frames == 1) return {0};
  for (std::size_t k = 0; k < max_frames; ++k) out.push_back(k * (frame_count - 1) / (max_frames - 1));
  return out;
}

std::string format_seconds(double seconds) {
  // Hundredths from an integer so every machine prints the same label.
  const long hundredths = static_cast<long>(seconds * 100.0 + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%ld.%02ld s", hundredths / 100, hundredths % 100);
  return text;
}

Image labelled_sheet(const std::vector<LabelledFrame>& frames, int columns) {
  if (frames.empty() || columns <= 0) return Image(1, 1, {255, 255, 255});
  constexpr int kMargin = 8, kLabelScale = 2, kLabelGap = 4;
  const int tw = frames.front().image.width, th = frames.front().image.height;
  const int count = static_cast<int>(frames.size());
  const int cols = count < columns ? count : columns;
  const int rows = (count + cols - 1) / cols;
  const int cell_h = th + kLabelGap + kGlyphHeight * kLabelScale + kMargin;
  Image sheet(kMargin + cols * (tw + kMargin), kMargin + rows * cell_h, {255, 255, 255});
  for (int i = 0; i < count; ++i) {
    const int x = kMargin + (i % cols) * (tw + kMargin);
    const int y = kMargin + (i / cols) * cell_h;
    const LabelledFrame& f = frames[static_cast<std::size_t>(i)];
    for (int py = 0; py < th && py < f.image.height; ++py)
      for (int px = 0; px < tw && px < f.image.width; ++px) sheet.set(x + px, y + py, f.image.at(px, py));
    draw_text(sheet, x + (tw - text_width(f.label, kLabelScale)) / 2, y + th + kLabelGap, f.label, {20, 20, 20}, kLabelScale);
  }
  return sheet;
}

Image contact_sheet(const std::vector<ContactFrame>& frames, int columns) {
  std::vector<LabelledFrame> labelled;
  labelled.reserve(frames.size());
  for (const ContactFrame& f : frames) labelled.push_back({format_seconds(f.time_s), f.thumbnail});
  return labelled_sheet(labelled, columns);
}

}  // namespace mien::sim
