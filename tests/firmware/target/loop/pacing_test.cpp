// The paced tick loop on a hand-driven clock: deadlines at start + k/rate
// with no drift, across the 32-bit µs wrap; the consumer-late and
// producer-late policies of tick_loop.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "loop_fixtures.hpp"
#include "engine_harness.hpp"
#include "fake_clock.hpp"
#include "mien/firmware/pacer.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/rate_converter.hpp"
#include "mien/firmware/tick_loop.hpp"

namespace mien {
namespace {

using firmware::OutputPacer;

// Expected deadline of tick k, from scratch in 64 bits (mod 2^32).
std::uint32_t exact_deadline(std::uint32_t start, std::uint64_t k, std::uint64_t hz) {
  return static_cast<std::uint32_t>(start + k * 1000000u / hz);
}

void expect_no_drift(std::uint32_t start, std::uint16_t hz, std::uint64_t ticks) {
  OutputPacer pacer(start, hz);
  std::uint64_t mismatches = 0;
  for (std::uint64_t k = 0; k < ticks; ++k, pacer.advance()) {
    if (pacer.deadline_us() != exact_deadline(start, k, hz)) ++mismatches;
    if (pacer.next_deadline_us() != exact_deadline(start, k + 1, hz)) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(pacer.deadline_us(), exact_deadline(start, ticks, hz));
}

TEST(Pacer, NoDriftOverASimulatedDayAt100Hz) { expect_no_drift(0, 100, 24ull * 3600 * 100); }

TEST(Pacer, NoDriftAtRatesThatDoNotDivideASecond) {
  expect_no_drift(12345, 30, 24ull * 3600 * 30);  // 33 333.3 µs
  expect_no_drift(0, 60, 3600ull * 60);
  expect_no_drift(7, 65535, 65535ull * 100);
}

TEST(Pacer, LatenessIsWrapSafe) {
  OutputPacer pacer(0xFFFFFFF0u, 100);  // 16 µs before the counter wraps
  EXPECT_EQ(pacer.lateness_us(0xFFFFFFE0u), -16);
  EXPECT_EQ(pacer.lateness_us(0x00000010u), 32);
  pacer.advance();
  EXPECT_EQ(pacer.deadline_us(), 10000u - 16u);  // wrapped
  EXPECT_LT(pacer.lateness_us(0xFFFFFFFFu), 0);
}

// An array source whose reads cost clock time while `slow_reads` lasts: a
// producer that falls behind (slow flash, a long tick).
class SlowSource final : public firmware::PlanSource {
 public:
  SlowSource(const std::vector<MovementSpec>& plan, test::FakeClock& clock) : inner_(plan.data(), plan.size()), clock_(clock) {}
  const MovementSpec* peek_movement() override {
    if (slow_reads > 0) {
      --slow_reads;
      clock_.advance_us(read_us);
    }
    return inner_.peek_movement();
  }
  void take_movement() override { inner_.take_movement(); }
  const LipSegment* peek_segment() override { return inner_.peek_segment(); }
  void take_segment() override { inner_.take_segment(); }
  int slow_reads = 0;
  std::uint32_t read_us = 0;

 private:
  firmware::ArrayPlanSource inner_;
  test::FakeClock& clock_;
};

// Records the clock at every write, and optionally makes one write slow.
class TimedSink final : public test::TimedSink {
 public:
  using test::TimedSink::TimedSink;
  bool write(const Frame& f) override {
    test::TimedSink::write(f);
    if (f.tick == slow_tick) clock_.advance_us(slow_us);
    if (f.tick == fail_tick) return false;
    if (f.tick == slow_source_from && slow_source != nullptr) slow_source->slow_reads = slow_source_reads;
    return true;
  }
  Tick slow_tick = -1;
  std::uint32_t slow_us = 0;
  Tick fail_tick = -1;
  SlowSource* slow_source = nullptr;  // made slow once slow_source_from is written
  Tick slow_source_from = -1;
  int slow_source_reads = 0;
};

std::vector<MovementSpec> busy_plan() { return test::busy_plan(20); }

std::vector<Frame> reference_frames(const std::vector<MovementSpec>& plan, Tick last) {
  return testing::run_engine(EngineConfig::at_rate(100), plan, last).frames;
}

std::unique_ptr<Engine<>> configured_engine() {
  auto engine = std::make_unique<Engine<>>();
  EXPECT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  return engine;
}

void expect_same_values(const Frame& a, const Frame& b) { EXPECT_EQ(a.value, b.value) << "tick " << a.tick; }

void expect_paced_exactly(std::uint32_t start) {
  const auto plan = busy_plan();
  const Tick last = testing::last_tick_of(plan);
  test::FakeClock clock(start);
  TimedSink sink(clock);
  auto engine = configured_engine();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto r = firmware::run_paced(*engine, source, last, sink, clock);
  ASSERT_EQ(r.run.status, Status::ok);
  ASSERT_FALSE(r.run.sink_failed);
  EXPECT_EQ(r.run.frames, last + 1);
  EXPECT_EQ(r.pace.ticks, static_cast<std::uint32_t>(last + 1));
  EXPECT_EQ(r.pace.deadline_misses, 0u);
  EXPECT_EQ(r.pace.repeated_frames, 0u);
  EXPECT_EQ(r.pace.late_frames, 0u);
  EXPECT_EQ(r.pace.dropped_frames, 0u);
  EXPECT_EQ(r.pace.worst_lateness_us, 0u);
  const auto want = reference_frames(plan, last);
  ASSERT_EQ(sink.frames.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(sink.frames[k].tick, static_cast<Tick>(k));
    expect_same_values(sink.frames[k], want[k]);
    EXPECT_EQ(sink.times[k], exact_deadline(start, k, 100)) << "tick " << k;
  }
}

TEST(RunPaced, WritesEveryFrameAtItsDeadline) { expect_paced_exactly(1000); }

TEST(RunPaced, AcrossTheMicrosecondCounterWrap) { expect_paced_exactly(0xFFFFFFFFu - 55555u); }

// 8.64 million engine ticks: about a second at -O2, minutes in a debug +
// sanitizer build, which does not compile it (MIEN_NO_DAY_OF_TICKS,
// CMakeLists.txt): there the pacer's own day (Pacer.NoDrift...) and the wrap
// test above stand for it.
#ifndef MIEN_NO_DAY_OF_TICKS
TEST(RunPaced, NoDriftOverASimulatedDay) {
  // One movement at the end of a day at 100 Hz: 8.64 million paced ticks,
  // the 32-bit µs counter wrapping 20 times on the way.
  std::vector<MovementSpec> plan = {
      testing::movement(Channel::emotion, 86399.0, 0.9, 0.2, 0.3, {{Param::zygomatic_major_l, 0.5}})};
  const Tick last = 24 * 3600 * 100 - 1;
  test::FakeClock clock(0x80000000u);

  class LastWriteSink final : public hal::FrameSink {
   public:
    explicit LastWriteSink(test::FakeClock& c) : clock_(c) {}
    bool write(const Frame& f) override {
      if (f.tick != expected_tick++) ++out_of_order;
      last_time = clock_.now_us();
      if (f.value[index(Param::zygomatic_major_l)] != 0) ++active;
      return true;
    }
    Tick expected_tick = 0;
    int out_of_order = 0;
    int active = 0;
    std::uint32_t last_time = 0;

   private:
    test::FakeClock& clock_;
  } sink(clock);

  auto engine = configured_engine();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto r = firmware::run_paced(*engine, source, last, sink, clock);
  ASSERT_EQ(r.run.status, Status::ok);
  EXPECT_EQ(r.pace.ticks, static_cast<std::uint32_t>(last + 1));
  EXPECT_EQ(r.pace.deadline_misses, 0u);
  EXPECT_EQ(sink.out_of_order, 0);
  EXPECT_GT(sink.active, 50);
  EXPECT_EQ(sink.last_time, exact_deadline(0x80000000u, static_cast<std::uint64_t>(last), 100));
}
#endif  // MIEN_NO_DAY_OF_TICKS

TEST(RunPaced, ConsumerLateIsCountedAndCaughtUpWithoutDrift) {
  const auto plan = busy_plan();
  const Tick last = testing::last_tick_of(plan);
  test::FakeClock clock(0);
  TimedSink sink(clock);
  sink.slow_tick = 100;
  sink.slow_us = 25000;  // this write takes 2.5 output periods
  auto engine = configured_engine();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto r = firmware::run_paced(*engine, source, last, sink, clock);
  ASSERT_EQ(r.run.status, Status::ok);
  EXPECT_EQ(r.pace.ticks, static_cast<std::uint32_t>(last + 1));
  // Tick 101 is written at 100 + 2.5 periods, after tick 102's deadline: a
  // miss. Tick 102 goes out at once (late, but within its own period); 103
  // is on time again.
  EXPECT_EQ(r.pace.deadline_misses, 1u);
  EXPECT_EQ(r.pace.worst_lateness_us, 15000u);
  EXPECT_EQ(sink.times[101], 1000000u + 25000u);
  EXPECT_EQ(sink.times[102], 1000000u + 25000u);
  EXPECT_EQ(sink.times[103], exact_deadline(0, 103, 100));
  EXPECT_EQ(sink.times.back(), exact_deadline(0, static_cast<std::uint64_t>(last), 100));
  // The ring was full: nothing repeated or late, every frame is the engine's.
  EXPECT_EQ(r.pace.repeated_frames, 0u);
  EXPECT_EQ(r.pace.late_frames, 0u);
  const auto want = reference_frames(plan, last);
  ASSERT_EQ(sink.frames.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) expect_same_values(sink.frames[k], want[k]);
}

TEST(RunPaced, ProducerLateShowsTheNewestFrameAndCountsIt) {
  const auto plan = busy_plan();
  const Tick last = testing::last_tick_of(plan);
  test::FakeClock clock(0);
  TimedSink sink(clock);
  auto engine = configured_engine();
  SlowSource source(plan, clock);
  source.read_us = 30000;  // each step takes 3 output periods for a while,
  sink.slow_source = &source;  // from tick 50 on (after the ring was primed)
  sink.slow_source_from = 50;
  sink.slow_source_reads = 60;
  const auto r = firmware::run_paced(*engine, source, last, sink, clock);
  ASSERT_EQ(r.run.status, Status::ok);
  EXPECT_EQ(r.pace.ticks, static_cast<std::uint32_t>(last + 1));
  EXPECT_GT(r.pace.repeated_frames, 0u);  // nothing new at some ticks
  EXPECT_GT(r.pace.late_frames, 0u);      // frames written after their own tick
  EXPECT_GT(r.pace.dropped_frames, 0u);   // catching up: superseded before written
  EXPECT_GE(r.pace.worst_step_us, 30000u);
  const auto want = reference_frames(plan, last);
  ASSERT_EQ(sink.frames.size(), want.size());
  // Every write is tick k with the values of some frame j <= k, j never
  // going back: the newest the engine had.
  std::size_t j = 0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(sink.frames[k].tick, static_cast<Tick>(k));
    while (j <= k && sink.frames[k].value != want[j].value) ++j;
    ASSERT_LE(j, k) << "tick " << k << ": not a frame the engine had produced by then";
  }
  // Recovered: the last ticks are the engine's own frames, on time.
  for (std::size_t k = want.size() - 100; k < want.size(); ++k) {
    EXPECT_EQ(sink.frames[k].value, want[k].value) << "tick " << k;
    EXPECT_EQ(sink.times[k], exact_deadline(0, k, 100)) << "tick " << k;
  }
}

TEST(RunPaced, StopsWhenTheSinkFails) {
  const auto plan = busy_plan();
  test::FakeClock clock(0);
  TimedSink sink(clock);
  sink.fail_tick = 42;
  auto engine = configured_engine();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto r = firmware::run_paced(*engine, source, testing::last_tick_of(plan), sink, clock);
  EXPECT_TRUE(r.run.sink_failed);
  EXPECT_EQ(r.run.frames, 42);
  EXPECT_EQ(sink.frames.size(), 43u);
}

TEST(RunPaced, ReportsWhatTheEngineRefused) {
  std::vector<MovementSpec> plan = busy_plan();
  plan.push_back(plan.front());  // out of order at the end
  test::FakeClock clock(0);
  TimedSink sink(clock);
  auto engine = configured_engine();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto r = firmware::run_paced(*engine, source, testing::last_tick_of(plan), sink, clock);
  EXPECT_NE(r.run.status, Status::ok);
  EXPECT_EQ(r.run.failed_index, plan.size() - 1);
  EXPECT_FALSE(r.run.failed_on_segment);
}

TEST(RunToEnd, ProducesAheadThroughTheRing) {
  const auto plan = busy_plan();
  const Tick last = testing::last_tick_of(plan);
  auto engine = configured_engine();
  testing::CollectSink sink;
  const auto r = testing::run_arrays(*engine, plan, {}, last, sink);
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.frames, last + 1);
  EXPECT_EQ(engine->frames().overruns(), 0u);
  EXPECT_EQ(engine->frames().underruns(), 0u);
  for (std::size_t k = 0; k < sink.frames.size(); ++k) EXPECT_EQ(sink.frames[k].tick, static_cast<Tick>(k));
}

TEST(Feeder, AdmitsOnlyWhatTheHeadHasReached) {
  const auto plan = busy_plan();
  auto engine = configured_engine();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  firmware::Feeder feeder(source);
  std::size_t admitted_max_ahead = 0;
  while (engine->next_emit_tick() <= testing::last_tick_of(plan)) {
    ASSERT_EQ(feeder.admit(*engine).status, Status::ok);
    // Everything admitted starts at or before the head; the next one after it.
    const MovementSpec* next = source.peek_movement();
    if (next != nullptr) {
      EXPECT_GT(next->start, engine->next_head_tick());
    }
    admitted_max_ahead = std::max(admitted_max_ahead, engine->movements_held(Channel::emotion));
    ASSERT_EQ(engine->step(), Status::ok);
    Frame f;
    while (engine->frames().pop(f)) {
    }
  }
  EXPECT_EQ(feeder.movements_admitted(), plan.size());
  EXPECT_LE(admitted_max_ahead, 3u);
}

// The engine at 100 Hz, a 50 Hz board behind the rate converter, on a fake
// clock near the 32-bit wrap: every other engine frame, one per 20 ms, on
// time (the loop paces, the converter only chooses).
TEST(RateConverter, PacedAtTheBoardRateOnAFakeClock) {
  const auto plan = busy_plan();
  test::FakeClock clock(0xFFFF0000u);
  TimedSink board(clock);
  firmware::RateConverter to_board(board, 100, 50);
  auto engine = configured_engine();
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto r = firmware::run_paced(*engine, source, 199, to_board, clock);
  ASSERT_EQ(r.run.status, Status::ok);
  EXPECT_EQ(r.pace.deadline_misses, 0u);
  ASSERT_EQ(board.frames.size(), 100u);
  EXPECT_EQ(to_board.forwarded(), 100u);
  const auto reference = reference_frames(plan, 199);
  for (std::size_t i = 0; i < board.frames.size(); ++i) {
    EXPECT_EQ(board.frames[i].tick, static_cast<Tick>(2 * i));
    EXPECT_EQ(static_cast<std::uint32_t>(board.times[i] - 0xFFFF0000u), 20000u * i);
    expect_same_values(board.frames[i], reference[2 * i]);
  }
}

// Output tick j shows engine tick floor(j * engine_hz / output_hz), each
// engine frame at most once, whichever rate is the faster.
void expect_sample_and_hold(std::uint32_t engine_hz, std::uint32_t output_hz, Tick engine_ticks) {
  hal::MemoryFrameSink out;
  firmware::RateConverter convert(out, engine_hz, output_hz);
  for (Tick t = 0; t < engine_ticks; ++t) {
    Frame f;
    f.tick = t;
    ASSERT_TRUE(convert.write(f));
  }
  std::vector<Tick> expected;
  for (std::uint64_t j = 0;; ++j) {
    const auto t = static_cast<Tick>(j * engine_hz / output_hz);
    if (t >= engine_ticks) break;
    if (expected.empty() || expected.back() != t) expected.push_back(t);
  }
  std::vector<Tick> got;
  for (const Frame& f : out.frames) got.push_back(f.tick);
  EXPECT_EQ(got, expected) << engine_hz << " Hz to " << output_hz << " Hz";
  EXPECT_EQ(convert.forwarded(), expected.size());
}

TEST(RateConverter, SampleAndHoldAtRatesThatDoNotDivide) {
  expect_sample_and_hold(100, 30, 10000);   // 3.33 engine ticks per output tick
  expect_sample_and_hold(1000, 60, 60000);
  expect_sample_and_hold(100, 100, 500);    // the identity
  expect_sample_and_hold(30, 100, 3000);    // the engine slower: each frame once
  expect_sample_and_hold(7, 65535, 70);
}

TEST(RateConverter, PassesTheOutputsFailureOn) {
  test::FakeClock clock;
  TimedSink out(clock);
  out.fail_tick = 4;
  firmware::RateConverter convert(out, 100, 50);
  Frame f;
  for (f.tick = 0; f.tick < 4; ++f.tick) EXPECT_TRUE(convert.write(f));
  EXPECT_FALSE(convert.write(f));  // tick 4 is shown, and fails
}

}  // namespace
}  // namespace mien
