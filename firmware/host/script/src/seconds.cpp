#include "mien/script/seconds.hpp"

#include <cstdlib>

namespace mien::script {

std::optional<Nanoseconds> parse_seconds(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  bool negative = false;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  // Digits as a decimal mantissa m and a power of ten: value = m · 10^exp10.
  // m keeps up to 18 significant digits; later ones only decide rounding.
  std::uint64_t mantissa = 0;
  int digits = 0, exp10 = 0;
  bool any_digit = false, dot = false;
  std::size_t i = 0;
  for (; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '.') {
      if (dot) return std::nullopt;
      dot = true;
      continue;
    }
    if (c < '0' || c > '9') break;
    any_digit = true;
    const auto d = static_cast<std::uint32_t>(c - '0');
    if (digits < 18) {
      if (mantissa != 0 || d != 0) ++digits;
      mantissa = mantissa * 10 + d;
      if (dot) --exp10;
    } else if (!dot) {
      ++exp10;  // a digit beyond 18 before the point still scales the value
    }
  }
  if (!any_digit) return std::nullopt;
  if (i < s.size()) {
    if (s[i] != 'e' && s[i] != 'E') return std::nullopt;
    ++i;
    bool eneg = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
    if (i == s.size()) return std::nullopt;
    int e = 0;
    for (; i < s.size(); ++i) {
      if (s[i] < '0' || s[i] > '9') return std::nullopt;
      if (e < 10000) e = e * 10 + (s[i] - '0');
    }
    exp10 += eneg ? -e : e;
  }
  // ns = m · 10^(exp10 + 9), rounded half away from zero (digits past the
  // 18th significant one only move a value already beyond a nanosecond's
  // precision, or one far out of range).
  int shift = exp10 + 9;
  if (mantissa == 0) return Nanoseconds{0};
  if (shift > 0) {
    for (; shift > 0; --shift) {
      if (mantissa > static_cast<std::uint64_t>(kMaxNanoseconds) / 10) return std::nullopt;
      mantissa *= 10;
    }
  } else if (shift < 0) {
    if (shift < -19) return Nanoseconds{0};
    std::uint64_t divisor = 1;
    for (int k = 0; k < -shift; ++k) divisor *= 10;  // <= 10^19 < 2^64
    mantissa = mantissa / divisor + (mantissa % divisor >= (divisor + 1) / 2 ? 1 : 0);
  }
  if (mantissa > static_cast<std::uint64_t>(kMaxNanoseconds)) return std::nullopt;
  const auto ns = static_cast<Nanoseconds>(mantissa);
  return negative ? -ns : ns;
}

std::int64_t ns_to_ticks(Nanoseconds ns, int hz) {
  const bool negative = ns < 0;
  const std::uint64_t a = static_cast<std::uint64_t>(negative ? -ns : ns);
  const auto h = static_cast<std::uint64_t>(hz);
  const std::uint64_t whole = a / kNsPerSecond * h;
  const std::uint64_t part = (a % kNsPerSecond * h + kNsPerSecond / 2) / kNsPerSecond;
  const auto t = static_cast<std::int64_t>(whole + part);
  return negative ? -t : t;
}

double ns_to_seconds(Nanoseconds ns) { return static_cast<double>(ns) / 1e9; }

}  // namespace mien::script
