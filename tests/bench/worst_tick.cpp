// The worst tick: adversarial scenarios searched for the most expensive
// single tick (the budget in docs/performance.md), on the application's engine (firmware::AppEngine:
// 128 phoneme segments, the capacity the densest speech needs).
//
// Each scenario is a plan made to cost: every channel a chain of movements
// over all 40 parameters, as close together as the 5 slots per channel
// allow (every slot of every channel held); continuous speech of phones as
// short as the segment capacity allows; the generators (blinks, saccades,
// head drift) on their channels; and conflicts either the default table or
// every pair of muscles. The "shortest that fits" is found by rehearsing
// (EngineCore::rehearse_step, the front-end's own admission check): the
// densest plan the engine's limits accept, not one it would refuse.
// Hand-made extremes first, then seeded random plans between them.
//
// One tick = Feeder::admit + EngineCore::step (one frame emitted) +
// popping that frame, inside mien_worst_tick_one(). Two ways to measure:
//  * natively: ns per tick, the median over RUNS repetitions of each tick,
//    then the average and the largest of those medians;
//  * under callgrind (valgrind --tool=callgrind --collect-atstart=no
//    --toggle-collect=mien_worst_tick_one): the program dumps the counters
//    after every measured tick (client requests: zero before, dump after),
//    labelled "SCENARIO TICK";
//    tests/bench/worst_tick.py reads the dumps: exact instruction counts
//    per tick, the same on every run.
//
// Usage: mien_worst_tick [RUNS [RANDOM_PLANS]]   (default 7 runs, 12 plans)
#include <valgrind/callgrind.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "dense_plan.hpp"
#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/feeder.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"

namespace {

using mien::Tick;
using Engine = mien::firmware::AppEngine;

constexpr Tick kWarmup = 100;    // ticks before measuring: every chain under way
constexpr Tick kMeasured = 400;  // ticks measured per scenario (4 s at 100 Hz)
constexpr Tick kPlanTicks = kWarmup + kMeasured + 200;

// Every pair of the 19 Table 1 muscles: every activation blocks every other
// muscle in the channels below ("conflicts everywhere").
struct AllPairs {
  std::array<mien::MusclePair, 19 * 18 / 2> pairs{};
  AllPairs() {
    std::size_t n = 0;
    for (std::uint8_t a = 1; a <= 19; ++a)
      for (std::uint8_t b = static_cast<std::uint8_t>(a + 1); b <= 19; ++b) pairs[n++] = {a, b};
  }
};
const AllPairs kAllPairs;

struct Recipe {
  std::string name;
  std::uint64_t seed = 1;
  Tick gap = 0;             // ticks between movement starts per channel; 0: the smallest that fits
  Tick length = 100;        // each movement's duration, ticks
  bool random_timing = false;  // onsets/offsets drawn (steps included) instead of 20–50 ticks
  bool speech = true;
  std::int32_t phone_q8 = 0;   // phone length, Q8 ticks; 0: the shortest that fits; -1: dense_speech (50–130 ms)
  bool random_phones = false;  // lengths drawn between phone_q8 and 130 ms
  bool generators = false;     // blinks, gaze and head channels from the generators
  bool all_conflicts = false;
};

struct Plan {
  mien::EngineConfig config;
  std::vector<mien::MovementSpec> movements;
  std::vector<mien::LipSegment> segments;
};

std::vector<mien::MovementSpec> chains(const Recipe& r, Tick gap, bool skip_generator_channels) {
  mien::Pcg32 rng(r.seed);
  std::vector<mien::MovementSpec> out;
  for (Tick start = 0; start < kPlanTicks; start += gap) {
    for (std::size_t c = 0; c < mien::kChannelCount; ++c) {
      const auto ch = static_cast<mien::Channel>(c);
      if (skip_generator_channels && mien::bench::generator_channel(ch)) continue;
      mien::MovementSpec m;
      m.channel = ch;
      m.start = start + static_cast<Tick>(c % static_cast<std::size_t>(gap));
      m.end = m.start + r.length;
      if (r.random_timing) {
        m.onset = static_cast<Tick>(rng.below(static_cast<std::uint32_t>(r.length / 2)));
        m.offset = static_cast<Tick>(rng.below(static_cast<std::uint32_t>(r.length / 2)));
      } else {
        m.onset = 20 + static_cast<Tick>(rng.below(20));
        m.offset = 20 + static_cast<Tick>(rng.below(30));
      }
      for (std::size_t p = 0; p < mien::kParamCount; ++p) {
        const auto v = static_cast<std::int32_t>(1000 + rng.below(mien::kOne - 1000));
        m.target[p] = static_cast<mien::q14_storage>(mien::is_signed(p) && (rng.next() & 1u) ? -v : v);
      }
      out.push_back(m);
    }
  }
  return out;
}

std::vector<mien::LipSegment> phones(const Recipe& r, std::int32_t shortest_q8) {
  if (r.phone_q8 < 0) return mien::bench::dense_speech(kPlanTicks, r.seed);
  mien::Pcg32 rng(r.seed + 7);
  const std::int32_t longest_q8 = 13 * 256;  // 130 ms at 100 Hz
  std::vector<mien::LipSegment> out;
  for (std::int32_t t = 0; t < kPlanTicks * 256;) {
    mien::LipSegment s;
    s.start = t;
    const std::int32_t span = longest_q8 > shortest_q8 ? longest_q8 - shortest_q8 : 1;
    s.end = t + (r.random_phones ? shortest_q8 + static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(span)))
                                 : shortest_q8);
    s.viseme = static_cast<mien::Viseme>(rng.below(mien::kVisemeCount));
    s.reduced = rng.below(5) == 0;
    out.push_back(s);
    t = s.end;
  }
  return out;
}

