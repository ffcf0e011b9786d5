// Shared by the generator tests (tests/engine/generators_*_test.cpp): a
// plan context, the generators run over it, and the engine's frames of a
// plan.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <memory>
#include <vector>

#include "engine_harness.hpp"
#include "mien/engine/generators.hpp"
#include "mien/firmware/app_engine.hpp"

namespace mien::gentest {

// A plan context: speaking over given tick ranges, scripted movements per channel.
class FakeContext final : public PlanContext {
 public:
  std::vector<HeadNod> nods;  // by start
  bool next_nod(Tick t, HeadNod& out) const override {
    for (const HeadNod& n : nods)
      if (n.start >= t) {
        out = n;
        return true;
      }
    return false;
  }
  std::vector<std::pair<Tick, Tick>> speech;
  std::vector<MovementSpec> scripted;  // sorted by start
  bool speaking(Tick t) const override {
    return std::any_of(speech.begin(), speech.end(), [&](const auto& s) { return s.first <= t && t < s.second; });
  }
  bool next_scripted(Channel c, Tick t, Tick& start, Tick& end) const override {
    for (const auto& m : scripted)
      if (m.channel == c && m.end > t) {
        start = m.start;
        end = m.end;
        return true;
      }
    return false;
  }
  std::vector<Frame> head;  // the head's frames, for the eyes' counter-rotation (empty: not known)
  bool head_at(Tick t, std::int16_t* out) const override {
    if (head.empty()) return false;
    const Frame& f = head[static_cast<std::size_t>(std::min<Tick>(t, static_cast<Tick>(head.size()) - 1))];
    out[0] = f.value[index(Param::head_pitch)];
    out[1] = f.value[index(Param::head_yaw)];
    out[2] = f.value[index(Param::head_roll)];
    return true;
  }
};

inline std::vector<MovementSpec> generate(const FakeContext& ctx, Tick end, std::uint64_t seed, bool blinks = true,
                                   bool idle = true, std::uint16_t hz = 100, bool vor = false) {
  GeneratorConfig cfg;
  cfg.vor = vor;
  cfg.blinks = blinks;
  cfg.idle_motion = idle;
  cfg.seed = seed;
  cfg.tick_hz = hz;
  cfg.end = end;
  cfg.lookahead = hz * 3 / 10;  // the default Dmin− (300 ms)
  auto g = std::make_unique<Generators>();
  g->configure(cfg, ctx);
  std::vector<MovementSpec> out;
  for (MovementSpec m; g->next(m);) out.push_back(m);
  return out;
}

inline std::vector<MovementSpec> on(const std::vector<MovementSpec>& v, Channel c) {
  std::vector<MovementSpec> out;
  std::copy_if(v.begin(), v.end(), std::back_inserter(out), [&](const MovementSpec& m) { return m.channel == c; });
  return out;
}

// The channel's curve for a plan of one channel's movements.
inline std::vector<Frame> frames_of(const std::vector<MovementSpec>& plan, Tick last, std::uint16_t hz = 100) {
  const auto run = testing::run_engine<firmware::AppEngine>(EngineConfig::at_rate(hz), plan, last);  // Dmin at 1000 Hz
  EXPECT_EQ(run.result.status, Status::ok);
  if (run.frames.size() != static_cast<std::size_t>(last) + 1) ADD_FAILURE() << "frames missing";
  return run.frames;
}

// Ticks from `from` until parameter p is within `tolerance` (Q14) of `target`.
inline Tick reached_after(const std::vector<Frame>& f, Tick from, Param p, std::int32_t target, std::int32_t tolerance = 2) {
  for (Tick t = from; t < static_cast<Tick>(f.size()); ++t)
    if (std::abs(f[static_cast<std::size_t>(t)].value[index(p)] - target) <= tolerance) return t - from;
  return -1;
}

// The head's motion over frames: its largest step of a head parameter (in
// units of full scale, 1 = 16384 Q14) and the share of frames whose head
// moved by at most 1 Q14 step on every axis (still).
struct HeadMotion {
  double biggest = 0;
  double still_share = 0;
};
inline HeadMotion head_motion(const std::vector<Frame>& f) {
  HeadMotion m;
  std::size_t still = 0;
  for (std::size_t k = 1; k < f.size(); ++k) {
    int moving = 0;
    for (Param p : {Param::head_pitch, Param::head_yaw, Param::head_roll}) {
      const int d = std::abs(f[k].value[index(p)] - f[k - 1].value[index(p)]);
      m.biggest = std::max(m.biggest, d / 16384.0);
      moving = std::max(moving, d);
    }
    still += moving <= 1;
  }
  if (f.size() > 1) m.still_share = static_cast<double>(still) / static_cast<double>(f.size() - 1);
  return m;
}

}  // namespace mien::gentest
