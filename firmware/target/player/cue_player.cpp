// The bare-metal cue player: opens the cue in flash for this board's engine
// capacities, plays it paced by the SysTick clock into a hashing sink, and
// prints over semihosting
//   hash 0x<16 hex digits>        FNV-1a of every frame, as `mien frames --format hash`
//   ticks, deadline_misses, repeated_frames, late_frames, dropped_frames, worst_lateness_us, worst_step_us
//                                 the paced run's PaceStats
//   worst_tick_cycles N (dwt|systick)  the longest feed + step in processor cycles, from a
//                                 second, unpaced pass over the same cue
//   stack_high_water N of M       bytes, by stack painting
//   engine_ram N                  sizeof the engine and its storage, bytes
// Exit status: 0; 2 the cue was refused; 3 the engine refused it; 4 the run failed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mien/engine/engine.hpp"
#include "mien/engine/frame_hash.hpp"
#include "mien/cue/decoder.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/firmware/feeder.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/number_text.hpp"
#include "mien/hal/semihosting.hpp"
#include "mien/hal/stack_usage.hpp"
#include "mien/hal/systick_clock.hpp"

extern "C" {
extern const std::uint8_t mien_cue_start[];  // the cue in flash (mien_add_cue_image)
extern const std::uint8_t mien_cue_end[];
}

namespace {

namespace sh = mien::hal::semihosting;
using mien::hal::to_decimal;

class HashSink final : public mien::hal::FrameSink {
 public:
  bool write(const mien::Frame& frame) override {
    hasher_.add(frame);
    return true;
  }
  std::uint64_t value() const { return hasher_.value(); }

 private:
  mien::FrameHasher hasher_;
};

// Static storage handed to the engine (QP style): nothing on the heap, and
// the 15 KiB engine off the 4 KiB stack.
mien::Engine<> g_engine;
mien::cue::Cue g_cue;
mien::hal::SysTickClock g_clock;

void line(std::string_view name, std::uint64_t value, std::string_view note = {}) {
  sh::write(name);
  sh::write(" ");
  sh::write(to_decimal(value));
  sh::write(note);
  sh::write("\n");
}

// The longest feed + step of the cue in processor cycles, every frame
// produced and dropped (no pacing).
std::uint32_t worst_tick_cycles(bool& from_dwt) {
  mien::hal::DwtCycleCounter dwt;
  from_dwt = dwt.start();
  if (!mien::ok(g_engine.configure(g_cue.config()))) return 0;
  mien::cue::CueSource source(g_cue);
  mien::firmware::Feeder feeder(source);
  std::uint32_t worst = 0;
  mien::Frame frame;
  while (g_engine.next_emit_tick() <= g_cue.last_tick()) {
    const std::uint32_t before = from_dwt ? dwt.now() : g_clock.now_cycles();
    if (!mien::ok(feeder.admit(g_engine).status) || !mien::ok(g_engine.step())) return 0;
    const std::uint32_t cycles = (from_dwt ? dwt.now() : g_clock.now_cycles()) - before;
    if (cycles > worst) worst = cycles;
    while (!g_engine.frames().empty() && g_engine.frames().pop(frame)) {
    }
  }
  return worst;
}

}  // namespace

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  sh::write("mien_fatal: ", sh::Stream::err);
  sh::write(what, sh::Stream::err);
  sh::write("\n", sh::Stream::err);
  sh::exit(70);
}

int main() {
  mien::hal::paint_stack();
  g_clock.start(MIEN_CPU_HZ);

  const auto size = static_cast<std::size_t>(mien_cue_end - mien_cue_start);
  const mien::cue::CueStatus opened = g_cue.open(mien_cue_start, size, mien::cue::capacities_of(g_engine));
  if (opened != mien::cue::CueStatus::ok) {
    sh::write("cue refused: ", sh::Stream::err);
    sh::write(mien::cue::cue_status_message(opened), sh::Stream::err);
    sh::write(" at byte ", sh::Stream::err);
    sh::write(to_decimal(g_cue.error_offset()), sh::Stream::err);
    sh::write("\n", sh::Stream::err);
    return mien::firmware::kExitBadInput;
  }
  if (!mien::ok(g_engine.configure(g_cue.config()))) {
    sh::write("engine refused the cue's configuration\n", sh::Stream::err);
    return mien::firmware::kExitFailure;
  }

  mien::cue::CueSource source(g_cue);
  HashSink sink;
  const mien::firmware::PacedResult r = mien::firmware::run_paced(g_engine, source, g_cue.last_tick(), sink, g_clock);
  if (!mien::ok(r.run.status) || r.run.sink_failed) {
    sh::write("run failed: ", sh::Stream::err);
    sh::write(mien::status_name(r.run.status), sh::Stream::err);
    sh::write("\n", sh::Stream::err);
    return mien::firmware::kExitFailure;
  }
  sh::write("hash ");
  sh::write(mien::hal::to_hex(sink.value(), 16));
  sh::write("\n");
  line("ticks", r.pace.ticks);
  line("deadline_misses", r.pace.deadline_misses);
  line("repeated_frames", r.pace.repeated_frames);
  line("late_frames", r.pace.late_frames);
  line("dropped_frames", r.pace.dropped_frames);
  line("worst_lateness_us", r.pace.worst_lateness_us);
  line("worst_step_us", r.pace.worst_step_us);
  bool from_dwt = false;
  const std::uint32_t cycles = worst_tick_cycles(from_dwt);
  line("worst_tick_cycles", cycles, from_dwt ? " (dwt)" : " (systick)");
  line("stack_high_water", mien::hal::stack_high_water_bytes(), "");
  line("stack_size", mien::hal::stack_size_bytes());
  line("engine_ram", sizeof(g_engine));
  line("cue_bytes", size);
  return mien::firmware::kExitOk;
}