Plan build(const Recipe& r, Tick gap, std::int32_t phone_q8) {
  Plan plan;
  plan.config = mien::bench::bench_config();
  if (r.all_conflicts) plan.config.conflicts = {kAllPairs.pairs.data(), kAllPairs.pairs.size()};
  plan.movements = chains(r, gap, r.generators);
  if (r.generators) mien::bench::add_generated(plan.movements, kPlanTicks, r.seed);
  mien::bench::sort_by_start(plan.movements);
  if (r.speech) plan.segments = phones(r, phone_q8);
  return plan;
}

// Whether the engine admits the whole plan (the front-end's rehearsal).
bool fits(const Plan& plan, Engine& engine) {
  if (!mien::ok(engine.configure(plan.config))) return false;
  mien::firmware::ArrayPlanSource source(plan.movements.data(), plan.movements.size(), plan.segments.data(),
                                         plan.segments.size());
  return mien::ok(mien::firmware::rehearse(engine, source, kPlanTicks - 1).status);
}

// The smallest value in [lo, hi] for which ok(value) holds (ok monotone).
template <typename Ok>
std::int32_t smallest(std::int32_t lo, std::int32_t hi, Ok ok) {
  while (lo < hi) {
    const std::int32_t mid = lo + (hi - lo) / 2;
    if (ok(mid)) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

Plan densest(const Recipe& r, Engine& engine) {
  const Tick gap = r.gap > 0 ? r.gap : smallest(1, 40, [&](std::int32_t g) { return fits(build(r, g, 13 * 256), engine); });
  const std::int32_t phone = r.phone_q8 != 0 || !r.speech ? r.phone_q8
                                             : smallest(1, 13 * 256, [&](std::int32_t q8) { return fits(build(r, gap, q8), engine); });
  Plan plan = build(r, gap, phone);
  char phones_text[64] = "no speech";
  if (r.speech && r.phone_q8 < 0) std::snprintf(phones_text, sizeof phones_text, "%zu phones of 50-130 ms", plan.segments.size());
  else if (r.speech)
    std::snprintf(phones_text, sizeof phones_text, "%zu phones of %s%.2f ms", plan.segments.size(),
                  r.random_phones ? "at least " : "", phone * 10.0 / 256);
  std::printf("plan %s: movements every %d ticks per channel, %zu movements, %s%s%s\n", r.name.c_str(), gap,
              plan.movements.size(), phones_text, r.generators ? ", generators" : "",
              r.all_conflicts ? ", all muscle pairs conflict" : "");
  if (!fits(plan, engine)) {
    std::fprintf(stderr, "plan %s does not fit the engine\n", r.name.c_str());
    std::exit(1);
  }
  return plan;
}

}  // namespace

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "fatal: %s\n", what);
  std::abort();
}

