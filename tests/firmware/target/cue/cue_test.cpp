// The cue format: round trip (markup -> cue -> frames identical, every
// example), every class of corrupt cue refused with its status, and a
// deterministic random-mutation run of the decoder (the fuzz target's
// check, in the ordinary suite).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mien/engine/frame_hash.hpp"
#include "mien/cue/crc32.hpp"
#include "mien/cue/decoder.hpp"
#include "mien/cue/encoder.hpp"
#include "mien/cue/format.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/compose/cue_script.hpp"
#include "mien/compose/session.hpp"
#include "mien/hal/file_sinks.hpp"

namespace mien {
namespace {

using cue::CueStatus;
namespace fs = std::filesystem;

compose::LoadedScript load(const std::string& path) {
  compose::LoadedScript loaded;
  std::ostringstream err;
  EXPECT_EQ(compose::load_for_run(path, {}, loaded, err), firmware::kExitOk) << err.str();
  return loaded;
}

// The plan's cue (empty, with a failure, when it does not encode).
std::vector<std::uint8_t> encoded(const cue::CuePlan& plan, cue::Needs* needs_out = nullptr) {
  const Result<cue::Needs> needs = cue::measure_needs(plan);
  EXPECT_TRUE(needs.ok()) << status_name(needs.error());
  if (!needs.ok()) return {};
  if (needs_out != nullptr) *needs_out = *needs;
  auto bytes = cue::encode_cue(plan, *needs);
  EXPECT_TRUE(bytes.ok()) << bytes.error().message;
  return bytes.ok() ? std::move(bytes).value() : std::vector<std::uint8_t>{};
}

std::vector<std::uint8_t> compile(const script::Script& script) { return encoded(compose::cue_plan_of(script)); }

// The frames of a loaded script as CSV text and as the hash.
std::pair<std::string, std::uint64_t> frames_of(const script::Script& script) {
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&text, &size);
  hal::CsvFrameSink csv(out, script.config.tick_hz);
  EXPECT_TRUE(csv.write_header());
  EXPECT_EQ(compose::play(script, csv).status, Status::ok);
  std::fclose(out);
  std::string csv_text(text, size);
  std::free(text);
  hal::HashFrameSink hash;
  EXPECT_EQ(compose::play(script, hash).status, Status::ok);
  return {csv_text, hash.value()};
}

std::string write_temp(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("mien-cue-test-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return p.string();
}

TEST(CueRoundTrip, EveryExampleGivesTheSameFrames) {
  int examples = 0;
  std::vector<fs::directory_entry> scripts(fs::directory_iterator(MIEN_EXAMPLES), fs::directory_iterator());
  scripts.insert(scripts.end(), fs::directory_iterator(MIEN_CUE_SCRIPTS), fs::directory_iterator());  // 50 Hz, 6 channels
  for (const auto& entry : scripts) {
    if (entry.path().extension() != ".xml") continue;
    ++examples;
    // One load of the script for both sides: espeak-ng is not repeatable
    // within one process (a second synthesis of the same text can differ).
    const std::string script = entry.path().string();
    const compose::LoadedScript loaded = load(script);
    const std::string cue_path = write_temp(compile(loaded.script), entry.path().stem().string() + ".cue");
    const auto want = frames_of(loaded.script);
    const auto got = frames_of(load(cue_path).script);
    EXPECT_EQ(got.second, want.second) << script;
    EXPECT_TRUE(got.first == want.first) << script << ": CSV differs";
    EXPECT_GT(want.first.size(), 100u);
    fs::remove(cue_path);
  }
  EXPECT_GE(examples, 7);
}

// A small plan with every kind of record: movements with several targets
// (signed ones too), speech segments, non-default configuration.
cue::CuePlan sample_plan() {
  cue::CuePlan p;
  p.config = EngineConfig::at_rate(50);
  p.config.seed = 0x0123456789ABCDEFull;
  p.config.threshold = 200;
  p.config.priority = {Channel::emotion, Channel::head, Channel::gaze, Channel::speech, Channel::manipulator,
                       Channel::conversational};
  p.config.dmin_offset[3] = 20;
  p.config.dmin_onset[7] = 1000;
  p.flags = cue::kFlagRandomBlinks | cue::kFlagAutoSignals;
  for (int i = 0; i < 8; ++i) {
    MovementSpec m;
    m.channel = i % 2 ? Channel::head : Channel::emotion;
    m.start = 10 * i;
    m.end = 10 * i + 30;
    m.onset = 5;
    m.offset = 7;
    m.target[index(i % 2 ? Param::head_yaw : Param::zygomatic_major_l)] = static_cast<q14_storage>(i % 2 ? -8000 : 9000);
    m.target[index(Param::masseter)] = 4000;
    p.movements.push_back(m);
  }
  for (int i = 0; i < 6; ++i) p.segments.push_back({256 * 10 * i, 256 * 10 * (i + 1), static_cast<Viseme>(i + 1), i == 2, 0});
  p.last_tick = 120;
  return p;
}

std::vector<std::uint8_t> sample_cue(cue::Needs* needs_out = nullptr) { return encoded(sample_plan(), needs_out); }

// Rewrites both CRCs, so a test reaches the check after them.
void reseal(std::vector<std::uint8_t>& b) {
  const std::uint32_t payload = cue::crc32(b.data() + cue::kHeaderSize, b.size() - cue::kHeaderSize);
  const std::uint32_t header_crc_field = cue::header::payload_crc;
  for (std::size_t i = 0; i < 4; ++i) b[header_crc_field + i] = static_cast<std::uint8_t>(payload >> (8 * i));
  const std::uint32_t header = cue::crc32(b.data(), cue::header::header_crc);
  for (std::size_t i = 0; i < 4; ++i) b[cue::header::header_crc + i] = static_cast<std::uint8_t>(header >> (8 * i));
}

CueStatus open_status(const std::vector<std::uint8_t>& b, const cue::Capacities& caps = {}) {
  auto c = std::make_unique<cue::Cue>();
  return c->open(b.data(), b.size(), caps);
}

TEST(Crc32, CheckValue) {
  const std::uint8_t text[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(cue::crc32(text, sizeof text), 0xCBF43926u);
  EXPECT_EQ(cue::crc32_update(cue::crc32(text, 4), text + 4, 5), 0xCBF43926u);
  EXPECT_EQ(cue::crc32(text, 0), 0u);
}

TEST(CueDecoder, DecodesWhatWasEncoded) {
  cue::Needs needs;
  const auto bytes = sample_cue(&needs);
  const cue::CuePlan plan = sample_plan();
  auto c = std::make_unique<cue::Cue>();
  ASSERT_EQ(c->open(bytes.data(), bytes.size(), {}), CueStatus::ok);
  const EngineConfig& got = c->config();
  EXPECT_EQ(got.tick_hz, 50);
  EXPECT_EQ(got.threshold, 200);
  EXPECT_EQ(got.seed, 0x0123456789ABCDEFull);
  EXPECT_EQ(got.priority, plan.config.priority);
  EXPECT_EQ(got.dmin_onset, plan.config.dmin_onset);
  EXPECT_EQ(got.dmin_offset, plan.config.dmin_offset);
  ASSERT_EQ(got.conflicts.count, kDefaultConflicts.count);
  for (std::size_t i = 0; i < got.conflicts.count; ++i) {
    EXPECT_EQ(got.conflicts.pairs[i].a, kDefaultConflicts.pairs[i].a);
    EXPECT_EQ(got.conflicts.pairs[i].b, kDefaultConflicts.pairs[i].b);
  }
  EXPECT_EQ(got.visemes, &kDefaultVisemes);
  // The resolution travels as a flag of its own (from the config).
  EXPECT_EQ(c->flags() & ~cue::kFlagGradedResolution, plan.flags);
  EXPECT_EQ(got.resolution, plan.config.resolution);
  EXPECT_EQ(c->last_tick(), 120);
  EXPECT_EQ(c->needed_lookahead(), 20u);
  EXPECT_EQ(c->needed_slots(), needs.slots);
  EXPECT_GE(needs.slots, 2u);
  EXPECT_GE(needs.segments, 1u);
  cue::CueSource source(*c);
  for (const MovementSpec& want : plan.movements) {
    const MovementSpec* m = source.peek_movement();
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->channel, want.channel);
    EXPECT_EQ(m->start, want.start);
    EXPECT_EQ(m->end, want.end);
    EXPECT_EQ(m->onset, want.onset);
    EXPECT_EQ(m->offset, want.offset);
    EXPECT_EQ(m->target, want.target);
    EXPECT_EQ(source.peek_movement(), m);  // peek does not advance
    source.take_movement();
  }
  EXPECT_EQ(source.peek_movement(), nullptr);
  for (const LipSegment& want : plan.segments) {
    const LipSegment* s = source.peek_segment();
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->start, want.start);
    EXPECT_EQ(s->end, want.end);
    EXPECT_EQ(s->viseme, want.viseme);
    EXPECT_EQ(s->reduced, want.reduced);
    source.take_segment();
  }
  EXPECT_EQ(source.peek_segment(), nullptr);
}

// The plan encoded and opened again (nullptr, with a failure, if either fails).
std::unique_ptr<cue::Cue> round_trip(const cue::CuePlan& plan, std::vector<std::uint8_t>& bytes) {
  bytes = encoded(plan);
  if (bytes.empty()) return nullptr;
  auto c = std::make_unique<cue::Cue>();
  EXPECT_EQ(c->open(bytes.data(), bytes.size(), {}), CueStatus::ok);
  return c;
}

// Flag bit 3 carries the resolution: clear for paper (the default, and every
// cue written before the graded rule), set for graded.
TEST(CueDecoder, TheResolutionRoundTripsInFlagBit3) {
  for (const Resolution resolution : {Resolution::paper, Resolution::graded}) {
    cue::CuePlan plan = sample_plan();
    plan.config.resolution = resolution;
    std::vector<std::uint8_t> bytes;
    const std::unique_ptr<cue::Cue> c = round_trip(plan, bytes);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->config().resolution, resolution);
    EXPECT_EQ((c->flags() & cue::kFlagGradedResolution) != 0, resolution == Resolution::graded);
    EXPECT_EQ(c->flags() & ~cue::kFlagGradedResolution, plan.flags);
  }
}

