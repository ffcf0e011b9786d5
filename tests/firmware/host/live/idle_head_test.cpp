// The live idle life's head (idle_life.cpp, HeadDriftGenerator): a request's
// head movement made in the middle of the idle drift shows as soon as a
// look does (R + M ticks after it arrives: the frame ring and the
// hand-over; docs/live.md "Latency"), and the drift goes on after it.
// Stepped as `mien serve --replay` steps a session: the idle life planned
// whenever it is due, each line handled when the head reaches its tick.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/live_plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "mien/live/session.hpp"

namespace mien::live {
namespace {

using TestEngine = Engine<kDefaultSlotsPerChannel, firmware::kAppLookaheadCapacity, 4, firmware::kAppSegmentCapacity>;

struct Played {
  std::vector<Frame> frames;
  std::vector<Json> events;
};

// lines: (tick, request) in order, the idle life on (seed), replayed to `end`.
Played run(const std::vector<std::pair<Tick, std::string>>& lines, Tick end, std::uint64_t seed = 0, bool idle = true) {
  auto engine = std::make_unique<TestEngine>();
  SessionOptions o;
  o.engine.seed = seed;
  o.idle_life = idle;
  EXPECT_TRUE(ok(engine->configure(o.engine)));
  o.slots_per_channel = engine->slots_per_channel();
  o.lookahead_ticks = engine->lookahead_ticks();
  o.conflicting_params = engine->conflicting_params();
  auto source = std::make_unique<firmware::LivePlanSource>(*engine);
  Played r;
  const auto radius = static_cast<std::int32_t>(engine->lip_horizon() - lip_time(engine->next_head_tick()));
  Session session(o, radius, *source, [&](const Json& e, std::size_t) { r.events.push_back(e); });
  hal::MemoryFrameSink sink;
  const Tick lookahead = engine->lookahead_ticks();
  // To the frame `last_frame`, the idle life planned when due (at the
  // head + 1, as serve's placement would place it).
  const auto advance = [&](Tick last_frame) {
    while (engine->next_emit_tick() <= last_frame) {
      const Tick now = engine->next_emit_tick() + lookahead + 1;
      if (session.idle_due(now)) session.plan_idle(now);
      session.pump();
      const firmware::RunResult res = firmware::run_to_end(*engine, *source, engine->next_emit_tick(), sink);
      EXPECT_TRUE(ok(res.status)) << status_name(res.status);
      if (!ok(res.status)) return;
      session.shown(engine->next_emit_tick() - 1);
    }
  };
  for (const auto& [t, line] : lines) {
    advance(t - lookahead - 1);
    session.handle_line(line, [t = t] { return t; }, [t = t, d = o.output_delay_ticks()] { return t - d; });
  }
  advance(end);
  const firmware::LiveCounters c = source->counters();
  EXPECT_EQ(c.late_movements + c.late_segments + c.late_cancels + c.late_cuts, 0u);
  r.frames = std::move(sink.frames);
  return r;
}

q14 value(const Played& r, Tick k, Param p) { return r.frames[static_cast<std::size_t>(k)].value[static_cast<std::size_t>(p)]; }

// The first frame from `from` on where a head parameter differs from `base`'s by more than `by`.
Tick first_difference(const Played& a, const Played& base, Tick from, Tick to, q14 by) {
  for (Tick k = from; k < to; ++k)
    for (const Param p : {Param::head_pitch, Param::head_yaw, Param::head_roll})
      if (std::abs(value(a, k, p) - value(base, k, p)) > by) return k;
  return -1;
}

const std::string kNod = R"({"type":"markup","id":"n","markup":"<HEAD type=\"nod\" time=\"0\" duration=\"0.5\"/>"})";

// The fraction of frames in [from, to) where no head parameter moved.
double still_share(const Played& r, Tick from, Tick to) {
  Tick still = 0;
  for (Tick k = from; k < to; ++k) {
    bool moved = false;
    for (const Param p : {Param::head_pitch, Param::head_yaw, Param::head_roll}) moved = moved || value(r, k, p) != value(r, k - 1, p);
    still += moved ? 0 : 1;
  }
  return static_cast<double>(still) / static_cast<double>(to - from);
}