// One tick; the function callgrind's --toggle-collect names.
extern "C" __attribute__((noinline)) bool mien_worst_tick_one(mien::firmware::Feeder* feeder, mien::EngineCore* engine,
                                                              mien::Frame* frame) {
  if (!mien::ok(feeder->admit(*engine).status)) return false;
  if (!mien::ok(engine->step())) return false;
  return engine->frames().pop(*frame);
}

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 7;
  const int random_plans = argc > 2 ? std::atoi(argv[2]) : 12;
  const bool callgrind = RUNNING_ON_VALGRIND != 0;

  std::vector<Recipe> recipes;
  {
    Recipe r;
    r.name = "dense";  // tests/bench/dense_plan.hpp: every 40 ticks
    r.gap = 40;
    r.speech = false;
    recipes.push_back(r);
    r.name = "dense+speech";
    r.speech = true;
    r.phone_q8 = -1;
    recipes.push_back(r);
    r.name = "dense+speech+generators";
    r.generators = true;
    recipes.push_back(r);
    r = Recipe{};
    r.name = "all-slots+shortest-phones";
    recipes.push_back(r);
    r.name = "all-slots+shortest-phones+generators";
    r.generators = true;
    recipes.push_back(r);
    r.name = "all-slots+shortest-phones+all-conflicts";
    r.generators = false;
    r.all_conflicts = true;
    recipes.push_back(r);
    // espeak-ng's fastest speech (450 words a minute: about 30 segments a
    // second, firmware/app_engine.hpp) instead of the capacity's limit.
    r.name = "all-slots+450wpm-phones+generators";
    r.phone_q8 = 33 * 256 / 10;  // 33 ms at 100 Hz
    r.generators = true;
    r.all_conflicts = false;
    recipes.push_back(r);
  }
  mien::Pcg32 pick(2026);
  for (int i = 0; i < random_plans; ++i) {
    Recipe r;
    r.name = "random-" + std::to_string(i);
    r.seed = 100 + static_cast<std::uint64_t>(i);
    r.length = 60 + static_cast<Tick>(pick.below(120));
    r.random_timing = true;
    r.random_phones = pick.below(2) == 0;
    r.generators = pick.below(2) == 0;
    r.all_conflicts = pick.below(2) == 0;
    recipes.push_back(r);
  }

  auto engine = std::make_unique<Engine>();
  for (const Recipe& r : recipes) {
    const Plan plan = densest(r, *engine);
    std::vector<std::vector<double>> ns(static_cast<std::size_t>(kMeasured));
    for (int run = 0; run < (callgrind ? 1 : runs); ++run) {
      if (!mien::ok(engine->configure(plan.config))) return 1;
      mien::firmware::ArrayPlanSource source(plan.movements.data(), plan.movements.size(), plan.segments.data(),
                                             plan.segments.size());
      mien::firmware::Feeder feeder(source);
      mien::Frame frame;
      const Tick first = engine->lookahead_ticks() + kWarmup;  // the step that emits tick kWarmup
      for (Tick step = 0; step < first + kMeasured; ++step) {
        const bool measured = step >= first;
        if (callgrind && measured) CALLGRIND_ZERO_STATS;  // drop the unmeasured ticks before it
        const auto t0 = std::chrono::steady_clock::now();
        const bool stepped = mien_worst_tick_one(&feeder, engine.get(), &frame);
        const auto t1 = std::chrono::steady_clock::now();
        if (callgrind && measured) {
          const std::string label = r.name + " " + std::to_string(frame.tick);
          CALLGRIND_DUMP_STATS_AT(label.c_str());
        }
        if (!stepped && step >= engine->lookahead_ticks()) {
          std::fprintf(stderr, "%s: step %d failed\n", r.name.c_str(), step);
          return 1;
        }
        if (measured) ns[static_cast<std::size_t>(step - first)].push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
      }
    }
    if (callgrind) continue;
    double sum = 0, worst = 0;
    Tick worst_tick = 0;
    for (std::size_t i = 0; i < ns.size(); ++i) {
      auto& v = ns[i];
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      const double median = v[v.size() / 2];
      sum += median;
      if (median > worst) {
        worst = median;
        worst_tick = kWarmup + static_cast<Tick>(i);
      }
    }
    const double average = sum / static_cast<double>(ns.size());
    std::printf("ns %s: average %.0f, worst %.0f at tick %d (%.2f x average), medians of %d runs\n", r.name.c_str(),
                average, worst, worst_tick, worst / average, runs);
  }
  return 0;
}
