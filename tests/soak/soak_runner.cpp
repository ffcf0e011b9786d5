#include "soak_runner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "chunk_source.hpp"
#include "heap_probe.hpp"
#include "invariants.hpp"
#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/feeder.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/compose/session.hpp"
#include "script_generator.hpp"
#include "tick_recorder.hpp"

namespace mien::soak {
namespace {

namespace fs = std::filesystem;

// --inject-slowdown: a fake clock in place of the wall clock, by which the
// step at tick k takes 1 µs + 20·k ns (+120 µs after a simulated minute):
// the time check must catch it whatever the machine's load.
std::int64_t slowed_step_ns(Tick k) { return 1000 + 20 * static_cast<std::int64_t>(k); }

double median(std::vector<std::uint32_t> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The frame ring as the consumer sees it: every tick once, in order, the
// frame the engine emitted for it.
class RingChecker {
 public:
  void emitted(const Frame& f) { recent_[static_cast<std::size_t>(f.tick) % recent_.size()] = f; }
  // false: a lost, repeated or altered frame (what says which).
  bool popped(const Frame& f, std::string& what) {
    if (f.tick != next_) {
      what = "frame ring: popped tick " + std::to_string(f.tick) + ", expected " + std::to_string(next_);
      return false;
    }
    const Frame& e = recent_[static_cast<std::size_t>(f.tick) % recent_.size()];
    if (e.tick != f.tick || e.value != f.value) {
      what = "frame ring: tick " + std::to_string(f.tick) + " differs from the frame the engine emitted";
      return false;
    }
    ++next_;
    return true;
  }
  Tick popped_count() const { return next_; }

 private:
  std::array<Frame, 64> recent_{};  // more than the ring holds
  Tick next_ = 0;
};

class Soak {
 public:
  Soak(const SoakOptions& o, std::ostream& out, std::ostream& err)
      : options_(o), out_(out), err_(err), source_(o, checker_ptr_, err), drain_rng_(o.seed, 0x5eed) {}

  int run() {
    std::error_code ec;
    fs::create_directories(options_.out_dir, ec);
    const auto wall_start = std::chrono::steady_clock::now();
    if (!source_.prime()) return 1;
    auto engine = std::make_unique<firmware::AppEngine>();  // ~52 KiB: not on the stack
    if (!ok(engine->configure(source_.config()))) {
      err_ << "soak: the engine refused the first chunk's configuration\n";
      return 1;
    }
    checker_ = std::make_unique<InvariantChecker>(source_.config());
    checker_ptr_ = checker_.get();
    engine->set_observer(&recorder_);
    firmware::Feeder feeder(source_);
    const auto expected = static_cast<std::size_t>(options_.minutes * 60 * kHz) + static_cast<std::size_t>(options_.chunk_seconds * kHz) + 1024;
    step_ns_.reserve(options_.replay.empty() ? expected : 200000);
    RingBufferBase<Frame>& ring = engine->frames();

    while (engine->next_emit_tick() <= source_.last_tick()) {
      const firmware::FeedResult f = feeder.admit(*engine);
      if (source_.failed()) return fail_run("the chunk could not be loaded (above)");
      if (!ok(f.status)) {
        const MovementSpec* m = f.failed_on_segment ? nullptr : source_.peek_movement();
        return fail_at(engine->next_head_tick(),
                       std::string("the engine refused a rehearsed plan at its head tick: ") + status_name(f.status) +
                           (m == nullptr ? " (a segment)"
                                         : " (a " + std::string(kChannelNames[index(m->channel)]) + " movement, ticks " +
                                               std::to_string(m->start) + ".." + std::to_string(m->end) + ")"));
      }
      if (engine->next_emit_tick() > source_.last_tick()) break;  // the last chunk was loaded by this admit
      const Tick head = engine->next_head_tick();
      const std::uint64_t allocations_before = allocations();
      const auto t0 = std::chrono::steady_clock::now();
      const Status s = engine->step();
      const auto t1 = std::chrono::steady_clock::now();
      const std::int64_t step_ns = options_.inject_slowdown
                                       ? slowed_step_ns(ticks_)
                                       : std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
      const std::uint64_t allocated = allocations() - allocations_before;
      ++steps_;
      if (allocated != 0)
        return fail_at(engine->next_emit_tick() - 1, "the engine allocated " + std::to_string(allocated) +
                                                         " times in one step (it must never allocate)");
      if (s == Status::ring_full) {
        ++ring_full_;
        if (engine->next_head_tick() != head) return fail_at(head, "step() advanced although the ring was full");
        if (!drain(ring, 1 + drain_rng_.below(static_cast<std::uint32_t>(ring.capacity())))) return 1;
        continue;
      }
      if (!ok(s)) return fail_run(std::string("step() failed: ") + status_name(s));
      if (ring.size() > ring.capacity()) return fail_at(head, "frame ring holds more than its capacity");
      if (!recorder_.take_emitted()) continue;
      const TickRecord& r = recorder_.record();
      step_ns_.push_back(static_cast<std::uint32_t>(std::min<std::int64_t>(step_ns, 0xFFFFFFFF)));
      ring_checker_.emitted(r.frame);
      if (!checker_->check(r)) return fail_at(r.tick, "");
      ++ticks_;
      source_.checked_up_to(r.tick);
      if (!consume(ring)) return 1;
      if (options_.progress && ticks_ % (60 * kHz) == 0) progress(wall_start);
    }
    if (!drain(ring, std::numeric_limits<std::size_t>::max())) return 1;
    if (ring_checker_.popped_count() != ticks_ || ticks_ != source_.last_tick() + 1)
      return fail_run("frames lost: " + std::to_string(ticks_) + " ticks emitted, " +
                      std::to_string(ring_checker_.popped_count()) + " popped, " +
                      std::to_string(source_.last_tick() + 1) + " in the plan");
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    source_.checked_up_to(std::numeric_limits<Tick>::max());  // every chunk passed: its files go
    return summarise(wall);
  }

 private:
  bool drain(RingBufferBase<Frame>& ring, std::size_t at_most) {
    Frame f;
    for (std::size_t i = 0; i < at_most && !ring.empty(); ++i) {
      if (!ring.pop(f)) {
        fail_at(ring_checker_.popped_count(), "frame ring: not empty but pop() failed");
        return false;
      }
      std::string what;
      if (!ring_checker_.popped(f, what)) {
        fail_at(f.tick, what);
        return false;
      }
    }
    return true;
  }

  // The consumer, in phases of random length: everything after each step;
  // one frame every second step (the ring fills slowly, step() refuses);
  // nothing until the ring is full, then everything (bursts); a random
  // number of frames at random moments.
  bool consume(RingBufferBase<Frame>& ring) {
    if (phase_left_ == 0) {
      phase_ = drain_rng_.below(4);
      phase_left_ = 50 + drain_rng_.below(1000);
    }
    --phase_left_;
    switch (phase_) {
      case 0: return drain(ring, ring.capacity());
      case 1: return (ticks_ % 2 == 0) || drain(ring, 1);
      case 2: return !ring.full() || drain(ring, ring.capacity());
      default: return drain_rng_.below(4) != 0 || drain(ring, drain_rng_.below(static_cast<std::uint32_t>(ring.capacity())));
    }
  }

  void progress(std::chrono::steady_clock::time_point start) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::vector<std::uint32_t> last(step_ns_.end() - 60 * kHz, step_ns_.end());
    char b[200];
    std::snprintf(b, sizeof b, "soak: %lld/%.0f min, %llu ticks, %llu checks, %.1f s wall, median tick %.0f ns\n",
                  static_cast<long long>(ticks_ / (60 * kHz)), options_.minutes, static_cast<unsigned long long>(ticks_),
                  static_cast<unsigned long long>(checker_->checks()), wall, median(last));
    out_ << b << std::flush;
  }

  int fail_run(const std::string& why) {
    err_ << "soak: FAILED (seed " << options_.seed << "): " << why << '\n';
    return 1;
  }

  int fail_at(Tick k, const std::string& why) {
    const ChunkInfo* c = source_.chunk_at(k);
    err_ << "soak: FAILED ";
    if (options_.replay.empty()) err_ << "seed " << options_.seed << ' ';
    err_ << "tick " << k;
    if (c != nullptr) {
      char t[64];
      std::snprintf(t, sizeof t, "%.2f", static_cast<double>(k - c->offset) / kHz);
      err_ << " = chunk " << c->index << " tick " << (k - c->offset) << " (" << t << " s into " << c->path << ")";
    }
    err_ << '\n';
    if (!why.empty()) err_ << "soak:   " << why << '\n';
    if (checker_ != nullptr)
      for (const Violation& v : checker_->violations()) err_ << "soak:   " << v.what << '\n';
    if (c != nullptr && options_.replay.empty()) {
      err_ << "soak: the chunk's files stay in " << options_.out_dir << "; again: scripts/soak " << options_.minutes
           << " --seed " << options_.seed << ", or the chunk on its own: mien_soak --replay " << c->path << '\n';
    }
    return 1;
  }

  int summarise(double wall) {
    const std::size_t n = step_ns_.size();
    const std::size_t tenth = n / 10;
    const std::size_t warm = std::min(kWarmupTicks, tenth);
    const double first = median({step_ns_.begin() + static_cast<std::ptrdiff_t>(warm),
                                 step_ns_.begin() + static_cast<std::ptrdiff_t>(warm + tenth)});
    const double last = median({step_ns_.end() - static_cast<std::ptrdiff_t>(tenth), step_ns_.end()});
    const double ratio = first > 0 ? last / first : 0;
    const auto& heap = source_.heap_samples();
    const std::size_t heap_start = heap.empty() ? heap_in_use() : heap.front();
    const std::size_t heap_end = heap.empty() ? heap_in_use() : heap.back();
    const std::size_t heap_max = heap.empty() ? heap_end : *std::max_element(heap.begin(), heap.end());
    char b[512];
    std::snprintf(b, sizeof b,
                  "soak: seed %llu, %.1f simulated minutes: %llu ticks at 100 Hz in %zu chunks (%llu movements, "
                  "%llu phoneme segments, %llu front-end warnings)\n",
                  static_cast<unsigned long long>(options_.seed), static_cast<double>(ticks_) / (60 * kHz),
                  static_cast<unsigned long long>(ticks_), source_.chunks_loaded(),
                  static_cast<unsigned long long>(source_.movements()),
                  static_cast<unsigned long long>(source_.segments()),
                  static_cast<unsigned long long>(source_.warnings()));
    out_ << b;
    std::snprintf(b, sizeof b, "soak: invariant checks %llu, violations %llu; frame ring: %llu frames in order, "
                  "%llu steps refused full\n",
                  static_cast<unsigned long long>(checker_->checks()),
                  static_cast<unsigned long long>(checker_->violation_count()),
                  static_cast<unsigned long long>(ring_checker_.popped_count()),
                  static_cast<unsigned long long>(ring_full_));
    out_ << b;
    for (std::size_t i = 0; i < kParamClassCount; ++i) {
      const StepStats& s = checker_->steps()[i];
      std::snprintf(b, sizeof b, "soak:   max step %-13s %.4f a tick (largest step/bound %.2f, at tick %d)\n",
                    kParamClassNames[i], s.max_step, s.max_ratio, s.at);
      out_ << b;
    }
    std::snprintf(b, sizeof b,
                  "soak: wall %.1f s; tick median %.0f ns first tenth, %.0f ns last tenth (ratio %.2f, limit %.2f)\n",
                  wall, first, last, ratio, options_.time_ratio_limit);
    out_ << b;
    std::snprintf(b, sizeof b,
                  "soak: heap in use %zu bytes after warm-up, %zu at the end, %zu at most (growth limit %zu%s); "
                  "engine allocations in %llu steps: 0\n",
                  heap_start, heap_end, heap_max, options_.heap_growth_limit,
                  std::getenv("MIEN_SOAK_NO_TCACHE") != nullptr ? ", glibc tcache off" : "",
                  static_cast<unsigned long long>(steps_));
    out_ << b;
    int status = 0;
    if (options_.time_ratio_limit > 0 && ratio > options_.time_ratio_limit) {
      err_ << "soak: FAILED seed " << options_.seed << ": time per tick grew (ratio " << ratio << ")\n";
      status = 1;
    }
    if (heap_max > heap_start + options_.heap_growth_limit || heap_end > heap_start + options_.heap_growth_limit) {
      err_ << "soak: FAILED seed " << options_.seed << ": the heap grew by " << (heap_max - heap_start) << " bytes\n";
      status = 1;
    }
    if (status == 0) out_ << "soak: ok\n";
    return status;
  }

  const SoakOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  InvariantChecker* checker_ptr_ = nullptr;
  ChunkSource source_;
  std::unique_ptr<InvariantChecker> checker_;
  TickRecorder recorder_;
  RingChecker ring_checker_;
  Pcg32 drain_rng_;
  std::vector<std::uint32_t> step_ns_;
  std::uint32_t phase_ = 0, phase_left_ = 0;
  Tick ticks_ = 0;
  std::uint64_t steps_ = 0, ring_full_ = 0;
};

}  // namespace

int run_soak(const SoakOptions& options, std::ostream& out, std::ostream& err) {
  auto soak = std::make_unique<Soak>(options, out, err);  // the recorder's rings: ~60 KiB
  return soak->run();
}

}  // namespace mien::soak
