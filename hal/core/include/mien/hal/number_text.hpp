// Decimal and hexadecimal text of 32/64-bit integers without printf: newlib's
// stdio allocates, and bare-metal images are linked with the heap banned.
// Freestanding, so the hosted sinks and tests format with the same code.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace mien::hal {

// The text of one number, held by value (no heap, no static buffer).
class NumberText {
 public:
  // "-" + 19 digits of INT64_MIN, or "0x" + 16 hex digits, or 20 decimal digits.
  static constexpr std::size_t kCapacity = 20;

  constexpr std::string_view view() const { return {chars_.data() + begin_, kCapacity - begin_}; }

  // Builders fill from the right end, so digits come out least significant first.
  constexpr void push_front(char c) { chars_[--begin_] = c; }

 private:
  std::array<char, kCapacity> chars_{};
  std::size_t begin_ = kCapacity;
};

[[nodiscard]] constexpr NumberText to_decimal(std::uint64_t value) {
  NumberText text;
  do {
    text.push_front(static_cast<char>('0' + value % 10U));
    value /= 10U;
  } while (value != 0U);
  return text;
}

[[nodiscard]] constexpr NumberText to_decimal_signed(std::int64_t value) {
  // Magnitude in unsigned arithmetic so INT64_MIN does not overflow.
  const bool negative = value < 0;
  const std::uint64_t magnitude =
      negative ? 0U - static_cast<std::uint64_t>(value) : static_cast<std::uint64_t>(value);
  NumberText text = to_decimal(magnitude);
  if (negative) text.push_front('-');
  return text;
}

// "0x" then lowercase digits, zero-padded to at least min_digits (clamped to
// 1..16): to_hex(v, 8) is the full width of a uint32, to_hex(v, 16) of a uint64.
[[nodiscard]] constexpr NumberText to_hex(std::uint64_t value, std::size_t min_digits = 1) {
  constexpr std::string_view kDigits = "0123456789abcdef";
  if (min_digits < 1U) min_digits = 1U;
  if (min_digits > 16U) min_digits = 16U;
  NumberText text;
  std::size_t digits = 0;
  while (value != 0U || digits < min_digits) {
    text.push_front(kDigits[static_cast<std::size_t>(value & 0xFU)]);
    value >>= 4U;
    ++digits;
  }
  text.push_front('x');
  text.push_front('0');
  return text;
}

}  // namespace mien::hal
