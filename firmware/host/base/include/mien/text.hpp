// Small ASCII text helpers, one copy for every hosted reader (markup,
// TextGrid, ARPAbet labels, espeak-ng voices, emotion names). Locale-free on
// purpose: names in scripts and files are ASCII, and a user's locale must not
// change what a script means. Hosted.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mien {

constexpr bool is_ascii_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
constexpr char ascii_lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }
constexpr char ascii_upper(char c) { return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c; }

// s without leading and trailing ASCII white space (a view into s).
constexpr std::string_view trim(std::string_view s) {
  while (!s.empty() && is_ascii_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_ascii_space(s.back())) s.remove_suffix(1);
  return s;
}

// s with A-Z as a-z (other bytes, UTF-8 included, unchanged).
inline std::string ascii_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = ascii_lower(c);
  return out;
}

// s with a-z as A-Z (other bytes unchanged).
inline std::string ascii_upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = ascii_upper(c);
  return out;
}

// value in lower-case hexadecimal, at least digits of them (zero-padded, as
// printf's %0*x), after "0x" unless bare: register values and addresses in
// messages ("0x01ff"), USB ids bare as udev and lsusb write them ("16c0").
inline std::string hex_text(std::uint32_t value, std::size_t digits, bool bare = false) {
  std::string d;
  do {
    d.insert(d.begin(), "0123456789abcdef"[value & 0xFu]);
    value >>= 4;
  } while (value != 0);
  if (d.size() < digits) d.insert(0, digits - d.size(), '0');
  return bare ? d : "0x" + d;
}

}  // namespace mien
