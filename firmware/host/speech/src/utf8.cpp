#include "utf8.hpp"

#include <cstdint>

namespace mien::speech::detail {

namespace {
unsigned byte_at(std::string_view s, std::size_t i) noexcept {
  return static_cast<unsigned>(static_cast<unsigned char>(s[i]));
}
}  // namespace

char32_t next_code_point(std::string_view s, std::size_t& i) noexcept {
  const unsigned b0 = byte_at(s, i);
  std::size_t len = 0;
  char32_t cp = 0;
  if (b0 < 0x80u) {
    ++i;
    return static_cast<char32_t>(b0);
  } else if ((b0 & 0xE0u) == 0xC0u) {
    len = 2;
    cp = static_cast<char32_t>(b0 & 0x1Fu);
  } else if ((b0 & 0xF0u) == 0xE0u) {
    len = 3;
    cp = static_cast<char32_t>(b0 & 0x0Fu);
  } else if ((b0 & 0xF8u) == 0xF0u) {
    len = 4;
    cp = static_cast<char32_t>(b0 & 0x07u);
  } else {
    ++i;
    return kBadCodePoint;
  }
  if (i + len > s.size()) {
    ++i;
    return kBadCodePoint;
  }
  for (std::size_t k = 1; k < len; ++k) {
    const unsigned b = byte_at(s, i + k);
    if ((b & 0xC0u) != 0x80u) {
      ++i;
      return kBadCodePoint;
    }
    cp = static_cast<char32_t>((cp << 6) | (b & 0x3Fu));
  }
  i += len;
  return cp;
}

std::size_t code_point_offset(std::string_view s, std::size_t byte_offset) noexcept {
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < byte_offset && i < s.size()) {
    next_code_point(s, i);
    ++n;
  }
  return n;
}

std::string_view trim_incomplete_utf8(std::string_view s) noexcept {
  // Find the start of the last character and check it is complete.
  std::size_t start = s.size();
  std::size_t back = 0;
  while (start > 0 && back < 4) {
    --start;
    ++back;
    if ((byte_at(s, start) & 0xC0u) != 0x80u) break;
  }
  if (start >= s.size()) return s;
  const unsigned b0 = byte_at(s, start);
  std::size_t need = 1;
  if ((b0 & 0xE0u) == 0xC0u) need = 2;
  else if ((b0 & 0xF0u) == 0xE0u) need = 3;
  else if ((b0 & 0xF8u) == 0xF0u) need = 4;
  if (s.size() - start < need) return s.substr(0, start);
  return s;
}

void append_utf8(std::string& out, char32_t cp) {
  const auto c = static_cast<std::uint32_t>(cp);
  if (c < 0x80u) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800u) {
    out.push_back(static_cast<char>(0xC0u | (c >> 6)));
    out.push_back(static_cast<char>(0x80u | (c & 0x3Fu)));
  } else if (c < 0x10000u) {
    out.push_back(static_cast<char>(0xE0u | (c >> 12)));
    out.push_back(static_cast<char>(0x80u | ((c >> 6) & 0x3Fu)));
    out.push_back(static_cast<char>(0x80u | (c & 0x3Fu)));
  } else {
    out.push_back(static_cast<char>(0xF0u | (c >> 18)));
    out.push_back(static_cast<char>(0x80u | ((c >> 12) & 0x3Fu)));
    out.push_back(static_cast<char>(0x80u | ((c >> 6) & 0x3Fu)));
    out.push_back(static_cast<char>(0x80u | (c & 0x3Fu)));
  }
}

}  // namespace mien::speech::detail
