#include "mien/hal/gpiod_lines.hpp"

#include <gpiod.h>

#include <cerrno>
#include <cstring>

namespace mien::hal {
namespace {

GpioError from_errno(int e) {
  switch (e) {
    case EACCES:
    case EPERM: return GpioError::permission_denied;
    case EBUSY: return GpioError::busy;
    case ENOENT:
    case ENODEV: return GpioError::chip_not_found;
    default: return GpioError::io;
  }
}

}  // namespace

GpioError GpiodLines::request_outputs(const char* chip, const char* const* names, std::size_t count,
                                      const char* consumer, std::size_t& failed_index) {
  release();
  failed_index = 0;
  if (chip != nullptr && chip[0] != '\0') {
    gpiod_chip* c = gpiod_chip_open_by_name(chip);
    if (c == nullptr) return errno == EACCES ? GpioError::permission_denied : GpioError::chip_not_found;
    chips_.push_back(c);
  } else {
    gpiod_chip_iter* it = gpiod_chip_iter_new();
    if (it == nullptr) return GpioError::chip_not_found;
    gpiod_chip* c = nullptr;
    gpiod_foreach_chip_noclose(it, c) { chips_.push_back(c); }
    gpiod_chip_iter_free_noclose(it);
    if (chips_.empty()) return GpioError::chip_not_found;
  }
  for (std::size_t i = 0; i < count; ++i) {
    gpiod_line* line = nullptr;
    const char* alias = gpio_line_alias(names[i]);
    for (const char* name : {names[i], alias}) {
      for (gpiod_chip* c : chips_) {
        if (name != nullptr && line == nullptr) line = gpiod_chip_find_line(c, name);
      }
    }
    if (line == nullptr) {
      failed_index = i;
      release();
      return GpioError::line_not_found;
    }
    if (gpiod_line_request_output(line, consumer, 0) != 0) {
      const GpioError e = from_errno(errno);
      failed_index = i;
      release();
      return e;
    }
    lines_.push_back(line);
  }
  return GpioError::none;
}

bool GpiodLines::set(std::size_t line, bool high) {
  if (line >= lines_.size()) return false;
  ++writes_;
  return gpiod_line_set_value(lines_[line], high ? 1 : 0) == 0;
}

void GpiodLines::release() {
  for (gpiod_line* l : lines_) gpiod_line_release(l);
  lines_.clear();
  for (gpiod_chip* c : chips_) gpiod_chip_close(c);
  chips_.clear();
}

std::vector<GpioChipListing> list_gpio_chips() {
  std::vector<GpioChipListing> out;
  gpiod_chip_iter* it = gpiod_chip_iter_new();
  if (it == nullptr) return out;
  gpiod_chip* c = nullptr;
  gpiod_foreach_chip(it, c) {
    GpioChipListing listing;
    listing.name = gpiod_chip_name(c);
    listing.label = gpiod_chip_label(c);
    const unsigned n = gpiod_chip_num_lines(c);
    for (unsigned off = 0; off < n; ++off) {
      gpiod_line* l = gpiod_chip_get_line(c, off);
      const char* name = l != nullptr ? gpiod_line_name(l) : nullptr;
      listing.line_names.emplace_back(name != nullptr ? name : "");
    }
    out.push_back(std::move(listing));
  }
  gpiod_chip_iter_free(it);
  return out;
}

}  // namespace mien::hal
