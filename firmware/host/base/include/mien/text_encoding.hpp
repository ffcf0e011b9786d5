// Recognising a text file saved in the wrong encoding, for the hosted
// readers whose files must be UTF-8 (markup scripts, board files): one copy.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string_view>

namespace mien {

// UTF-16: a byte-order mark, or ASCII with a NUL beside every character in
// the first 64 bytes (UTF-16 BE or LE without a mark).
inline bool looks_like_utf16(std::string_view s) {
  if (s.substr(0, 2) == "\xFF\xFE" || s.substr(0, 2) == "\xFE\xFF") return true;
  const std::size_t n = std::min<std::size_t>(s.size() & ~std::size_t{1}, 64);
  if (n < 4) return false;
  std::size_t even_nul = 0, odd_nul = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (s[i] == '\0') ++(i % 2 == 0 ? even_nul : odd_nul);
  return even_nul == n / 2 || odd_nul == n / 2;
}

}  // namespace mien
