// The live plan source (firmware/target/loop/live_plan_source.hpp): items
// pushed in any order reach the feeder sorted by start; cancel removes the
// queued items of later tags from its tick on; what arrives too late for the
// engine is dropped and counted instead of stopping the loop; and a plan
// pushed live gives the frames of the same plan as arrays.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "mien/engine/frame_hash.hpp"
#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/live_plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"

namespace mien::firmware {
namespace {

MovementSpec smile(Tick start, Tick end, Channel c = Channel::emotion) {
  MovementSpec m;
  m.channel = c;
  m.start = start;
  m.end = end;
  m.onset = (end - start) / 3;
  m.offset = (end - start) / 3;
  m.target[static_cast<std::size_t>(Param::zygomatic_major_l)] = 8000;
  return m;
}

LiveItem movement_item(const MovementSpec& m, std::uint32_t tag) {
  LiveItem i;
  i.kind = LiveItem::Kind::movement;
  i.tag = tag;
  i.movement = m;
  return i;
}

class HashSink final : public hal::FrameSink {
 public:
  bool write(const Frame& f) override {
    hasher.add(f);
    return true;
  }
  FrameHasher hasher;
};

TEST(LivePlanSource, HandsMovementsOverSortedByStart) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  ASSERT_TRUE(source->push(movement_item(smile(50, 80), 1)));
  ASSERT_TRUE(source->push(movement_item(smile(10, 40, Channel::gaze), 2)));
  ASSERT_TRUE(source->push(movement_item(smile(30, 60, Channel::head), 3)));
  std::vector<Tick> starts;
  for (const MovementSpec* m = source->peek_movement(); m != nullptr; m = source->peek_movement()) {
    starts.push_back(m->start);
    source->take_movement();
  }
  EXPECT_EQ(starts, (std::vector<Tick>{10, 30, 50}));
}

TEST(LivePlanSource, CancelRemovesLaterTagsFromItsTick) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  ASSERT_TRUE(source->push(movement_item(smile(10, 40), 1)));
  ASSERT_TRUE(source->push(movement_item(smile(20, 70, Channel::gaze), 2)));
  ASSERT_TRUE(source->push(movement_item(smile(60, 90), 2)));
  ASSERT_TRUE(source->push(movement_item(smile(100, 130), 3)));
  LiveItem cancel;
  cancel.kind = LiveItem::Kind::cancel;
  cancel.tag = 2;
  cancel.cancel_from = 50;
  cancel.cancel_segments_from = 50 * 256;
  ASSERT_TRUE(source->push(cancel));
  ASSERT_TRUE(source->push(movement_item(smile(200, 230), 4)));  // after the cancel: kept
  std::vector<Tick> starts;
  for (const MovementSpec* m = source->peek_movement(); m != nullptr; m = source->peek_movement()) {
    starts.push_back(m->start);
    source->take_movement();
  }
  EXPECT_EQ(starts, (std::vector<Tick>{10, 20, 200}));  // tag 1 kept, tag 2 before tick 50 kept
  EXPECT_EQ(source->counters().cancelled, 2u);
}

TEST(LivePlanSource, AnIdleCancelRemovesOnlyIdleItemsOnItsChannels) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  ASSERT_TRUE(source->push(movement_item(smile(10, 40, Channel::gaze), kIdleTag)));
  ASSERT_TRUE(source->push(movement_item(smile(60, 90, Channel::gaze), kIdleTag)));   // removed
  ASSERT_TRUE(source->push(movement_item(smile(70, 95, Channel::head), kIdleTag)));   // another channel: kept
  ASSERT_TRUE(source->push(movement_item(smile(80, 120, Channel::gaze), 5)));         // a request's: kept
  LiveItem cancel;
  cancel.kind = LiveItem::Kind::cancel;
  cancel.tag = kIdleTag;
  cancel.idle_channels = static_cast<std::uint8_t>(1u << index(Channel::gaze));
  cancel.cancel_from = 50;
  ASSERT_TRUE(source->push(cancel));
  std::vector<Tick> starts;
  for (const MovementSpec* m = source->peek_movement(); m != nullptr; m = source->peek_movement()) {
    starts.push_back(m->start);
    source->take_movement();
  }
  EXPECT_EQ(starts, (std::vector<Tick>{10, 70, 80}));
  EXPECT_EQ(source->counters().cancelled, 1u);
  EXPECT_EQ(source->taken_start(Channel::gaze), 80);  // published for the session's interrupts
  EXPECT_EQ(source->taken_start(Channel::emotion), -1);
}

