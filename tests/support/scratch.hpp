// A path in the temporary directory for one test's scratch file.
//
// ctest runs each test case in a process of its own, two or more at a time,
// so a fixed name there is shared by whichever cases happen to run together:
// one case would read the script another just wrote. The process id keeps
// them apart (the cases within one process run one after another).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace mien::test {

inline std::string scratch_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mien-" + std::to_string(::getpid()) + "-" + name)).string();
}

}  // namespace mien::test
