// How long before a frame's deadline run_just_in_time wakes to compute it
// (tick_loop.hpp): a high percentile of the recent (ready − wake target)
// times, plus a margin, within bounds. A step that takes longer or a wake-up
// that comes later (a loaded machine) raises the budget for the next frames
// instead of making them late; once the window holds no such sample the
// budget falls back. Integer µs only (freestanding).
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::firmware {

class ComputeBudget {
 public:
  // Samples kept: 256 frames, 2.56 s at 100 Hz.
  static constexpr std::size_t kWindow = 256;
  // The budget covers all but the kSpared - 1 longest samples of the
  // window: the 13th longest of 256, ≈ p95. p99 (the 3rd) kept the budget
  // at its 2-tick ceiling on the shared machine at a load of 10 (look
  // median 21 ms, 2 % of frames repeated; p95: 12 ms, 4.5 %): there the
  // tick thread is descheduled for tens of ms, which no budget short of
  // the old frame ring covers (docs/performance.md, "Live session").
  static constexpr std::size_t kSpared = 13;

  // µs: the least and the most budget, and what is added to the percentile.
  ComputeBudget(std::uint32_t min_us, std::uint32_t max_us, std::uint32_t margin_us)
      : min_(min_us), max_(max_us < min_us ? min_us : max_us), margin_(margin_us), budget_(min_) {}

  // µs before a frame's deadline its computation starts.
  std::uint32_t us() const { return budget_; }

  // One frame's time from its wake target (deadline − us()) to ready, µs.
  void record(std::uint32_t taken_us) {
    samples_[next_] = taken_us < max_ ? taken_us : max_;
    next_ = (next_ + 1) % kWindow;
    if (count_ < kWindow) ++count_;
    update();
  }

 private:
  // The kSpared-th longest sample (the longest when fewer), by one scan.
  void update() {
    std::uint32_t top[kSpared] = {};
    for (std::size_t i = 0; i < count_; ++i) {
      std::uint32_t v = samples_[i];
      for (std::size_t j = 0; j < kSpared; ++j)
        if (v > top[j]) {
          const std::uint32_t t = top[j];
          top[j] = v;
          v = t;
        }
    }
    const std::size_t rank = count_ < kSpared ? count_ - 1 : kSpared - 1;
    const std::uint64_t b = static_cast<std::uint64_t>(top[rank]) + margin_;
    budget_ = b < min_ ? min_ : (b > max_ ? max_ : static_cast<std::uint32_t>(b));
  }

  std::uint32_t min_, max_, margin_;
  std::uint32_t budget_;
  std::uint32_t samples_[kWindow] = {};
  std::size_t next_ = 0, count_ = 0;
};

}  // namespace mien::firmware
