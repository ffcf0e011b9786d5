// A float (double) reference of the paper's equations, written straight from
// docs/paper-notes.md §2, §3, §5 with explicit ξ, x0 and log2, and
// evaluated on the whole timeline at once (no streaming, no lookahead ring),
// so the fixed-point engine is checked against an independent reading.
// Times are in ticks like the engine's plan; t/hz gives seconds.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mien/engine/engine.hpp"

namespace mien::reference {

struct Movement {
  double ts, te, onset, offset;        // seconds
  std::array<double, kParamCount> pv;  // targets
};

double phi_plus(double x, double d);   // e^{(ln2/D)x} − 1, D = 0: step
double phi_minus(double x, double d);  // e^{ln2 − (ln2/D)x} − 1

// F_p(t) of one channel whose movements are sorted by start (paper-notes §3).
double channel_curve(const std::vector<Movement>& movements, std::size_t p, double t);

struct Frames {
  std::vector<std::array<double, kParamCount>> value;  // [tick][param]
};

// The whole resolver (paper-notes §5) over ticks 0..last_tick. The
// activation threshold is config.threshold + threshold_shift: the test is a
// step at ε, so where a curve passes within fixed-point error of ε at a tick
// the engine and this reference may decide that tick differently; running
// with ε ± δ tells whether a plan has such a tick.
Frames run(const EngineConfig& config, const std::vector<MovementSpec>& plan, Tick last_tick,
           double threshold_shift = 0);

}  // namespace mien::reference
