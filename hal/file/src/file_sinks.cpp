#include "mien/hal/file_sinks.hpp"

#include <cstdint>

namespace mien::hal {
namespace {

// Appends n / d rounded to 6 decimals, n signed, d > 0, exact integer math.
void append_fixed6(std::string& s, std::int64_t n, std::int64_t d) {
  const bool negative = n < 0;
  const std::uint64_t an = static_cast<std::uint64_t>(negative ? -n : n);
  const auto ad = static_cast<std::uint64_t>(d);
  const std::uint64_t micro = (an * 1000000u + ad / 2) / ad;  // round half up in magnitude
  if (negative && micro != 0) s += '-';
  s += std::to_string(micro / 1000000u);
  s += '.';
  const std::string frac = std::to_string(micro % 1000000u);
  s.append(6 - frac.size(), '0');
  s += frac;
}

}  // namespace

bool CsvFrameSink::write_header() {
  std::string h = "tick,time";
  for (const auto& info : kParamInfo) {
    h += ',';
    h += info.name;
  }
  h += '\n';
  return std::fwrite(h.data(), 1, h.size(), out_) == h.size();
}

bool CsvFrameSink::write(const Frame& frame) {
  line_.clear();
  line_ += std::to_string(frame.tick);
  line_ += ',';
  append_fixed6(line_, frame.tick, tick_hz_);
  for (const q14_storage v : frame.value) {
    line_ += ',';
    append_fixed6(line_, v, kOne);
  }
  line_ += '\n';
  return std::fwrite(line_.data(), 1, line_.size(), out_) == line_.size();
}

std::string format_hash(std::uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  for (int shift = 60; shift >= 0; shift -= 4) s += digits[(h >> shift) & 0xFu];
  return s;
}

}  // namespace mien::hal