TEST(LivePlanSource, DropsWhatIsTooLateAndCountsIt) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  HashSink sink;
  ASSERT_TRUE(ok(run_to_end(*engine, *source, 20, sink).status));  // head is now past tick 20
  EXPECT_EQ(source->head(), engine->next_head_tick() - 1);  // published at the last peek, before that step
  ASSERT_TRUE(source->push(movement_item(smile(5, 30), 1)));
  LiveItem seg;
  seg.kind = LiveItem::Kind::segment;
  seg.segment.start = 256 * 10;
  seg.segment.end = 256 * 12;
  seg.segment.viseme = Viseme::aa;
  ASSERT_TRUE(source->push(seg));
  const Tick ahead = engine->next_head_tick() + 5;
  ASSERT_TRUE(source->push(movement_item(smile(ahead, ahead + 30), 2)));
  const RunResult r = run_to_end(*engine, *source, 80, sink);
  EXPECT_TRUE(ok(r.status));
  EXPECT_EQ(source->counters().late_movements, 1u);
  EXPECT_EQ(source->counters().late_segments, 1u);
}

// A cancel drained with the engine's head past its tick may come after the
// engine took what it meant to remove: counted, so a live run knows its
// replay (whose head is at the cancel's tick) can differ.
TEST(LivePlanSource, CountsACancelThatArrivesPastItsTick) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  HashSink sink;
  ASSERT_TRUE(ok(run_to_end(*engine, *source, 20, sink).status));
  const Tick head = engine->next_head_tick();
  LiveItem cancel;
  cancel.kind = LiveItem::Kind::cancel;
  cancel.tag = 1;
  cancel.cancel_from = head;  // on time: nothing from head on can be taken yet
  ASSERT_TRUE(source->push(cancel));
  source->peek_movement();
  EXPECT_EQ(source->counters().late_cancels, 0u);
  cancel.cancel_from = head - 1;
  ASSERT_TRUE(source->push(cancel));
  source->peek_movement();
  EXPECT_EQ(source->counters().late_cancels, 1u);
}

// A movement that blocks nothing (a gaze turn: eye angles conflict with
// no parameter) is admitted behind the head, down to the next emitted tick,
// and shows from its start; a smile there needs the lookahead and is late.
TEST(LivePlanSource, AdmitsAMovementThatBlocksNothingBehindTheHead) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  HashSink sink;
  ASSERT_TRUE(ok(run_to_end(*engine, *source, 40, sink).status));
  const Tick start = engine->next_emit_tick() + 2;
  ASSERT_LT(start + 10, engine->next_head_tick());
  MovementSpec glance;
  glance.channel = Channel::gaze;
  glance.start = start;
  glance.end = start + 50;
  glance.onset = 3;
  glance.offset = 3;
  glance.target[static_cast<std::size_t>(Param::eye_yaw)] = 8000;
  EXPECT_TRUE(engine->late_admissible(glance));
  EXPECT_FALSE(engine->late_admissible(smile(start, start + 50)));
  ASSERT_TRUE(source->push(movement_item(glance, 1)));
  ASSERT_TRUE(source->push(movement_item(smile(start, start + 50), 2)));
  struct Probe final : hal::FrameSink {
    bool write(const Frame& f) override {
      if (f.tick == at) yaw = f.value[static_cast<std::size_t>(Param::eye_yaw)];
      return true;
    }
    Tick at = 0;
    q14_storage yaw = 0;
  } probe;
  probe.at = start + 5;
  ASSERT_TRUE(ok(run_to_end(*engine, *source, start + 20, probe).status));
  EXPECT_EQ(source->counters().late_movements, 1u);  // the smile
  EXPECT_GT(probe.yaw, 0);
}

// The same plan, all pushed before tick 0 or fed from arrays: the same frames.
TEST(LivePlanSource, GivesTheFramesOfTheSamePlanAsArrays) {
  const std::vector<MovementSpec> plan = {smile(0, 60), smile(5, 40, Channel::gaze), smile(30, 120), smile(90, 150)};
  auto a = std::make_unique<AppEngine>();
  auto b = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(a->configure(EngineConfig::at_rate(100))));
  ASSERT_TRUE(ok(b->configure(EngineConfig::at_rate(100))));
  ArrayPlanSource arrays(plan.data(), plan.size());
  HashSink sink_a;
  ASSERT_TRUE(ok(run_to_end(*a, arrays, 200, sink_a).status));

  auto live = std::make_unique<LivePlanSource>(*b);
  for (std::size_t i = plan.size(); i-- > 0;) ASSERT_TRUE(live->push(movement_item(plan[i], 1)));  // any order
  HashSink sink_b;
  // In pieces, as the session's replay drives it.
  ASSERT_TRUE(ok(run_to_end(*b, *live, 70, sink_b).status));
  ASSERT_TRUE(ok(run_to_end(*b, *live, 200, sink_b).status));
  EXPECT_EQ(sink_a.hasher.value(), sink_b.hasher.value());
}

}  // namespace
}  // namespace mien::firmware

