// Latency of the HID path, engine tick to hid_write, measured with the
// emulator in real time (docs/performance.md, "Hardware outputs"):
//   build/host/bin/mien_hid_latency [frames]
// Frames of a moving jaw are paced at the board's 50 Hz on the steady clock
// (the stream's PacedSink), mapped by the servo stage, handed to the writer
// thread and written to the emulator, which timestamps each frame as its last
// fragment arrives. Latency = that time minus the tick's deadline.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <vector>

#include "hid_test_support.hpp"
#include "mien/hal/steady_clock.hpp"
#include "commands/stream_pacing.hpp"

namespace {

// Records each tick's deadline as the pacing releases it.
struct DeadlineProbe final : mien::hal::FrameSink {
  DeadlineProbe(mien::hal::FrameSink& next, mien::hal::Clock& c) : inner(next), clock(c) {}
  bool write(const mien::Frame& f) override {
    released[static_cast<std::uint32_t>(f.tick)] = clock.now_us();
    return inner.write(f);
  }
  mien::hal::FrameSink& inner;
  mien::hal::Clock& clock;
  std::map<std::uint32_t, std::uint32_t> released;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace mien;
  const int frames = argc > 1 ? std::atoi(argv[1]) : 250;
  hal::SteadyClock clock;
  hal::HidEmulator dev(clock, test::emulated_info());
  const rig::BoardConfig b = test::small_head();
  std::ostringstream log_text;
  rig::LinkLog log(log_text);
  rig::HidLink link(dev, clock, test::HostRig::options(b, false), rig::failsafe_table(b.servos), log);
  if (!link.ensure_connected()) return 1;
  rig::HidWriter writer(link, log, true);
  rig::ServoOutput out(b, link, writer);
  DeadlineProbe probe(out, clock);
  std::atomic<bool> stop{false};
  cli::PacedSink paced(probe, clock, b.tick_hz, b.tick_hz, stop);
  for (Tick t = 0; t < frames; ++t) {
    Frame f;
    f.tick = t;
    f.value[index(Param::masseter)] = static_cast<q14_storage>((t % 50) < 25 ? kOne : 0);
    paced.write(f);
  }
  writer.finish(static_cast<std::uint32_t>(frames), 1000);
  std::vector<double> us;
  for (const auto& fr : dev.frames()) {
    if ((fr.flags & hal::hidp::kFlagArm) == 0) continue;
    const auto it = probe.released.find(fr.tick);
    if (it == probe.released.end()) continue;
    us.push_back(static_cast<double>(static_cast<std::int32_t>(fr.time_us - it->second)));
  }
  if (us.empty()) return 1;
  std::sort(us.begin(), us.end());
  const auto pct = [&](double p) { return us[static_cast<std::size_t>(p * static_cast<double>(us.size() - 1))]; };
  std::printf("frames %zu (sent %llu, dropped %llu)  tick %u us\n", us.size(),
              static_cast<unsigned long long>(link.frames_sent()),
              static_cast<unsigned long long>(writer.dropped_stalled()), 1000000u / b.tick_hz);
  std::printf("tick -> hid_write latency: median %.0f us, p90 %.0f us, p99 %.0f us, max %.0f us\n", pct(0.5), pct(0.9),
              pct(0.99), us.back());
  return us.back() < 1000000.0 / b.tick_hz ? 0 : 2;  // target: within one tick
}