// Flag bit 4 carries the eyes' counter-rotation (EngineConfig::vor): clear
// (the default, and every cue written before it) plays the paper's eyes.
TEST(CueDecoder, TheReflexRoundTripsInFlagBit4) {
  for (const bool vor : {false, true}) {
    cue::CuePlan plan = sample_plan();
    plan.config.vor = vor;
    std::vector<std::uint8_t> bytes;
    const std::unique_ptr<cue::Cue> c = round_trip(plan, bytes);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->config().vor, vor);
    EXPECT_EQ((c->flags() & cue::kFlagVor) != 0, vor);
  }
}

TEST(CueDecoder, TargetsAreStoredSparsely) {
  const auto bytes = sample_cue();
  // 8 movements of 2 targets: 18 + 2 * 3 bytes each, not 40 targets.
  EXPECT_EQ(cue::read_u32(bytes.data() + cue::header::movements_size), 8u * (18u + 6u));
}

TEST(CueCorrupt, EveryTruncationIsRefused) {
  const auto bytes = sample_cue();
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<std::uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const CueStatus s = open_status(prefix);
    if (n < 4 || n >= cue::kHeaderSize) {
      EXPECT_EQ(s, CueStatus::truncated) << n;
    } else {
      EXPECT_NE(s, CueStatus::ok) << n;
    }
  }
  EXPECT_EQ(open_status(bytes), CueStatus::ok);
}

