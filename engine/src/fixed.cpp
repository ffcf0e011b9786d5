#include "mien/engine/fixed.hpp"

namespace mien {

q14 exp2_q14(std::int32_t u_q16) {
  if (u_q16 > 2 * kRatioOne) u_q16 = 2 * kRatioOne;  // documented domain [-16, 2]
  const std::int32_t n = u_q16 >> 16;  // floor (arithmetic shift)
  const std::uint32_t m = exp2_mantissa_q30(static_cast<std::uint32_t>(u_q16) & 0xFFFFu);  // Q30, [1, 2]
  const std::int32_t shift = 16 - n;  // Q30 * 2^n -> Q14
  if (shift >= 32) return 0;
  return static_cast<q14>((m + (1u << (shift - 1))) >> shift);
}

}  // namespace mien
