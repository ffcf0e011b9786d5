// The engine's 16-bit lane arithmetic (engine/include/mien/engine/detail/
// q14_lanes.hpp) against the int32 forms, which scalar targets such as the
// Cortex-M4 compile instead: equal results over the whole input ranges, so
// frames stay bit-identical on every target whichever form it uses.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "mien/engine/detail/q14_lanes.hpp"
#include "mien/engine/rng.hpp"

namespace mien {
namespace {

q14_storage mul_q14_int32(q14 a, q14 b) { return detail::mul_q14_int32(static_cast<q14_storage>(a), static_cast<q14_storage>(b)); }
q14_storage transition_int32(q14_storage pv, q14_storage excess, q14 e_rise, q14_storage e_fall) {
  return detail::transition_int32(pv, excess, detail::transition_factors(e_rise, e_fall));
}

TEST(Q14Lanes, MulEqualsInt32ForAllOperands) {
  // Every a, and b over the int16 range in steps of 31 plus the factors' ends.
  std::int64_t mismatches = 0;
  const auto check_b = [&](std::int32_t b) {
    for (std::int32_t a = -32768; a <= 32767; ++a)
      mismatches += detail::mul_q14_lane(static_cast<q14_storage>(a), static_cast<q14_storage>(b)) !=
                    mul_q14_int32(a, b);
  };
  for (std::int32_t b = -32768; b <= 32767; b += 31) check_b(b);
  for (const std::int32_t b : {0, 1, 8191, 8192, 8193, kOne - 1, kOne, 32767}) check_b(b);
  EXPECT_EQ(mismatches, 0);
}

TEST(Q14Lanes, TransitionEqualsInt32) {
  // Factors: e_rise = 2^(x/Do) in [1, 4] (4 = a step), e_fall = 2^(−x/Dr1)
  // in [0, 1], including both ends and the values around 2^15 where the
  // rise factor is capped.
  const q14 rises[] = {kOne, kOne + 1, kOne + 5000, 2 * kOne, kOne + 32767, kOne + 32768, kOne + 32769, 4 * kOne};
  const q14_storage falls[] = {0, 1, 4096, 8192, 11585, kOne - 1, kOne};
  std::int64_t mismatches = 0, checked = 0;
  for (const q14 r : rises)
    for (const q14_storage f : falls) {
      const detail::TransitionFactors factors = detail::transition_factors(r, f);
      for (std::int32_t pv = -kOne; pv <= kOne; pv += 1021)
        for (std::int32_t e = -32768; e <= 32767; ++e) {
          const auto pv16 = static_cast<q14_storage>(pv), e16 = static_cast<q14_storage>(e);
          const q14_storage want = transition_int32(pv16, e16, r, f);
          mismatches += detail::transition_lane(pv16, e16, factors) != want;
#if defined(__SSE2__)
          // The SSE2 form, 8 consecutive excesses at a time.
          if ((e & 7) == 0) {
            std::array<q14_storage, 8> pvs, es, out;
            pvs.fill(pv16);
            for (std::size_t i = 0; i < 8; ++i) es[i] = static_cast<q14_storage>(e + static_cast<std::int32_t>(i));
            detail::transition_x8(pvs.data(), es.data(), factors, out.data());
            for (std::size_t i = 0; i < 8; ++i) mismatches += out[i] != transition_int32(pv16, es[i], r, f);
          }
#endif
          ++checked;
        }
    }
  EXPECT_EQ(mismatches, 0) << "of " << checked;
}

TEST(Q14Lanes, ReleaseOfTransitionEqualsInt32) {
  // The release scales the transition by φ− in [0, 1]; curve values are
  // within [−1, 1] (PV and h = PV + excess both are), random factors.
  Pcg32 rng(12);
  std::int64_t mismatches = 0;
  for (int i = 0; i < 2000000; ++i) {
    const auto pv = static_cast<q14_storage>(static_cast<std::int32_t>(rng.below(2 * kOne + 1)) - kOne);
    const std::int32_t h = static_cast<std::int32_t>(rng.below(2 * kOne + 1)) - kOne;
    const q14 ex = h - pv;
    const auto excess = static_cast<q14_storage>(ex > 32767 ? 32767 : ex);
    const q14 rise = kOne + static_cast<q14>(rng.below(3 * kOne + 1));
    const auto fall = static_cast<q14_storage>(rng.below(kOne + 1));
    const auto e = static_cast<q14_storage>(rng.below(kOne + 1));
    const q14_storage lane =
        detail::mul_q14_lane(detail::transition_lane(pv, excess, detail::transition_factors(rise, fall)), e);
    mismatches += lane != mul_q14_int32(transition_int32(pv, excess, rise, fall), e);
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace mien
