// Runs N ticks of the dense scenario inside mien_bench_run_ticks, so that
// `valgrind --tool=callgrind --toggle-collect=mien_bench_run_ticks` counts
// exactly the tick loop (feeding, step, draining the ring), not setup.
// Usage: mien_callgrind_ticks [TICKS [speech|speech+generators]]   (default 3000, no speech)
// (speech+generators: dense_plan_with_generators and the same speech)
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "dense_plan.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"

namespace {
class SumSink final : public mien::hal::FrameSink {
 public:
  bool write(const mien::Frame& f) override {
    for (const auto v : f.value) sum += v;
    return true;
  }
  long sum = 0;
};
}  // namespace

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "fatal: %s\n", what);
  std::abort();
}

extern "C" __attribute__((noinline)) mien::firmware::RunResult mien_bench_run_ticks(
    mien::EngineCore& engine, mien::firmware::PlanSource* plan, mien::Tick last, mien::hal::FrameSink* sink) {
  return mien::firmware::run_to_end(engine, *plan, last, *sink);
}

int main(int argc, char** argv) {
  const mien::Tick ticks = argc > 1 ? std::atoi(argv[1]) : 3000;
  const std::string mode = argc > 2 ? argv[2] : "";
  const bool speech = mode == "speech" || mode == "speech+generators";
  const auto plan = mode == "speech+generators" ? mien::bench::dense_plan_with_generators(ticks + 200)
                                                : mien::bench::dense_plan(ticks + 200);
  const auto segments = speech ? mien::bench::dense_speech(ticks + 200) : std::vector<mien::LipSegment>{};
  auto engine = std::make_unique<mien::Engine<>>();
  if (!mien::ok(engine->configure(mien::bench::bench_config()))) return 1;
  SumSink sink;
  mien::firmware::ArrayPlanSource source(plan.data(), plan.size(), segments.data(), segments.size());
  const auto r = mien_bench_run_ticks(*engine, &source, ticks - 1, &sink);
  std::printf("ticks %d frames %d status %s checksum %ld\n", ticks, r.frames, mien::status_name(r.status), sink.sum);
  return mien::ok(r.status) && r.frames == ticks ? 0 : 1;
}
