// libFuzzer target for the cue decoder: any bytes open to a status, and a
// cue that opens streams all its records and plays through the engine,
// without undefined behaviour (built with ASan + UBSan). Each input is tried
// as it is and with both CRC-32s recomputed: random bytes almost never pass
// a CRC, and the field checks and the engine behind it are what needs fuzzing.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "mien/cue/crc32.hpp"
#include "mien/cue/decoder.hpp"
#include "mien/firmware/tick_loop.hpp"

namespace {

class NullSink final : public mien::hal::FrameSink {
 public:
  bool write(const mien::Frame&) override { return true; }
};

mien::cue::Cue g_cue;          // static: 4 KiB of engine and config storage,
mien::Engine<> g_engine;       // as a board holds it
mien::MovementSpec g_sink_movement;

void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint8_t g_sealed[1 << 16];

void try_cue(const std::uint8_t* data, std::size_t size) {
  if (g_cue.open(data, size, mien::cue::Capacities{}) != mien::cue::CueStatus::ok) return;
  {
    mien::cue::CueSource source(g_cue);
    for (const mien::MovementSpec* m = source.peek_movement(); m != nullptr; source.take_movement(), m = source.peek_movement())
      g_sink_movement = *m;
    for (const mien::LipSegment* s = source.peek_segment(); s != nullptr; source.take_segment(), s = source.peek_segment()) {
    }
  }
  if (!mien::ok(g_engine.configure(g_cue.config()))) return;
  mien::cue::CueSource source(g_cue);
  NullSink sink;
  const mien::Tick last = g_cue.last_tick() < 3000 ? g_cue.last_tick() : 3000;  // bounded work per input
  (void)mien::firmware::run_to_end(g_engine, source, last, sink);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try_cue(data, size);
  if (size < mien::cue::kHeaderSize || size > sizeof g_sealed) return 0;
  std::memcpy(g_sealed, data, size);
  put_u32(g_sealed + mien::cue::header::payload_crc,
          mien::cue::crc32(g_sealed + mien::cue::kHeaderSize, size - mien::cue::kHeaderSize));
  put_u32(g_sealed + mien::cue::header::header_crc, mien::cue::crc32(g_sealed, mien::cue::header::header_crc));
  try_cue(g_sealed, size);
  return 0;
}
