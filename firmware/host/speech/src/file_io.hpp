// Internal: the speech readers' whole-file read (mien/hal/whole_file.hpp),
// with why = "cannot open: REASON" or "cannot read: REASON" for their
// "PATH: why" messages.
#pragma once

#include <string>

#include "mien/hal/whole_file.hpp"

namespace mien::speech::detail {

inline bool read_whole_file(const std::string& path, std::string& out, std::string& why) {
  const hal::FileRead r = hal::read_file_whole(path, out, why);
  if (r == hal::FileRead::ok) return true;
  why = (r == hal::FileRead::cannot_open ? "cannot open: " : "cannot read: ") + why;
  return false;
}

}  // namespace mien::speech::detail
