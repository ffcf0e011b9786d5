// Writing a cue (hosted: `mien compile`). The plan must already be valid
// (the front-end's rehearsal admitted it); the encoder measures what it needs
// of a board by rehearsing it once more while watching the engine's holdings.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mien/engine/engine.hpp"
#include "mien/engine/result.hpp"
#include "mien/diagnostic.hpp"

namespace mien::cue {

struct CuePlan {
  EngineConfig config = EngineConfig::at_rate(100);
  std::uint32_t flags = 0;  // kFlag* (format.hpp)
  std::vector<MovementSpec> movements;  // sorted by start
  std::vector<LipSegment> segments;     // in time order
  Tick last_tick = 0;
};

struct Needs {
  std::size_t slots = 0;      // movements held at once in one channel
  std::size_t segments = 0;   // phoneme segments held at once
  std::size_t lookahead = 0;  // ticks: the largest Dmin−
};

// The capacities the plan needs, from a rehearsal on the default engine;
// the engine's Status if the default engine cannot play it.
Result<Needs> measure_needs(const CuePlan& plan);

// The cue's bytes, or what does not fit the format (a value out of the
// format's range), at 1:1: it is about the plan as a whole.
Expected<std::vector<std::uint8_t>> encode_cue(const CuePlan& plan, const Needs& needs);

}  // namespace mien::cue
