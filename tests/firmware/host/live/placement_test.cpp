// The placement fence (firmware/host/live placement.hpp): the tick side
// feeds no head at or beyond a standing fence, so an item queued for that
// tick before the fence is lifted is admitted, never late, however long
// the session thread took; and a wait that runs out lets the output go on.
// No test here depends on how fast the machine is: the tick thread's wait
// is bounded by an hour, and the main thread waits for the tick side's own
// counter, not for a time.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/live_plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "mien/live/placement.hpp"
#include "mien/live/session.hpp"

namespace mien::live {
namespace {

constexpr auto kZygomatic = static_cast<std::size_t>(Param::zygomatic_major_l);

firmware::LiveItem smile_from(Tick start) {
  firmware::LiveItem i;
  i.kind = firmware::LiveItem::Kind::movement;
  i.tag = 1;
  i.movement.channel = Channel::emotion;
  i.movement.start = start;
  i.movement.end = start + 30;
  i.movement.onset = 10;
  i.movement.offset = 10;
  i.movement.target[kZygomatic] = 8000;
  return i;
}

struct Rig {
  Rig() {
    EXPECT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
    source = std::make_unique<firmware::LivePlanSource>(*engine);
  }
  std::unique_ptr<firmware::AppEngine> engine = std::make_unique<firmware::AppEngine>();
  std::unique_ptr<firmware::LivePlanSource> source;
  hal::MemoryFrameSink sink;
};

TEST(Placement, TheTickSideWaitsAtTheFenceUntilItIsLifted) {
  Rig rig;
  FencedSource fenced(*rig.source, *rig.engine, std::chrono::hours(1));
  constexpr Tick kAt = 40;
  fenced.hold_at(kAt);
  std::thread ticker([&] { firmware::run_to_end(*rig.engine, fenced, kAt + 40, rig.sink); });
  // The tick side is at the fence: nothing of kAt has been fed. (A minute
  // only bounds a broken fence's failure; it takes microseconds.)
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (fenced.counters().waits == 0 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(fenced.head(), kAt);
  ASSERT_TRUE(rig.source->push(smile_from(kAt)));
  fenced.lift();
  ticker.join();
  EXPECT_EQ(rig.source->counters().late_movements, 0u);
  EXPECT_EQ(fenced.counters().timeouts, 0u);
  ASSERT_EQ(rig.sink.frames.size(), static_cast<std::size_t>(kAt + 41));
  EXPECT_EQ(rig.sink.frames[kAt - 1].value[kZygomatic], 0);
  EXPECT_GT(rig.sink.frames[kAt + 10].value[kZygomatic], 4000);  // at its apex after the onset
}

TEST(Placement, AFenceLeftStandingIsPassedAfterItsLongestWaitOnce) {
  Rig rig;
  FencedSource fenced(*rig.source, *rig.engine, std::chrono::milliseconds(1));
  fenced.hold_at(10);
  const firmware::RunResult r = firmware::run_to_end(*rig.engine, fenced, 60, rig.sink);
  EXPECT_TRUE(ok(r.status));
  EXPECT_EQ(rig.sink.frames.size(), 61u);
  EXPECT_EQ(fenced.counters().waits, 1u);
  EXPECT_EQ(fenced.counters().timeouts, 1u);
  EXPECT_GE(fenced.counters().worst_wait_us, 1000u);
  // A new placement stands again.
  fenced.hold_at(200);
  EXPECT_EQ(fenced.counters().timeouts, 1u);
}

TEST(Placement, TheFenceAheadOfTheHeadCostsNoWait) {
  Rig rig;
  FencedSource fenced(*rig.source, *rig.engine, std::chrono::hours(1));
  fenced.hold_at(1000);
  firmware::run_to_end(*rig.engine, fenced, 100, rig.sink);
  EXPECT_EQ(fenced.counters().waits, 0u);
  EXPECT_EQ(rig.sink.frames.size(), 101u);
}

// The hand-over margin is one tick (placement.hpp): a session that keeps
// up places a request just past the head the tick side feeds next. The
// bound widens by the ticks the test itself took (a descheduled test
// thread grows the placement's margin by its gap, and the clock's head),
// so it holds on a loaded machine and fails for a margin of 2 whenever
// the test runs within a tick.
TEST(Placement, AKeptUpSessionPlacesOneTickPastTheHead) {
  Rig rig;
  FencedSource fenced(*rig.source, *rig.engine, std::chrono::hours(1));
  firmware::run_to_end(*rig.engine, fenced, 500, rig.sink);  // the head well past any clock tick below
  const Tick head = fenced.head();
  const auto start = std::chrono::steady_clock::now();
  Placement placement(fenced, 100, 0);
  placement.round();
  const Tick at = placement.now();
  const auto took = std::chrono::steady_clock::now() - start;
  placement.lift();
  const auto took_ticks = static_cast<Tick>(std::chrono::duration_cast<std::chrono::milliseconds>(took).count() / 10);
  EXPECT_GE(at, head + 1);
  EXPECT_LE(at, head + 1 + took_ticks) << "took " << took_ticks << " ticks";
}

// The output shows the lookahead and the hand-over behind `now` (frames
// computed just in time), whichever runner and whatever the lookahead: the
// defaults too (they said 33 while serve used 31 at 100 Hz).
TEST(Placement, OutputDelayIsTheLookaheadAndTheHandOver) {
  SessionOptions o;
  EXPECT_EQ(o.output_delay_ticks(), 31);
  o.lookahead_ticks = 60;
  EXPECT_EQ(o.output_delay_ticks(), 60 + kHandOverTicks);
}

}  // namespace
}  // namespace mien::live
