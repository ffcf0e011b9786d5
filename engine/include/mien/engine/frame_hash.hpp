// FNV-1a (64-bit) over frames' raw Q14 values, each as int16 little-endian,
// parameters in canonical order, frames in tick order. The determinism checks
// (CLI `--format hash`, the plan runner on every architecture) all use it.
#pragma once
#include <cstdint>

#include "mien/engine/engine.hpp"

namespace mien {

class FrameHasher {
 public:
  void add(const Frame& f) {
    for (const q14_storage v : f.value) {
      const auto u = static_cast<std::uint16_t>(v);
      byte(static_cast<std::uint8_t>(u & 0xFFu));
      byte(static_cast<std::uint8_t>(u >> 8));
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  void byte(std::uint8_t b) {
    hash_ ^= b;
    hash_ *= 0x100000001b3ULL;  // FNV-1a 64 prime
  }
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
};

}  // namespace mien
