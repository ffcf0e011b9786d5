// run_just_in_time on a hand-driven clock: each frame computed a budget
// before its deadline (so what is queued until then shows in it), the
// frames those of run_to_end, and a budget that grows with slow steps
// instead of leaving frames late, then falls back (tick_loop.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "loop_fixtures.hpp"
#include "engine_harness.hpp"
#include "fake_clock.hpp"
#include "mien/firmware/compute_budget.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"

namespace mien {
namespace {

using firmware::ComputeBudget;

constexpr std::uint32_t kStart = 5000;  // the clock when the loop starts, µs
constexpr std::uint32_t kPeriod = 10000;  // 100 Hz

// An array source that notes the clock when each head is first fed, and
// makes feeding the heads of frames [slow_from, slow_to) cost step_us.
class ClockedSource final : public firmware::PlanSource {
 public:
  ClockedSource(const std::vector<MovementSpec>& plan, const EngineCore& engine, test::FakeClock& clock)
      : inner_(plan.data(), plan.size()), engine_(engine), clock_(clock) {}
  const MovementSpec* peek_movement() override {
    const Tick head = engine_.next_head_tick();
    if (fed.find(head) == fed.end()) {
      fed[head] = clock_.now_us();
      const Tick frame = head - engine_.lookahead_ticks();
      if (frame >= slow_from && frame < slow_to) clock_.advance_us(step_us);
    }
    return inner_.peek_movement();
  }
  void take_movement() override { inner_.take_movement(); }
  const LipSegment* peek_segment() override { return inner_.peek_segment(); }
  void take_segment() override { inner_.take_segment(); }
  std::map<Tick, std::uint32_t> fed;  // head -> µs
  Tick slow_from = -1, slow_to = -1;
  std::uint32_t step_us = 0;

 private:
  firmware::ArrayPlanSource inner_;
  const EngineCore& engine_;
  test::FakeClock& clock_;
};

using test::TimedSink;

std::vector<MovementSpec> busy_plan() { return test::busy_plan(12); }

// Frame k is due at the start + the first budget + k periods.
std::uint32_t deadline(std::uint32_t first_budget, Tick k) {
  return kStart + first_budget + static_cast<std::uint32_t>(k) * kPeriod;
}

struct JitRun {
  std::unique_ptr<Engine<>> engine = std::make_unique<Engine<>>();
  test::FakeClock clock{kStart};
  TimedSink sink{clock};
  std::vector<MovementSpec> plan = busy_plan();
  Tick last = testing::last_tick_of(plan);
  std::unique_ptr<ClockedSource> source;
  JitRun() {
    EXPECT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
    source = std::make_unique<ClockedSource>(plan, *engine, clock);
  }
  firmware::PacedResult go(ComputeBudget& budget) {
    return firmware::run_just_in_time(*engine, *source, last, sink, clock, budget);
  }
  void expect_engine_frames() const {
    const auto want = testing::run_engine(EngineConfig::at_rate(100), plan, last).frames;
    ASSERT_EQ(sink.frames.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(sink.frames[k].tick, static_cast<Tick>(k));
      EXPECT_EQ(sink.frames[k].value, want[k].value) << "tick " << k;
    }
  }
};

TEST(ComputeBudget, IsAHighPercentileOfRecentSamplesPlusTheMarginWithinBounds) {
  constexpr std::size_t n = ComputeBudget::kSpared;
  ComputeBudget b(1000, 20000, 500);
  EXPECT_EQ(b.us(), 1000u);
  for (std::size_t i = 0; i < ComputeBudget::kWindow; ++i) b.record(200);
  EXPECT_EQ(b.us(), 1000u);  // 700: under the floor
  for (std::size_t i = 0; i + 1 < n; ++i) b.record(5000);
  EXPECT_EQ(b.us(), 1000u);  // the kSpared-th longest is still 200
  b.record(5000);
  EXPECT_EQ(b.us(), 5500u);  // now 5000: + the margin
  for (std::size_t i = 0; i < n; ++i) b.record(90000);
  EXPECT_EQ(b.us(), 20000u);  // the ceiling
  for (std::size_t i = 0; i < ComputeBudget::kWindow - n; ++i) b.record(200);
  EXPECT_EQ(b.us(), 20000u);  // the window: the kSpared 90 ms samples and 0.2 ms ones
  b.record(200);
  EXPECT_EQ(b.us(), 1000u);  // the first of them out: the kSpared-th longest is 0.2 ms
}

TEST(RunJustInTime, ComputesEachFrameABudgetBeforeItsDeadline) {
  JitRun run;
  ComputeBudget budget(1000, 20000, 500);
  const auto r = run.go(budget);
  ASSERT_EQ(r.run.status, Status::ok);
  EXPECT_EQ(r.pace.ticks, static_cast<std::uint32_t>(run.last + 1));
  EXPECT_EQ(r.pace.deadline_misses, 0u);
  EXPECT_EQ(r.pace.repeated_frames, 0u);
  EXPECT_EQ(r.pace.late_frames, 0u);
  EXPECT_EQ(r.pace.worst_lateness_us, 0u);
  run.expect_engine_frames();
  const Tick lookahead = run.engine->lookahead_ticks();
  for (Tick k = 0; k <= run.last; ++k) {
    EXPECT_EQ(run.sink.times[static_cast<std::size_t>(k)], deadline(1000, k)) << "tick " << k;
    // Frame k's head is fed at its wake target, after frame k - 1 is shown:
    // what the source held until then is in frame k.
    EXPECT_EQ(run.source->fed.at(k + lookahead), deadline(1000, k) - 1000) << "tick " << k;
  }
}

TEST(RunJustInTime, SlowStepsRaiseTheBudgetThenItFallsBack) {
  JitRun run;
  run.source->slow_from = 100;
  run.source->slow_to = 300;
  run.source->step_us = 3000;  // each of these frames takes 3 ms to compute
  ComputeBudget budget(1000, 20000, 500);
  const auto r = run.go(budget);
  ASSERT_EQ(r.run.status, Status::ok);
  EXPECT_EQ(r.pace.deadline_misses, 0u);
  EXPECT_EQ(r.pace.worst_lateness_us, 2000u);
  EXPECT_GE(r.pace.worst_step_us, 3000u);
  run.expect_engine_frames();  // the budget moves the steps in time, never what they compute
  // kSpared frames late by 2 ms (the percentile needs that many samples),
  // then a 3.5 ms budget: on time.
  const Tick adapted = 100 + static_cast<Tick>(ComputeBudget::kSpared);
  for (Tick k = 100; k < adapted; ++k) EXPECT_EQ(run.sink.times[static_cast<std::size_t>(k)], deadline(1000, k) + 2000);
  for (Tick k = adapted; k < 300; ++k) EXPECT_EQ(run.sink.times[static_cast<std::size_t>(k)], deadline(1000, k));
  const Tick lookahead = run.engine->lookahead_ticks();
  EXPECT_EQ(run.source->fed.at(200 + lookahead), deadline(1000, 200) - 3500);
  // A window after the last slow frame, the budget is the floor again.
  const Tick back = 300 + static_cast<Tick>(ComputeBudget::kWindow);
  ASSERT_LT(back, run.last);
  EXPECT_EQ(run.source->fed.at(back + lookahead), deadline(1000, back) - 1000);
  EXPECT_EQ(budget.us(), 1000u);
}

}  // namespace
}  // namespace mien