TEST(CueCorrupt, TrailingBytesAreOversized) {
  auto bytes = sample_cue();
  bytes.push_back(0);
  EXPECT_EQ(open_status(bytes), CueStatus::oversized);
}

TEST(CueCorrupt, NotACue) {
  auto bytes = sample_cue();
  bytes[0] = '<';
  EXPECT_EQ(open_status(bytes), CueStatus::bad_magic);
  const std::string xml(100, 'x');
  EXPECT_EQ(open_status(std::vector<std::uint8_t>(xml.begin(), xml.end())), CueStatus::bad_magic);
}

TEST(CueCorrupt, WrongVersion) {
  auto bytes = sample_cue();
  bytes[cue::header::version] = 2;
  reseal(bytes);
  EXPECT_EQ(open_status(bytes), CueStatus::wrong_version);
  bytes[cue::header::version] = 0;
  EXPECT_EQ(open_status(bytes), CueStatus::wrong_version);
}

TEST(CueCorrupt, EveryFlippedBitIsCaughtByACrc) {
  const auto bytes = sample_cue();
  int caught = 0;
  for (std::size_t i = 4; i < bytes.size(); ++i) {
    if (i == cue::header::version || i == cue::header::version + 1) continue;  // version is read first
    for (int bit = 0; bit < 8; ++bit) {
      auto b = bytes;
      b[i] = static_cast<std::uint8_t>(b[i] ^ (1u << bit));
      const CueStatus s = open_status(b);
      // The header's CRC covers the payload's CRC too.
      EXPECT_EQ(s, i < cue::kHeaderSize ? CueStatus::header_corrupt : CueStatus::payload_corrupt) << i << ":" << bit;
      ++caught;
    }
  }
  EXPECT_GT(caught, 1000);
}

