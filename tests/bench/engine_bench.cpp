// Engine cost per tick on the dense scenario (Google Benchmark, wall time).
// Instruction counts come from callgrind instead: see docs/performance.md.
#include <benchmark/benchmark.h>

#include <memory>

#include "dense_plan.hpp"
#include "mien/firmware/loop/plan_source.hpp"
#include "mien/firmware/loop/tick_loop.hpp"

namespace {

class CountSink final : public mien::hal::FrameSink {
 public:
  bool write(const mien::Frame& f) override {
    benchmark::DoNotOptimize(f.value[0]);
    return true;
  }
};

void BM_EngineDenseTick(benchmark::State& state) {
  const mien::Tick ticks = 6000;  // 60 s at 100 Hz
  const auto plan = mien::bench::dense_plan(ticks);
  auto engine = std::make_unique<mien::Engine<>>();
  CountSink sink;
  for (auto _ : state) {
    if (!mien::ok(engine->configure(mien::EngineConfig::at_rate(100)))) state.SkipWithError("configure");
    mien::firmware::ArrayPlanSource source(plan.data(), plan.size());
    const auto r = mien::firmware::run_to_end(*engine, source, ticks - 1, sink);
    if (!mien::ok(r.status)) state.SkipWithError("run");
  }
  state.SetItemsProcessed(state.iterations() * ticks);
  state.counters["ns_per_tick"] =
      benchmark::Counter(static_cast<double>(state.iterations() * ticks), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EngineDenseTick)->Unit(benchmark::kMillisecond);

void BM_EngineDenseTickWithSpeech(benchmark::State& state) {
  const mien::Tick ticks = 6000;
  const auto plan = mien::bench::dense_plan(ticks);
  const auto segments = mien::bench::dense_speech(ticks);
  auto engine = std::make_unique<mien::Engine<>>();
  CountSink sink;
  for (auto _ : state) {
    if (!mien::ok(engine->configure(mien::EngineConfig::at_rate(100)))) state.SkipWithError("configure");
    mien::firmware::ArrayPlanSource source(plan.data(), plan.size(), segments.data(), segments.size());
    const auto r = mien::firmware::run_to_end(*engine, source, ticks - 1, sink);
    if (!mien::ok(r.status)) state.SkipWithError("run");
  }
  state.SetItemsProcessed(state.iterations() * ticks);
  state.counters["ns_per_tick"] =
      benchmark::Counter(static_cast<double>(state.iterations() * ticks), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EngineDenseTickWithSpeech)->Unit(benchmark::kMillisecond);

void BM_EngineDenseTickWithSpeechAndGenerators(benchmark::State& state) {
  const mien::Tick ticks = 6000;
  const auto plan = mien::bench::dense_plan_with_generators(ticks);
  const auto segments = mien::bench::dense_speech(ticks);
  auto engine = std::make_unique<mien::Engine<>>();
  CountSink sink;
  for (auto _ : state) {
    if (!mien::ok(engine->configure(mien::EngineConfig::at_rate(100)))) state.SkipWithError("configure");
    mien::firmware::ArrayPlanSource source(plan.data(), plan.size(), segments.data(), segments.size());
    const auto r = mien::firmware::run_to_end(*engine, source, ticks - 1, sink);
    if (!mien::ok(r.status)) state.SkipWithError("run");
  }
  state.SetItemsProcessed(state.iterations() * ticks);
  state.counters["ns_per_tick"] =
      benchmark::Counter(static_cast<double>(state.iterations() * ticks), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EngineDenseTickWithSpeechAndGenerators)->Unit(benchmark::kMillisecond);

}  // namespace

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  fprintf(stderr, "fatal: %s\n", what);
  abort();
}

BENCHMARK_MAIN();