namespace mien::firmware {
namespace {

// EngineCore::cut_speech's conditions, and the source moving a late cut on
// (a starved tick thread) instead of having the engine refuse it.
TEST(LivePlanSource, SpeechCutConditionsAndALateCut) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  HashSink sink;
  ASSERT_TRUE(ok(run_to_end(*engine, *source, 20, sink).status));  // emitted up to 20
  const Tick emit = engine->next_emit_tick();
  const auto window = static_cast<std::int32_t>(engine->lip_horizon());
  EXPECT_EQ(engine->cut_speech({emit - 1, 10, window + 1}), Status::late_movement);
  EXPECT_EQ(engine->cut_speech({emit, 10, window}), Status::late_movement);
  EXPECT_EQ(engine->cut_speech({emit, 0, window + 1}), Status::invalid_movement);
  EXPECT_EQ(engine->cut_speech({-1, 10, window + 1}), Status::invalid_movement);
  EXPECT_EQ(engine->cut_speech({emit, 10, window + 1}), Status::ok);
  LiveItem cut;
  cut.kind = LiveItem::Kind::cut;
  cut.tag = 1;
  cut.cut = {emit - 5, 10, window - 100};
  ASSERT_TRUE(source->push(cut));
  const SpeechCut* c = source->peek_cut();
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->from, emit);
  EXPECT_EQ(c->keep_from, window + 1);
  EXPECT_EQ(source->counters().late_cuts, 1u);
  EXPECT_TRUE(ok(run_to_end(*engine, *source, 40, sink).status));  // the feeder hands it over
  EXPECT_EQ(source->peek_cut(), nullptr);
}

// Speech placed from rest at the head, and in the same batch an interrupt's
// cut whose keep_from lies beyond it: the engine drops every segment before
// keep_from, held or to come, so the source removes the pending ones with
// the cut (counted as cancelled) instead of refusing them as late: after
// the cut they are no longer speech from rest.
TEST(LivePlanSource, ACutRemovesThePendingSegmentsItWouldDrop) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  HashSink sink;
  ASSERT_TRUE(ok(run_to_end(*engine, *source, 20, sink).status));
  const auto start = static_cast<std::int32_t>(engine->next_head_tick() * 256);
  for (int i = 0; i < 3; ++i) {
    LiveItem seg;
    seg.kind = LiveItem::Kind::segment;
    seg.tag = 1;
    seg.segment = {start + 1500 * i, start + 1500 * (i + 1), i == 1 ? Viseme::aa : Viseme::PP};
    ASSERT_TRUE(source->push(seg));
  }
  LiveItem cut;
  cut.kind = LiveItem::Kind::cut;
  cut.tag = 2;
  cut.cut = {engine->next_emit_tick(), 10, static_cast<std::int32_t>(engine->lip_horizon() + 256)};
  ASSERT_GT(cut.cut.keep_from, start + 3000);
  ASSERT_TRUE(source->push(cut));
  EXPECT_TRUE(ok(run_to_end(*engine, *source, 60, sink).status));
  EXPECT_EQ(source->counters().late_segments, 0u);
  EXPECT_EQ(source->counters().cancelled, 3u);
  EXPECT_EQ(source->pending_segments(), 0u);
}

}  // namespace
}  // namespace mien::firmware

namespace mien::firmware {
namespace {

// The session's thread, simulated: it queues a cut for the head being fed
// and a movement due there after the feeder has asked for the cut but
// before it asks for the items (the live source drains its queue at each
// peek). Both go in at this head: the cut is not held for the next, where
// it and the movement behind it would be late.
class CutMidAdmission final : public PlanSource {
 public:
  CutMidAdmission(LivePlanSource& inner, const EngineCore& engine) : inner_(&inner), engine_(&engine) {}
  const MovementSpec* peek_movement() override { return inner_->peek_movement(); }
  void take_movement() override { inner_->take_movement(); }
  const LipSegment* peek_segment() override {
    if (!pushed_ && engine_->next_head_tick() == kAt) {
      pushed_ = true;
      LiveItem cut;
      cut.kind = LiveItem::Kind::cut;
      cut.tag = 2;
      cut.cut = {kAt - engine_->lookahead_ticks(), 10, static_cast<std::int32_t>(engine_->lip_horizon() + 256)};
      EXPECT_TRUE(inner_->push(cut));
      EXPECT_TRUE(inner_->push(movement_item(smile(kAt, kAt + 30), 2)));
    }
    return inner_->peek_segment();
  }
  void take_segment() override { inner_->take_segment(); }
  const SpeechCut* peek_cut() override { return inner_->peek_cut(); }
  void take_cut() override { inner_->take_cut(); }
  static constexpr Tick kAt = 60;

 private:
  LivePlanSource* inner_;
  const EngineCore* engine_;
  bool pushed_ = false;
};

TEST(LivePlanSource, ACutQueuedDuringAdmissionGoesInAtThatHead) {
  auto engine = std::make_unique<AppEngine>();
  ASSERT_TRUE(ok(engine->configure(EngineConfig::at_rate(100))));
  auto source = std::make_unique<LivePlanSource>(*engine);
  CutMidAdmission session(*source, *engine);
  HashSink sink;
  ASSERT_TRUE(ok(run_to_end(*engine, session, 100, sink).status));
  EXPECT_EQ(source->counters().late_cuts, 0u);
  EXPECT_EQ(source->counters().late_movements, 0u);
  EXPECT_EQ(source->peek_cut(), nullptr);
}

}  // namespace
}  // namespace mien::firmware