TEST(CueCorrupt, HeaderSectionsMustAddUp) {
  auto bytes = sample_cue();
  bytes[cue::header::config_size] = static_cast<std::uint8_t>(bytes[cue::header::config_size] + 1);
  reseal(bytes);
  EXPECT_EQ(open_status(bytes), CueStatus::header_corrupt);
  bytes = sample_cue();
  bytes[cue::header::payload_size + 3] = 0x7F;  // a payload of 2 GiB: more than the file has
  reseal(bytes);
  EXPECT_EQ(open_status(bytes), CueStatus::truncated);
}

TEST(CueCorrupt, TooBigForTheBoard) {
  const auto bytes = sample_cue();
  cue::Capacities small;
  small.slots_per_channel = 1;
  EXPECT_EQ(open_status(bytes, small), CueStatus::exceeds_board);
  small = {};
  small.segment_capacity = 0;
  EXPECT_EQ(open_status(bytes, small), CueStatus::exceeds_board);
  small = {};
  small.lookahead_capacity = 16;  // Dmin− of 20 ticks needs 21
  EXPECT_EQ(open_status(bytes, small), CueStatus::exceeds_board);
  small.lookahead_capacity = 32;
  EXPECT_EQ(open_status(bytes, small), CueStatus::ok);
}

// Patches one payload byte (offset from the payload start), reseals, opens.
CueStatus with_payload_byte(std::size_t payload_offset, std::uint8_t value) {
  auto bytes = sample_cue();
  bytes[cue::kHeaderSize + payload_offset] = value;
  reseal(bytes);
  return open_status(bytes);
}

TEST(CueCorrupt, ConfigurationOutOfRange) {
  using namespace cue::config;
  EXPECT_EQ(with_payload_byte(tick_hz + 1, 0), CueStatus::ok);  // 50 = 0x0032: the high byte is 0 already
  auto zero_rate = sample_cue();
  zero_rate[cue::kHeaderSize + tick_hz] = 0;
  zero_rate[cue::kHeaderSize + tick_hz + 1] = 0;
  reseal(zero_rate);
  EXPECT_EQ(open_status(zero_rate), CueStatus::bad_config);
  EXPECT_EQ(with_payload_byte(threshold + 1, 0x80), CueStatus::bad_config);  // negative
  EXPECT_EQ(with_payload_byte(flags + 1, 0x01), CueStatus::bad_config);      // an unknown flag
  EXPECT_EQ(with_payload_byte(priority + 1, 3), CueStatus::bad_config);      // emotion twice
  EXPECT_EQ(with_payload_byte(priority, 6), CueStatus::bad_config);          // no such channel
  EXPECT_EQ(with_payload_byte(visemes, 1), CueStatus::bad_config);           // no stored table in v1
  EXPECT_EQ(with_payload_byte(dmin_offset + 4 * 5, 21), CueStatus::bad_config);  // above the declared lookahead
  EXPECT_EQ(with_payload_byte(dmin_onset + 3, 1), CueStatus::bad_config);        // 2^24 ticks
  EXPECT_EQ(with_payload_byte(conflicts, 20), CueStatus::bad_config);            // muscle 20
  EXPECT_EQ(with_payload_byte(conflicts + 1, 0), CueStatus::bad_config);         // muscle 0
  EXPECT_EQ(with_payload_byte(conflict_count, 0), CueStatus::bad_config);        // the section size disagrees
  EXPECT_EQ(with_payload_byte(size(kDefaultConflicts.count) - 1, 1), CueStatus::bad_config);  // reserved not 0
}

TEST(CueCorrupt, MovementOutOfRange) {
  const std::size_t m0 = cue::config::size(kDefaultConflicts.count);  // first movement record
  using namespace cue::movement;
  EXPECT_EQ(with_payload_byte(m0 + channel, 6), CueStatus::bad_movement);
  EXPECT_EQ(with_payload_byte(m0 + target_count, 41), CueStatus::bad_movement);
  EXPECT_EQ(with_payload_byte(m0 + target_count, 200), CueStatus::bad_movement);
  EXPECT_EQ(with_payload_byte(m0 + end + 3, 0x80), CueStatus::bad_movement);   // end < start
  EXPECT_EQ(with_payload_byte(m0 + onset, 100), CueStatus::bad_movement);      // onset + offset > duration
  EXPECT_EQ(with_payload_byte(m0 + 24 + start, 200), CueStatus::bad_movement);  // starts after the next one
  EXPECT_EQ(with_payload_byte(m0 + targets, 40), CueStatus::bad_movement);      // parameter 40
  EXPECT_EQ(with_payload_byte(m0 + targets + 3, 0), CueStatus::bad_movement);   // parameters not increasing
  EXPECT_EQ(with_payload_byte(m0 + targets + 2, 0x50), CueStatus::bad_movement);  // 0x5028 > 1.0
}

