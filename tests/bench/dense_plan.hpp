// The dense benchmark scenario: all 40 parameters active in all 6 channels,
// each channel a chain of overlapping movements (a new one every 0.4 s, each
// 1 s long, so every tick is in a transition, an apex or a release), and the
// default conflict table blocking lower channels so Ψ← and Ψ→ are live.
#pragma once
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "mien/engine/engine.hpp"
#include "mien/engine/generators.hpp"
#include "mien/engine/rng.hpp"

namespace mien::bench {

inline std::vector<MovementSpec> dense_plan(Tick ticks, std::uint64_t seed = 1) {
  Pcg32 rng(seed);
  std::vector<MovementSpec> plan;
  for (Tick start = 0; start < ticks; start += 40) {
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      MovementSpec m;
      m.channel = static_cast<Channel>(c);
      m.start = start + static_cast<Tick>(c);  // staggered across channels
      m.end = m.start + 100;
      m.onset = 20 + static_cast<Tick>(rng.below(20));
      m.offset = 20 + static_cast<Tick>(rng.below(30));
      for (std::size_t p = 0; p < kParamCount; ++p) {
        const auto v = static_cast<std::int32_t>(1000 + rng.below(kOne - 1000));
        m.target[p] = static_cast<q14_storage>(is_signed(p) && (rng.next() & 1u) ? -v : v);
      }
      plan.push_back(m);
    }
  }
  return plan;  // sorted by start: channels are staggered within a round
}

// Continuous speech over the same ticks: one utterance of pseudo-random
// visemes, 50–130 ms each (12 phonemes a second), sub-tick boundaries.
inline std::vector<LipSegment> dense_speech(Tick ticks, std::uint64_t seed = 1) {
  Pcg32 rng(seed);
  std::vector<LipSegment> segments;
  for (std::int32_t t = 0; t < ticks * 256;) {
    LipSegment s;
    s.start = t;
    s.end = t + static_cast<std::int32_t>(5 * 256 + rng.below(8 * 256));
    s.viseme = static_cast<Viseme>(rng.below(kVisemeCount));
    s.reduced = rng.below(5) == 0;
    segments.push_back(s);
    t = s.end;
  }
  return segments;
}

// The generators' movements (blinks on the manipulator channel, idle gaze,
// head drift) of a face speaking all along, up to tick end, appended.
inline void add_generated(std::vector<MovementSpec>& plan, Tick end, std::uint64_t seed) {
  class Speaking final : public PlanContext {
   public:
    bool speaking(Tick) const override { return true; }
  };
  static const Speaking context;
  GeneratorConfig config;
  config.seed = seed;
  config.end = end;
  Generators generators;
  generators.configure(config, context);
  for (MovementSpec m; generators.next(m);) plan.push_back(m);
}

// The engine configuration the benches measure: mien's defaults at 100 Hz,
// with the conflict resolution MIEN_BENCH_RESOLUTION names ("graded" or
// "paper"; otherwise the default, paper), and the reflex if MIEN_BENCH_VOR=1.
inline EngineConfig bench_config() {
  EngineConfig c = EngineConfig::at_rate(100);
  const char* r = std::getenv("MIEN_BENCH_RESOLUTION");
  if (r != nullptr && std::string(r) == "graded") c.resolution = Resolution::graded;
  if (r != nullptr && std::string(r) == "paper") c.resolution = Resolution::paper;
  const char* v = std::getenv("MIEN_BENCH_VOR");  // "1": the eyes' counter-rotation each tick
  c.vor = v != nullptr && std::string(v) == "1";
  return c;
}

inline bool generator_channel(Channel c) { return c == Channel::manipulator || c == Channel::gaze || c == Channel::head; }

inline void sort_by_start(std::vector<MovementSpec>& plan) {
  std::stable_sort(plan.begin(), plan.end(), [](const MovementSpec& a, const MovementSpec& b) { return a.start < b.start; });
}

// With the generators on: their three channels carry the generated
// movements, the other three the dense chains above.
inline std::vector<MovementSpec> dense_plan_with_generators(Tick ticks, std::uint64_t seed = 1) {
  std::vector<MovementSpec> plan;
  for (const MovementSpec& m : dense_plan(ticks, seed))
    if (!generator_channel(m.channel)) plan.push_back(m);
  add_generated(plan, ticks, seed);
  sort_by_start(plan);
  return plan;
}

}  // namespace mien::bench
