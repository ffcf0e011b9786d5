#include "chunk_source.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "heap_probe.hpp"
#include "mien/compose/session.hpp"

namespace mien::soak {
namespace {

namespace fs = std::filesystem;

bool same_config(const EngineConfig& a, const EngineConfig& b) {
  return a.tick_hz == b.tick_hz && a.priority == b.priority && a.threshold == b.threshold &&
         a.dmin_onset == b.dmin_onset && a.dmin_offset == b.dmin_offset && a.conflicts.pairs == b.conflicts.pairs &&
         a.conflicts.count == b.conflicts.count && a.visemes == b.visemes && a.resolution == b.resolution;
}

bool write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return static_cast<bool>(f.flush());
}

}  // namespace

ChunkSource::ChunkSource(const SoakOptions& o, InvariantChecker*& checker, std::ostream& err)
    : options_(o),
      generator_(o.seed, GeneratorOptions{o.chunk_seconds * kHz, o.espeak, true}),
      target_ticks_(static_cast<Tick>(o.minutes * 60 * kHz)),
      checker_(checker),
      err_(err) {
  for (ChunkBuffer& b : buffers_) {
    b.movements.reserve(kChunkMovements);
    b.segments.reserve(kChunkSegments);
  }
  history_.reserve(kChunkHistory + 1);
  leaked_.reserve(options_.inject_leak_bytes > 0 ? 100000 : 0);
  heap_samples_.reserve(static_cast<std::size_t>(target_ticks_ / (o.chunk_seconds * kHz)) + 16);
}

bool ChunkSource::load_next() {
  if (finished_ || failed_) return false;
  ChunkBuffer* free = nullptr;
  for (ChunkBuffer& b : buffers_) {
    if (b.busy && b.exhausted()) b.busy = false;
    if (!b.busy && free == nullptr) free = &b;
  }
  if (free == nullptr || history_.size() >= kChunkHistory) return false;  // asked again next tick
  ChunkInfo info;
  info.index = loaded_;
  info.offset = next_offset_;
  if (!load(info, *free)) {
    failed_ = true;
    return false;
  }
  info.last = next_offset_ - 1;
  history_.push_back(std::move(info));
  ++loaded_;
  if (!options_.replay.empty() || next_offset_ >= target_ticks_) finished_ = true;
  // The chunk's temporaries are gone; the buffers keep their capacity.
  if (loaded_ > kWarmupChunks) heap_samples_.push_back(heap_in_use());
  if (options_.inject_leak_bytes > 0) leaked_.push_back(std::make_unique<char[]>(options_.inject_leak_bytes));
  if (std::getenv("MIEN_SOAK_HEAP") != nullptr) err_ << "soak: heap after chunk " << loaded_ - 1 << ": " << heap_in_use() << '\n';
  return true;
}

bool ChunkSource::load(ChunkInfo& info, ChunkBuffer& b) {
  if (options_.replay.empty()) {
    char stem[64];
    std::snprintf(stem, sizeof stem, "seed%llu-chunk%06zu", static_cast<unsigned long long>(options_.seed),
                  info.index);
    const GeneratedChunk g = generator_.chunk(info.index, stem);
    const fs::path dir(options_.out_dir);
    for (const GeneratedFile& f : g.files) {
      info.files.push_back((dir / f.name).string());
      if (!write_file(dir / f.name, f.content)) return refused(info, "cannot write " + info.files.back());
    }
    info.path = (dir / (std::string(stem) + ".xml")).string();
    info.files.push_back(info.path);
    if (!write_file(info.path, g.script)) return refused(info, "cannot write " + info.path);
  } else {
    info.path = options_.replay;
  }
  compose::LoadedScript loaded;
  std::ostringstream diagnostics;
  if (compose::load_for_run(info.path, {}, loaded, diagnostics) != firmware::kExitOk)
    return refused(info, "the front-end refused a generated script:\n" + diagnostics.str());
  warnings_ += loaded.script.warnings.size() + loaded.speech.warnings.size();
  const script::Script& s = loaded.script;
  if (loaded_ == 0) config_ = s.config;
  else if (!same_config(config_, s.config)) return refused(info, "its CONFIG differs from the first chunk's");
  if (s.config.tick_hz != kHz) return refused(info, "the soak runs at 100 Hz");
  b.busy = true;
  b.index = info.index;
  b.movements.clear();
  b.segments.clear();
  b.next_movement = b.next_segment = 0;
  for (const script::SourcedMovement& m : s.movements) {
    MovementSpec spec = m.spec;
    spec.start += info.offset;
    spec.end += info.offset;
    b.movements.push_back(spec);
  }
  for (LipSegment seg : s.segments) {
    seg.start += info.offset * 256;
    seg.end += info.offset * 256;
    b.segments.push_back(seg);
  }
  movement_count_ += b.movements.size();
  segment_count_ += b.segments.size();
  // The next chunk starts after this one's last tick and after its last
  // movement's end (a generated one may end after the script's last tick).
  Tick end = s.last_tick;
  for (const script::SourcedMovement& m : s.movements) end = std::max(end, m.spec.end);
  next_offset_ = info.offset + end + 1;
  return true;
}

bool ChunkSource::refused(const ChunkInfo& info, const std::string& why) {
  err_ << "soak: chunk " << info.index << " of seed " << options_.seed << " (" << info.path << "): " << why << '\n';
  return false;
}

}  // namespace mien::soak
