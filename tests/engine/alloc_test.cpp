// Counts heap allocations across ticks: after configure() the engine and the
// tick loop must not allocate at all. malloc and operator new are interposed
// (glibc's __libc_malloc does the work), so any allocation is seen.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "engine_harness.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

namespace mien {
namespace {

using testing::movement;

class NullSink final : public hal::FrameSink {
 public:
  bool write(const Frame& f) override {
    sum += f.value[0];
    return true;
  }
  long sum = 0;
};

TEST(Allocation, CountingWorks) {
  const long before = g_allocations.load();
  void* p = std::malloc(16);
  std::free(p);
  int* volatile q = new int(3);  // volatile: new/delete pairs may be elided
  delete q;
  EXPECT_EQ(g_allocations.load() - before, 2);
}

TEST(Allocation, NoneAcrossTicksWithSpeech) {
  std::vector<MovementSpec> plan;
  for (int i = 0; i < 200; ++i) {
    plan.push_back(movement(Channel::emotion, 0.5 * i, 0.9, 0.2, 0.3, {{Param::zygomatic_major_l, 0.8}}));
    plan.push_back(movement(Channel::speech, 0.5 * i + 0.2, 0.6, 0.1, 0.1, {{Param::orbicularis_oris_funneler, 0.9}}));
    plan.push_back(movement(Channel::head, 0.5 * i + 0.1, 0.9, 0.3, 0.3, {{Param::head_yaw, i % 2 ? 0.5 : -0.5}}));
  }
  testing::sort_plan(plan);
  std::vector<LipSegment> speech;
  for (std::int32_t t = 0; t < 10000 * 256; t += 9 * 256)
    speech.push_back({t, t + 9 * 256, static_cast<Viseme>(static_cast<std::size_t>(t / 2304) % kVisemeCount), false, 0});
  static Engine<> engine;  // init: the application hands static storage over
  ASSERT_EQ(engine.configure(EngineConfig::at_rate(100)), Status::ok);
  NullSink sink;
  const long before = g_allocations.load();
  const auto r = testing::run_arrays(engine, plan, speech, testing::last_tick_of(plan), sink);
  const long during = g_allocations.load() - before;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_GT(r.frames, 10000);
  EXPECT_EQ(during, 0);
}

}  // namespace
}  // namespace mien