// A nod (0.5 s, down 0.25: -4096 Q14) at five points of a seed's drift,
// each inside a drift piece (their onsets and offsets are tens of seconds:
// docs/generators.md): it shows a tick after it would from rest (the
// bridge), as deep as from rest (was: 0.005 to 0.05 deep, its fall paced
// by the piece's offset), no head step above the nod's own 0.021 by more
// than the drift's, and the drift goes on after it (was: still for up to 15 s).
TEST(IdleHead, ANodInTheDriftShowsAtOnceAndTheDriftGoesOn) {
  constexpr Tick kEnd = 2500, kDelay = 33;  // the tick the output shows when a line arrives: placed - (L + R + M)
  const Played alone = run({{700, kNod}}, 900, 0, false);
  const Tick from_rest = first_difference(alone, run({}, 900, 0, false), 0, 900, 0) - (700 - kDelay);
  EXPECT_EQ(from_rest, 4);
  q14 nod_step = 0;
  for (Tick k = 1; k < 900; ++k) nod_step = std::max<q14>(nod_step, std::abs(value(alone, k, Param::head_pitch) - value(alone, k - 1, Param::head_pitch)));  // R + M = 3 after it arrives, plus the tick a rise from rest starts at 0
  int early = 0;
  Tick worst_latency = 0;
  q14 shallowest = -kOne, worst_step = 0;
  double worst_still = 0, mean_still = 0;
  for (const std::uint64_t seed : {0u, 1u}) {
    const Played base = run({}, kEnd, seed);
    for (const Tick at : {700, 1000, 1234, 1500, 1777}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", nod at tick " + std::to_string(at));
      const Played r = run({{at, kNod}}, kEnd, seed);
      const Tick arrived = at - kDelay;
      const Tick first = first_difference(r, base, 0, kEnd, 16);
      // Placed at now − L (a look's placement) unless an idle piece the
      // engine may hold already starts there: then just after it.
      Tick accepted = -1;
      for (const Json& e : r.events)
        if (e["event"] == "accepted" && e.value("id", Json()) == "n") accepted = e["tick"].get<Tick>();
      EXPECT_GE(accepted, at - 30);
      EXPECT_LE(accepted, at);
      early += accepted == at - 30 ? 1 : 0;
      EXPECT_GE(first, accepted);
      EXPECT_LE(first, accepted + from_rest - 3 + 1);  // a tick after a nod from rest: the bridge's
      worst_latency = std::max(worst_latency, accepted == at - 30 ? first - arrived : 0);
      q14 deepest = 0, step = 0;
      for (Tick k = arrived; k < arrived + 80; ++k)
        deepest = std::min<q14>(deepest, value(r, k, Param::head_pitch) - value(base, k, Param::head_pitch));
      for (Tick k = arrived; k < kEnd; ++k)
        for (const Param p : {Param::head_pitch, Param::head_yaw, Param::head_roll})
          step = std::max<q14>(step, std::abs(value(r, k, p) - value(r, k - 1, p)));
      EXPECT_LE(deepest, -3277);       // 0.2 below the drift
      EXPECT_LE(step, nod_step + 82);  // the nod's own, plus 0.005
      const double still = still_share(r, arrived + 100, arrived + 600);  // the 5 s after it
      EXPECT_LT(still, 0.5);
      shallowest = std::max(shallowest, deepest);
      worst_step = std::max(worst_step, step);
      worst_still = std::max(worst_still, still);
      mean_still += still / 10;
      bool ended = false;
      for (const Json& e : r.events) {
        EXPECT_NE(e["event"], "error") << e.dump();
        ended = ended || (e["event"] == "ended" && e.value("id", Json()) == "n");
      }
      EXPECT_TRUE(ended);
    }
  }
  EXPECT_GE(early, 8);
  std::printf("10 nods in the drift: %d placed at now - L, first frame changed %d ticks after arrival at worst (from rest: %d); "
              "shallowest %.3f below the drift; largest head step %.4f (the nod alone %.4f); still %.0f %% of the 5 s after "
              "(worst %.0f %%)\n",
              early, worst_latency, from_rest, shallowest / 16384.0, worst_step / 16384.0, nod_step / 16384.0,
              100 * mean_still, 100 * worst_still);
}


// Requests on the head one after another in the drift (a nod, a second one
// during the first's return to the drift, a third, an interrupt during
// it): each accepted, none late, no head step above a nod's own by more
// than 0.01, and the head drifting again after the interrupt. (A look
// holds the head by its share until the next look: no drift meanwhile.)
TEST(IdleHead, RequestsOneAfterAnotherInTheDrift) {
  constexpr Tick kEnd = 3500;
  const std::string nod2 = R"({"type":"markup","id":"n2","markup":"<HEAD type=\"nod\" time=\"0\" duration=\"0.5\"/>"})";
  const Played r = run({{1000, kNod}, {1090, nod2}, {1300, R"({"type":"markup","markup":"<HEAD type=\"nod\" time=\"0.2\" duration=\"0.6\"/>"})"},
                        {1330, R"({"type":"interrupt","id":"i"})"}},
                       kEnd);
  int accepted = 0;
  for (const Json& e : r.events) {
    EXPECT_NE(e["event"], "error") << e.dump();
    accepted += e["event"] == "accepted" ? 1 : 0;
  }
  EXPECT_EQ(accepted, 4);
  q14 step = 0;
  for (Tick k = 900; k < kEnd; ++k)
    for (const Param p : {Param::head_pitch, Param::head_yaw, Param::head_roll})
      step = std::max<q14>(step, std::abs(value(r, k, p) - value(r, k - 1, p)));
  EXPECT_LE(step, 347 + 164);
  EXPECT_LT(still_share(r, 2700, kEnd), 0.3);
}

}  // namespace
}  // namespace mien::live
