// Internal: minimal UTF-8 decoding.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace mien::speech::detail {

inline constexpr char32_t kBadCodePoint = 0xFFFD;

// Decodes the code point at s[i] and advances i. Malformed or truncated
// sequences yield kBadCodePoint and advance by one byte.
char32_t next_code_point(std::string_view s, std::size_t& i) noexcept;

// Number of code points in s[0, byte_offset).
std::size_t code_point_offset(std::string_view s, std::size_t byte_offset) noexcept;

// Drops an incomplete multi-byte sequence at the end of s (espeak-ng cuts
// phoneme names at 8 bytes, possibly inside a character).
std::string_view trim_incomplete_utf8(std::string_view s) noexcept;

void append_utf8(std::string& out, char32_t cp);

}  // namespace mien::speech::detail
