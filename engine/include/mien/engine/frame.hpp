// One output frame: what the engine emits per tick and every FrameSink takes.
// Its own header so that sinks (hal/) depend on the frame, not on the engine.
#pragma once
#include <array>

#include "mien/engine/fixed.hpp"
#include "mien/engine/params.hpp"

namespace mien {

// All 40 parameters at one tick, Q14.
struct Frame {
  Tick tick = 0;
  std::array<q14_storage, kParamCount> value{};
};

}  // namespace mien
