// A counter that advances by numerator/denominator per step in exact
// integer arithmetic: whole units plus a remainder in 1/denominator units
// (Bresenham style), so no ratio that does not divide evenly ever drifts.
// The output pacer steps µs deadlines by 10^6/hz; the rate converter steps
// engine ticks by engine_hz/output_hz. Unsigned values wrap modulo 2^N.
#pragma once
#include <cstdint>

namespace mien::firmware {

template <typename T>
class ExactStep {
 public:
  // denominator 0 is taken as 1.
  ExactStep(T start, std::uint32_t numerator, std::uint32_t denominator)
      : value_(start),
        denominator_(denominator == 0 ? 1u : denominator),
        whole_(static_cast<T>(numerator / denominator_)),
        remainder_step_(numerator % denominator_) {}

  T value() const { return value_; }
  // The value one step on, without stepping.
  T next() const { return static_cast<T>(value_ + whole_ + (remainder_ + remainder_step_ >= denominator_ ? T{1} : T{0})); }
  void advance() {
    value_ = static_cast<T>(value_ + whole_);
    remainder_ += remainder_step_;
    if (remainder_ >= denominator_) {
      remainder_ -= denominator_;
      value_ = static_cast<T>(value_ + 1);
    }
  }
  T whole() const { return whole_; }  // floor(numerator / denominator)

 private:
  T value_;
  std::uint32_t denominator_;
  T whole_;
  std::uint32_t remainder_step_;  // numerator mod denominator, in 1/denominator units
  std::uint32_t remainder_ = 0;   // in 1/denominator units, < denominator
};

}  // namespace mien::firmware
