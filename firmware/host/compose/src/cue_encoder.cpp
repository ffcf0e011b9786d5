#include "mien/cue/encoder.hpp"

#include <algorithm>
#include <memory>

#include "mien/cue/crc32.hpp"
#include "mien/cue/format.hpp"
#include "mien/firmware/feeder.hpp"
#include "mien/firmware/plan_source.hpp"

namespace mien::cue {
namespace {

class Writer {
 public:
  void u8(std::uint32_t v) { bytes.push_back(static_cast<std::uint8_t>(v)); }
  void u16(std::uint32_t v) {
    u8(v & 0xFFu);
    u8((v >> 8) & 0xFFu);
  }
  void u32(std::uint32_t v) {
    u16(v & 0xFFFFu);
    u16(v >> 16);
  }
  void u64(std::uint64_t v) {
    u32(static_cast<std::uint32_t>(v));
    u32(static_cast<std::uint32_t>(v >> 32));
  }
  void i16(std::int32_t v) { u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(v))); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void zeros(std::size_t n) { bytes.insert(bytes.end(), n, 0); }
  std::vector<std::uint8_t> bytes;
};

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u16(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  b[at] = static_cast<std::uint8_t>(v);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}

// What does not fit the format is about the plan as a whole: at 1:1 of the script.
Diagnostic plan_error(std::string message) { return Diagnostic{{1, 1}, std::move(message)}; }

Expected<void> write_config(const CuePlan& plan, Writer& w) {
  const EngineConfig& c = plan.config;
  if (c.conflicts.count > 171 || (c.conflicts.count > 0 && c.conflicts.pairs == nullptr))
    return plan_error("more conflict pairs than Table 1 has");
  if (c.visemes != &kDefaultVisemes) return plan_error("the cue format stores only mien's default viseme table");
  if (c.full_activation != kFullActivation || c.graded_release != kGradedReleaseQuarters)
    return plan_error("the cue format stores only the graded resolution's default full activation and release");
  w.u16(c.tick_hz);
  w.i16(c.threshold);
  w.u32((plan.flags & ~(kFlagGradedResolution | kFlagVor)) | (c.resolution == Resolution::graded ? kFlagGradedResolution : 0u) |
        (c.vor ? kFlagVor : 0u));
  w.u64(c.seed);
  for (const Channel ch : c.priority) w.u8(static_cast<std::uint32_t>(index(ch)));
  w.u8(0);  // the default viseme table
  w.u8(static_cast<std::uint32_t>(c.conflicts.count));
  for (const Tick t : c.dmin_onset) w.u32(static_cast<std::uint32_t>(t));
  for (const Tick t : c.dmin_offset) w.u32(static_cast<std::uint32_t>(t));
  for (std::size_t i = 0; i < c.conflicts.count; ++i) {
    w.u8(c.conflicts.pairs[i].a);
    w.u8(c.conflicts.pairs[i].b);
  }
  w.zeros(config::reserved_size);
  return {};
}

void write_movement(const MovementSpec& m, Writer& w) {
  std::uint32_t n = 0;
  for (const q14_storage v : m.target) n += v != 0 ? 1u : 0u;
  w.u8(static_cast<std::uint32_t>(index(m.channel)));
  w.u8(n);  // sparse: only the parameters the movement drives
  w.i32(m.start);
  w.i32(m.end);
  w.i32(m.onset);
  w.i32(m.offset);
  for (std::size_t p = 0; p < kParamCount; ++p) {
    if (m.target[p] == 0) continue;
    w.u8(static_cast<std::uint32_t>(p));
    w.i16(m.target[p]);
  }
}

void write_segment(const LipSegment& s, Writer& w) {
  w.i32(s.start);
  w.i32(s.end);
  w.u8(static_cast<std::uint32_t>(s.viseme));
  w.u8(s.reduced ? 1u : 0u);
  w.u16(s.utterance);
}

}  // namespace

Result<Needs> measure_needs(const CuePlan& plan) {
  Needs out;
  auto engine = std::make_unique<Engine<>>();
  MIEN_TRY(engine->configure(plan.config));
  for (const Tick t : plan.config.dmin_offset) out.lookahead = std::max(out.lookahead, static_cast<std::size_t>(t));
  firmware::ArrayPlanSource source(plan.movements.data(), plan.movements.size(), plan.segments.data(),
                                   plan.segments.size());
  firmware::Feeder feeder(source);
  while (engine->next_emit_tick() <= plan.last_tick) {
    MIEN_TRY(feeder.admit(*engine).status);
    for (std::size_t c = 0; c < kChannelCount; ++c)
      out.slots = std::max(out.slots, engine->movements_held(static_cast<Channel>(c)));
    out.segments = std::max(out.segments, engine->segments_held());
    MIEN_TRY(engine->rehearse_step());
  }
  return out;
}

Expected<std::vector<std::uint8_t>> encode_cue(const CuePlan& plan, const Needs& needs) {
  if (needs.slots > 0xFFFF || needs.segments > 0xFFFF || needs.lookahead > 0xFFFF || plan.last_tick < 0)
    return plan_error("the plan is out of the cue format's range");
  Writer config_section;
  MIEN_TRY(write_config(plan, config_section));
  Writer movements;
  for (const MovementSpec& m : plan.movements) write_movement(m, movements);
  Writer segments;
  for (const LipSegment& s : plan.segments) write_segment(s, segments);
  const std::size_t payload =
      config_section.bytes.size() + movements.bytes.size() + segments.bytes.size();
  if (payload > 0xFFFFFFF0u || plan.movements.size() > 0xFFFFFFFFu || plan.segments.size() > 0xFFFFFFFFu)
    return plan_error("the plan is too large for a cue");

  std::vector<std::uint8_t> out(kHeaderSize, 0);
  std::copy(std::begin(kMagic), std::end(kMagic), out.begin());
  put_u16(out, header::version, kVersion);
  put_u16(out, header::header_size, kHeaderSize);
  put_u32(out, header::payload_size, static_cast<std::uint32_t>(payload));
  put_u32(out, header::movement_count, static_cast<std::uint32_t>(plan.movements.size()));
  put_u32(out, header::segment_count, static_cast<std::uint32_t>(plan.segments.size()));
  put_u32(out, header::last_tick, static_cast<std::uint32_t>(plan.last_tick));
  put_u32(out, header::config_size, static_cast<std::uint32_t>(config_section.bytes.size()));
  put_u32(out, header::movements_size, static_cast<std::uint32_t>(movements.bytes.size()));
  put_u32(out, header::segments_size, static_cast<std::uint32_t>(segments.bytes.size()));
  put_u16(out, header::need_slots, static_cast<std::uint32_t>(needs.slots));
  put_u16(out, header::need_segments, static_cast<std::uint32_t>(needs.segments));
  put_u16(out, header::need_lookahead, static_cast<std::uint32_t>(needs.lookahead));
  for (const auto* section : {&config_section, &movements, &segments})
    out.insert(out.end(), section->bytes.begin(), section->bytes.end());
  put_u32(out, header::payload_crc, crc32(out.data() + kHeaderSize, payload));
  put_u32(out, header::header_crc, crc32(out.data(), header::header_crc));
  return out;
}

}  // namespace mien::cue
