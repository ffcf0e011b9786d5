// Where frames go: the renderer, a file, a HID device, an LED chain.
#pragma once
#include "mien/engine/frame.hpp"

namespace mien::hal {

class FrameSink {
 public:
  // false: the sink failed (its backend says why); the loop stops.
  virtual bool write(const Frame& frame) = 0;

 protected:
  FrameSink() = default;
  FrameSink(const FrameSink&) = default;
  FrameSink& operator=(const FrameSink&) = default;
  ~FrameSink() = default;
};

}  // namespace mien::hal
