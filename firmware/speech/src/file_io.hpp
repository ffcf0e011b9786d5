// Internal: whole-file reading with an error message.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace mien::speech::detail {

// Reads the file at `path` into `out`. On failure returns false and sets `why`.
inline bool read_whole_file(const std::string& path, std::string& out, std::string& why) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    why = "is a directory";
    return false;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    why = std::string("cannot open: ") + std::strerror(errno);
    return false;
  }
  out.clear();
  char buf[65536];
  while (true) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    out.append(buf, n);
    if (n < sizeof buf) break;
  }
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) {
    why = "read error";
    return false;
  }
  return true;
}

}  // namespace mien::speech::detail
