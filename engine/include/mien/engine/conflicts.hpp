// Conflicting muscles (paper Table 2, reconstructed in paper-notes §6) as data.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mien/engine/params.hpp"

namespace mien {

// A pair of Table 1 muscle numbers (1..19) that may not contract together.
struct MusclePair {
  std::uint8_t a;
  std::uint8_t b;
};

struct ConflictTable {
  const MusclePair* pairs;
  std::size_t count;
};

// mien's default: the 20 pairs of paper-notes §6.
extern const ConflictTable kDefaultConflicts;

// Per-parameter conflict masks: bit q of out[p] is set when p and q conflict.
// Two paired muscles conflict on the same side only; a central muscle
// (orbicularis oris funneler/pressor, masseter) conflicts with both sides.
// Returns false if a pair names a muscle outside 1..19.
[[nodiscard]] bool expand_conflicts(const ConflictTable& table, std::uint64_t (&out)[kParamCount]);

}  // namespace mien
