#include "mien/sim/png.hpp"

#include <png.h>

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include "mien/hal/whole_file.hpp"

namespace mien::sim {
namespace {

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void no_flush(png_structp) {}

}  // namespace

bool encode_png(const Image& image, std::string& bytes, std::string& error) {
  bytes.clear();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) {
    error = "libpng: out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    error = "libpng: out of memory";
    return false;
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  // libpng reports errors by longjmp: nothing with a destructor may be
  // created between here and the end of the encoding.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    error = "libpng failed to encode the image";
    return false;
  }
  png_set_write_fn(png, &bytes, append_bytes, no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // zlib level 1 (deflate_fast): at level 6, zlib took 82 % of a render's
  // CPU; level 1 takes a third of the time for files a third larger.
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.rgb.data() + image.offset(0, y));
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool write_png(const std::string& path, const Image& image, std::string& error) {
  std::string bytes;
  if (!encode_png(image, bytes, error)) return false;
  return hal::write_file_whole(path, bytes, error);
}

}  // namespace mien::sim
