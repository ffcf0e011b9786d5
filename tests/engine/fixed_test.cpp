// The fixed-point primitives against their stated error bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "mien/engine/fixed.hpp"
#include "mien/engine/limits.hpp"

namespace mien {
namespace {

TEST(Fixed, Exp2WithinStatedBound) {
  // fixed.hpp: |exp2_q14(u)/16384 − 2^u| <= 4e-5 for u in [−16, 2].
  double worst = 0;
  for (std::int32_t u = -16 * kRatioOne; u <= 2 * kRatioOne; u += 7) {
    const double e = std::fabs(exp2_q14(u) / 16384.0 - std::exp2(u / 65536.0));
    worst = std::max(worst, e);
  }
  EXPECT_LE(worst, 4e-5);
  EXPECT_EQ(exp2_q14(0), kOne);
  EXPECT_EQ(exp2_q14(kRatioOne), 2 * kOne);
  EXPECT_EQ(exp2_q14(2 * kRatioOne), 4 * kOne);
  EXPECT_EQ(exp2_q14(3 * kRatioOne), 4 * kOne);  // clamped to the domain
}

TEST(Fixed, PhiOnsetAndOffset) {
  EXPECT_EQ(phi_onset(0), 0);
  EXPECT_EQ(phi_onset(kRatioOne), kOne);
  EXPECT_EQ(phi_onset(-5), 0);
  EXPECT_EQ(phi_onset(kRatioOne + 9), kOne);
  EXPECT_EQ(phi_offset(0), kOne);
  EXPECT_EQ(phi_offset(kRatioOne), 0);
  for (std::int32_t r = 0; r <= kRatioOne; r += 97) {
    const double x = r / 65536.0;
    EXPECT_NEAR(phi_onset(r) / 16384.0, std::exp2(x) - 1, 4e-5);
    EXPECT_NEAR(phi_offset(r) / 16384.0, std::exp2(1 - x) - 1, 4e-5);
  }
}

TEST(Fixed, RatioThroughReciprocal) {
  for (const Tick d : {1, 2, 3, 7, 30, 100, 999, 65535, kMaxDurationTicks}) {
    const std::uint32_t r = reciprocal_q31(d);
    for (const Tick x : {Tick{0}, d / 3, d / 2, d, 2 * d}) {
      const double want = static_cast<double>(x) / d;
      // Bound from fixed.hpp: error <= d / 2^31 plus half an LSB of Q16.
      EXPECT_NEAR(ratio_q16(x, r) / 65536.0, want, d / 2147483648.0 * 2 + 1.0 / 65536) << d << " " << x;
    }
  }
  EXPECT_EQ(reciprocal_q31(0), 0u);
}

TEST(Fixed, MulRounds) {
  EXPECT_EQ(mul_q14(kOne, kOne), kOne);
  EXPECT_EQ(mul_q14(kOne / 2, kOne / 2), kOne / 4);
  EXPECT_EQ(mul_q14(-kOne, kOne / 2), -kOne / 2);
}

}  // namespace
}  // namespace mien
