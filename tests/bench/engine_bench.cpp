// Engine cost per tick on the dense scenario (Google Benchmark, wall time).
// Instruction counts come from callgrind instead: see docs/performance.md.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "dense_plan.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"

namespace {

class CountSink final : public mien::hal::FrameSink {
 public:
  bool write(const mien::Frame& f) override {
    benchmark::DoNotOptimize(f.value[0]);
    return true;
  }
};

constexpr mien::Tick kTicks = 6000;  // 60 s at 100 Hz

// Plays the plan (and the lip segments) to the end once per iteration; the
// counter ns_per_tick is the wall time per tick.
void run_ticks(benchmark::State& state, const std::vector<mien::MovementSpec>& plan,
               const std::vector<mien::LipSegment>& segments) {
  auto engine = std::make_unique<mien::Engine<>>();
  CountSink sink;
  for (auto _ : state) {
    if (!mien::ok(engine->configure(mien::EngineConfig::at_rate(100)))) state.SkipWithError("configure");
    mien::firmware::ArrayPlanSource source(plan.data(), plan.size(), segments.data(), segments.size());
    const auto r = mien::firmware::run_to_end(*engine, source, kTicks - 1, sink);
    if (!mien::ok(r.status)) state.SkipWithError("run");
  }
  state.SetItemsProcessed(state.iterations() * kTicks);
  state.counters["ns_per_tick"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kTicks), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_EngineDenseTick(benchmark::State& state) { run_ticks(state, mien::bench::dense_plan(kTicks), {}); }
BENCHMARK(BM_EngineDenseTick)->Unit(benchmark::kMillisecond);

void BM_EngineDenseTickWithSpeech(benchmark::State& state) {
  run_ticks(state, mien::bench::dense_plan(kTicks), mien::bench::dense_speech(kTicks));
}
BENCHMARK(BM_EngineDenseTickWithSpeech)->Unit(benchmark::kMillisecond);

void BM_EngineDenseTickWithSpeechAndGenerators(benchmark::State& state) {
  run_ticks(state, mien::bench::dense_plan_with_generators(kTicks), mien::bench::dense_speech(kTicks));
}
BENCHMARK(BM_EngineDenseTickWithSpeechAndGenerators)->Unit(benchmark::kMillisecond);

}  // namespace

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  fprintf(stderr, "fatal: %s\n", what);
  abort();
}

BENCHMARK_MAIN();
