// From the engine's tick rate to an output's own rate (a 50 Hz servo head
// behind a 100 Hz engine, a 30 fps window): a FrameSink in front of the
// output that forwards, for each output tick j, the engine frame at tick
// floor(j · engine_hz / output_hz) (sample and hold) and drops the frames
// between. When the output is the faster one, each engine frame goes out
// once (the output ticks without a frame of their own are skipped, never
// repeated). It never waits: run_paced writes each engine tick at its
// deadline, so a forwarded frame goes out at its engine tick's deadline.
// Exact integer arithmetic (whole ticks plus a remainder in 1/output_hz
// ticks, as OutputPacer does for µs), so no rate pair drifts.
#pragma once
#include <cstdint>

#include "mien/engine/frame.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::firmware {

class RateConverter final : public hal::FrameSink {
 public:
  // Rates in Hz, 1..65535 (0 is taken as 1). Frames must arrive in tick order.
  RateConverter(hal::FrameSink& output, std::uint32_t engine_hz, std::uint32_t output_hz)
      : output_(output),
        output_hz_(output_hz == 0 ? 1u : output_hz),
        whole_(static_cast<Tick>((engine_hz == 0 ? 1u : engine_hz) / output_hz_)),
        remainder_step_((engine_hz == 0 ? 1u : engine_hz) % output_hz_) {}

  // false only when the output failed.
  bool write(const Frame& frame) override {
    if (frame.tick < due_) return true;  // between output ticks: not shown
    do advance(); while (due_ <= frame.tick);  // an engine slower than the output: skip its extra ticks
    ++forwarded_;
    return output_.write(frame);
  }
  // Frames handed to the output so far.
  std::uint32_t forwarded() const { return forwarded_; }

 private:
  // The engine tick of the next output tick.
  void advance() {
    due_ += whole_;
    remainder_ += remainder_step_;
    if (remainder_ >= output_hz_) {
      remainder_ -= output_hz_;
      ++due_;
    }
  }

  hal::FrameSink& output_;
  std::uint32_t output_hz_;
  Tick whole_;                   // floor(engine_hz / output_hz), engine ticks per output tick
  std::uint32_t remainder_step_; // engine_hz mod output_hz, in 1/output_hz engine ticks
  std::uint32_t remainder_ = 0;  // in 1/output_hz engine ticks, < output_hz
  Tick due_ = 0;                 // the engine tick the next output tick shows
  std::uint32_t forwarded_ = 0;
};

}  // namespace mien::firmware
