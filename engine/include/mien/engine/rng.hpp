// Seeded PRNG for the channel generators: PCG32 (O'Neill 2014, "PCG: A Family
// of Simple Fast Space-Efficient Statistically Good Algorithms"), 64-bit LCG
// state with an XSH-RR output permutation. Never seeded from clocks or
// addresses: same seed, same sequence on every architecture.
#pragma once
#include <cstdint>

namespace mien {

class Pcg32 {
 public:
  constexpr Pcg32(std::uint64_t seed, std::uint64_t stream = 0xda3e39cb94b95bdbULL) { reseed(seed, stream); }

  constexpr void reseed(std::uint64_t seed, std::uint64_t stream) {
    state_ = 0;
    inc_ = (stream << 1) | 1u;
    next();
    state_ += seed;
    next();
  }

  constexpr std::uint32_t next() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform in [0, bound) without modulo bias (bound > 0).
  constexpr std::uint32_t below(std::uint32_t bound) {
    const std::uint32_t threshold = (0u - bound) % bound;
    for (;;) {
      const std::uint32_t r = next();
      if (r >= threshold) return r % bound;
    }
  }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 1;
};

}  // namespace mien
