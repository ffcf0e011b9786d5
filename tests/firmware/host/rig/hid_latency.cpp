// Latency of the HID path, engine tick to hid_write, measured with the
// emulator in real time (docs/performance.md, "Hardware outputs"):
//   build/host/bin/mien_hid_latency [frames]
// Frames of a moving jaw, from the engine at the board's 50 Hz, paced on the
// steady clock by the stream's loop (firmware::run_paced, through the rate
// converter as `mien stream` runs it), mapped by the servo stage, handed to
// the writer thread and written to the emulator, which timestamps each frame
// as its last fragment arrives. Latency = that time minus the time the loop
// released the tick (at or just after its deadline).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <vector>

#include "engine_harness.hpp"
#include "hid_test_support.hpp"
#include "mien/firmware/rate_converter.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/steady_clock.hpp"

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
  firmware::RateConverter to_board(probe, b.tick_hz, b.tick_hz);
  // The jaw open for half a second of every second, without ramps.
  std::vector<MovementSpec> plan;
  const int hz = static_cast<int>(b.tick_hz);
  for (int s = 0; s * hz < frames; ++s)
    plan.push_back(testing::movement(Channel::manipulator, s, 0.5, 0, 0, {{Param::masseter, 1.0}}, hz));
  auto engine = std::make_unique<Engine<>>();
  if (!ok(engine->configure(EngineConfig::at_rate(static_cast<std::uint16_t>(b.tick_hz))))) return 1;
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  const auto r = firmware::run_paced(*engine, source, frames - 1, to_board, clock);
  if (!ok(r.run.status)) return 1;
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
