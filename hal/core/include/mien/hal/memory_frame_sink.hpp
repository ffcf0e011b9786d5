// Frames kept in memory, every one: for writers that need the whole take
// (the exporters: glTF's sampler holds all times before any weight) and for
// tests that compare frames. Header-only; it allocates (std::vector), so only
// hosted code includes it.
#pragma once
#include <vector>

#include "mien/hal/frame_sink.hpp"

namespace mien::hal {

class MemoryFrameSink final : public FrameSink {
 public:
  bool write(const Frame& frame) override {
    frames.push_back(frame);
    return true;
  }
  std::vector<Frame> frames;
};

}  // namespace mien::hal
