// From the engine's tick rate to an output's own rate (a 50 Hz servo head
// behind a 100 Hz engine, a 30 fps window): a FrameSink in front of the
// output that forwards, for each output tick j, the engine frame at tick
// floor(j · engine_hz / output_hz) (sample and hold) and drops the frames
// between. When the output is the faster one, each engine frame goes out
// once (the output ticks without a frame of their own are skipped, never
// repeated). It never waits: run_paced writes each engine tick at its
// deadline, so a forwarded frame goes out at its engine tick's deadline.
// Exact integer arithmetic (whole ticks plus a remainder in 1/output_hz
// ticks: ExactStep, as OutputPacer for µs), so no rate pair drifts.
#pragma once
#include <cstdint>

#include "mien/engine/frame.hpp"
#include "mien/firmware/exact_step.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::firmware {

class RateConverter final : public hal::FrameSink {
 public:
  // Rates in Hz, 1..65535 (0 is taken as 1). Frames must arrive in tick order.
  RateConverter(hal::FrameSink& output, std::uint32_t engine_hz, std::uint32_t output_hz)
      : output_(output), due_(0, engine_hz == 0 ? 1u : engine_hz, output_hz) {}

  // false only when the output failed.
  bool write(const Frame& frame) override {
    if (frame.tick < due_.value()) return true;  // between output ticks: not shown
    do due_.advance(); while (due_.value() <= frame.tick);  // an engine slower than the output: skip its extra ticks
    ++forwarded_;
    return output_.write(frame);
  }
  // Frames handed to the output so far.
  std::uint32_t forwarded() const { return forwarded_; }

 private:
  hal::FrameSink& output_;
  ExactStep<Tick> due_;  // the engine tick the next output tick shows; engine_hz/output_hz per output tick
  std::uint32_t forwarded_ = 0;
};

}  // namespace mien::firmware
