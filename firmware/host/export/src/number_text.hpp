// Shortest decimal text of a float that reads back as the same float
// (std::to_chars), for CSV and JSON: no locale, no precision loss.
#pragma once
#include <charconv>
#include <cmath>
#include <string>

namespace mien::exporter::detail {

inline void append_number(std::string& out, float v) {
  if (v == 0.0f) v = 0.0f;  // no "-0"
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// Rounded to 1e-6 (a weight's useful precision), so text never carries
// denormal noise such as 5.6e-31.
inline void append_weight(std::string& out, float v) {
  double r = std::round(static_cast<double>(v) * 1e6) / 1e6;
  if (r == 0.0) r = 0.0;
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, r);
  out.append(buf, res.ptr);
}

inline void append_number(std::string& out, double v) {
  if (v == 0.0) v = 0.0;
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace mien::exporter::detail