TEST(CueCorrupt, SegmentOutOfRange) {
  const std::size_t s0 = cue::config::size(kDefaultConflicts.count) + 8 * 24;
  using namespace cue::segment;
  EXPECT_EQ(with_payload_byte(s0 + viseme, 15), CueStatus::bad_segment);
  EXPECT_EQ(with_payload_byte(s0 + flags, 2), CueStatus::bad_segment);
  EXPECT_EQ(with_payload_byte(s0 + 12 + start + 1, 0), CueStatus::bad_segment);  // starts before the last ends
  EXPECT_EQ(with_payload_byte(s0 + end + 3, 0x80), CueStatus::bad_segment);      // ends before it starts
  EXPECT_EQ(with_payload_byte(s0 + viseme, 14), CueStatus::ok);
}

TEST(CueCorrupt, ASourceOverAnUnopenedCueIsEmpty) {
  auto bytes = sample_cue();
  bytes.pop_back();
  auto c = std::make_unique<cue::Cue>();
  ASSERT_NE(c->open(bytes.data(), bytes.size(), {}), CueStatus::ok);
  cue::CueSource source(*c);
  EXPECT_EQ(source.peek_movement(), nullptr);
  EXPECT_EQ(source.peek_segment(), nullptr);
}

TEST(CueLoad, APlanTheEngineRefusesIsBadInput) {
  // Well-formed records, but the second emotion movement is nested in the
  // first (paper §5.2): only the engine knows; loading says so, exit 2.
  cue::CuePlan plan = sample_plan();
  plan.movements.clear();
  MovementSpec outer;
  outer.channel = Channel::emotion;
  outer.start = 0;
  outer.end = 100;
  outer.target[0] = 8000;
  MovementSpec inner = outer;
  inner.start = 10;
  inner.end = 50;
  plan.movements = {outer, inner};
  cue::Needs needs;
  needs.slots = 2;
  needs.lookahead = 20;
  const auto bytes = cue::encode_cue(plan, needs);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  const std::string path = write_temp(*bytes, "nested.cue");
  compose::LoadedScript loaded;
  std::ostringstream err;
  EXPECT_EQ(compose::load_for_run(path, {}, loaded, err), firmware::kExitBadInput);
  EXPECT_EQ(err.str(), path + ":1:1: error: cue: the engine refuses its plan: movement nested inside the previous one\n");
  fs::remove(path);
}

class NullSink final : public hal::FrameSink {
 public:
  bool write(const Frame&) override { return true; }
};

// Opens a cue and, if it opens, plays it: whatever the bytes, a status and
// never undefined behaviour (ASan/UBSan builds check the latter).
void open_and_play(const std::uint8_t* data, std::size_t size) {
  auto c = std::make_unique<cue::Cue>();
  if (c->open(data, size, {}) != CueStatus::ok) return;
  auto engine = std::make_unique<Engine<>>();
  if (!ok(engine->configure(c->config()))) return;
  cue::CueSource source(*c);
  NullSink sink;
  const Tick last = c->last_tick() < 2000 ? c->last_tick() : 2000;
  (void)firmware::run_to_end(*engine, source, last, sink);
}

TEST(CueFuzz, RandomMutationsNeverMisbehave) {
  const auto original = sample_cue();
  std::mt19937 rng(20261216);  // fixed: the same mutations every run
  int opened = 0;
  for (int round = 0; round < 20000; ++round) {
    auto b = original;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      switch (rng() % 4) {
        case 0: b[rng() % b.size()] = static_cast<std::uint8_t>(rng()); break;
        case 1: b.resize(rng() % (b.size() + 1)); break;
        case 2: b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng() % (b.size() + 1)), static_cast<std::uint8_t>(rng())); break;
        default: if (!b.empty()) b.erase(b.begin() + static_cast<std::ptrdiff_t>(rng() % b.size())); break;
      }
      if (b.empty()) b.push_back(0);
    }
    // Half the time past the CRCs, to reach the field checks and the engine.
    if (round % 2 == 0 && b.size() >= cue::kHeaderSize) reseal(b);
    auto c = std::make_unique<cue::Cue>();
    if (c->open(b.data(), b.size(), {}) == CueStatus::ok) ++opened;
    open_and_play(b.data(), b.size());
  }
  EXPECT_GT(opened, 10);  // some mutations survive the checks and are played
}

}  // namespace
}  // namespace mien
