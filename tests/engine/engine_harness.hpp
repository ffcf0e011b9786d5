// Test helpers: build plans in seconds, run the engine, collect frames.
#pragma once
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

#include "mien/engine/engine.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/memory_frame_sink.hpp"

namespace mien::testing {

// run_to_end over arrays (movements sorted by start, segments in time order).
inline firmware::RunResult run_arrays(EngineCore& engine, const std::vector<MovementSpec>& plan,
                                      const std::vector<LipSegment>& segments, Tick last_tick, hal::FrameSink& sink) {
  firmware::ArrayPlanSource source(plan.data(), plan.size(), segments.data(), segments.size());
  return firmware::run_to_end(engine, source, last_tick, sink);
}

inline q14_storage q(double v) { return static_cast<q14_storage>(std::lround(v * kOne)); }

// A movement in seconds at the given rate.
inline MovementSpec movement(Channel c, double time, double duration, double onset, double offset,
                             std::initializer_list<std::pair<Param, double>> targets, int hz = 100) {
  MovementSpec m;
  m.channel = c;
  m.start = static_cast<Tick>(std::lround(time * hz));
  m.end = static_cast<Tick>(std::lround((time + duration) * hz));
  m.onset = static_cast<Tick>(std::lround(onset * hz));
  m.offset = static_cast<Tick>(std::lround(offset * hz));
  for (const auto& [p, v] : targets) m.target[index(p)] = q(v);
  return m;
}

inline void sort_plan(std::vector<MovementSpec>& plan) {
  std::stable_sort(plan.begin(), plan.end(), [](const MovementSpec& a, const MovementSpec& b) { return a.start < b.start; });
}

inline Tick last_tick_of(const std::vector<MovementSpec>& plan) {
  Tick t = 0;
  for (const auto& m : plan) t = std::max(t, m.end);
  return t;
}

using CollectSink = hal::MemoryFrameSink;

struct EngineRun {
  firmware::RunResult result;
  std::vector<Frame> frames;
};

template <typename E = Engine<>>
EngineRun run_engine(const EngineConfig& config, std::vector<MovementSpec> plan, Tick last_tick = -1) {
  sort_plan(plan);
  if (last_tick < 0) last_tick = last_tick_of(plan);
  auto engine = std::make_unique<E>();
  EngineRun run;
  if (!ok(engine->configure(config))) {
    run.result.status = Status::invalid_config;
    return run;
  }
  CollectSink sink;
  run.result = run_arrays(*engine, plan, {}, last_tick, sink);
  run.frames = std::move(sink.frames);
  return run;
}

}  // namespace mien::testing
