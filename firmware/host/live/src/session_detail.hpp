// What session.cpp, session_compose.cpp and session_commit.cpp share (the
// session's own helpers; not part of the live library's interface).
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

#include "mien/engine/limits.hpp"
#include "mien/live/protocol.hpp"

namespace mien::live::detail {

inline std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", v);
  return buffer;
}

inline double seconds(Tick t, std::uint16_t hz) { return static_cast<double>(t) / hz; }

inline std::string id_key(const Json& id) { return id.dump(); }

inline constexpr std::size_t kKeptIds = 1024;  // ids after= can name

inline constexpr int kScripted = -1;  // SourcedMovement::at.line of a request's own movements (compose)


}  // namespace mien::live::detail
