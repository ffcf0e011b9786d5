#include "mien/hal/file_sinks.hpp"

#include <array>
#include <cstdint>
#include <cstring>

#include "mien/hal/number_text.hpp"

namespace mien::hal {
namespace {

// "00".."99", for two digits at a time.
constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Writes n / d rounded to 6 decimals at out (n signed, d > 0, exact integer
// math, half away from zero) and returns the end. Formatted by hand into the
// row buffer: the CSV of a long script is millions of these.
char* put_fixed6(char* out, std::int64_t n, std::int64_t d) {
  const bool negative = n < 0;
  const std::uint64_t an = static_cast<std::uint64_t>(negative ? -n : n);
  const auto ad = static_cast<std::uint64_t>(d);
  // The parameter values' d is 2^14: a shift instead of a division.
  const std::uint64_t micro =
      (ad & (ad - 1)) == 0 ? (an * 1000000u + ad / 2) >> __builtin_ctzll(ad) : (an * 1000000u + ad / 2) / ad;
  if (negative && micro != 0) *out++ = '-';
  char whole[24];
  char* w = whole + sizeof whole;
  std::uint64_t i = micro / 1000000u;
  do {
    *--w = static_cast<char>('0' + i % 10);
    i /= 10;
  } while (i != 0);
  while (w != whole + sizeof whole) *out++ = *w++;
  *out++ = '.';
  auto frac = static_cast<std::uint32_t>(micro % 1000000u);
  const std::uint32_t a = frac / 10000, b = frac / 100 % 100, c = frac % 100;
  for (const std::uint32_t pair : {a, b, c}) {
    *out++ = kPairs[2 * pair];
    *out++ = kPairs[2 * pair + 1];
  }
  return out;
}

// Every Q14 value a frame can hold ([-1, 1]: 32769 of them) formatted once,
// on first use: a long script's CSV is millions of the same few strings.
class Q14Strings {
 public:
  char* put(char* out, q14_storage v) {
    Entry& e = cache_[static_cast<std::size_t>(v + kOne)];
    if (e.size == 0) e.size = static_cast<std::uint8_t>(put_fixed6(e.text, v, kOne) - e.text);
    std::memcpy(out, e.text, sizeof e.text);  // whole entry: one wide copy; the row has the slack
    return out + e.size;
  }

 private:
  struct Entry {
    char text[15];
    std::uint8_t size;
  };
  std::array<Entry, 2 * kOne + 1> cache_{};
};

Q14Strings& q14_strings() {
  static Q14Strings strings;  // hosted: the file backend is not freestanding
  return strings;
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
  // tick, time and 40 values: under 16 bytes each, plus a 16-byte slack for
  // Q14Strings::put's wide copy.
  char row[16 * (kParamCount + 3)];
  char* p = row;
  const std::string tick = std::to_string(frame.tick);
  for (const char ch : tick) *p++ = ch;
  *p++ = ',';
  p = put_fixed6(p, frame.tick, tick_hz_);
  Q14Strings& strings = q14_strings();
  for (const q14_storage v : frame.value) {
    *p++ = ',';
    p = v >= -kOne && v <= kOne ? strings.put(p, v) : put_fixed6(p, v, kOne);
  }
  *p++ = '\n';
  const auto size = static_cast<std::size_t>(p - row);
  return std::fwrite(row, 1, size, out_) == size;
}

std::string format_hash(std::uint64_t h) { return std::string(to_hex(h, 16).view()); }

}  // namespace mien::hal
