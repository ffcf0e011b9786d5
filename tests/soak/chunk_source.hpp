// The soak's plan source: generated script chunks played back to back as
// one plan, each loaded when the feeder first asks past what is loaded, into
// buffers reserved once (soak_runner.cpp runs it; docs/reliability.md, "Soak").
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "invariants.hpp"
#include "mien/firmware/plan_source.hpp"
#include "script_generator.hpp"
#include "soak_runner.hpp"

namespace mien::soak {

constexpr int kHz = 100;
// Fixed capacities of a chunk's plan, reserved once: the heap then holds
// the same whatever a chunk contains, and growth means a leak. A generated
// 30 s chunk has a few hundred movements and segments.
constexpr std::size_t kChunkMovements = 4096;
constexpr std::size_t kChunkSegments = 8192;
constexpr std::size_t kBuffers = 3;       // playing, its segments' tail, the next
constexpr std::size_t kChunkHistory = 8;  // chunks whose ticks may still be emitted
constexpr std::size_t kWarmupChunks = 2;  // heap figures from the third chunk on
constexpr std::size_t kWarmupTicks = 500; // left out of the first tenth's median

struct ChunkInfo {
  std::size_t index = 0;
  Tick offset = 0;  // absolute tick of the chunk's tick 0
  Tick last = 0;    // absolute
  std::string path;
  std::vector<std::string> files;  // the script and its TextGrids
};

struct ChunkBuffer {
  bool busy = false;
  std::size_t index = 0;
  std::vector<MovementSpec> movements;
  std::vector<LipSegment> segments;
  std::size_t next_movement = 0, next_segment = 0;
  bool exhausted() const { return next_movement == movements.size() && next_segment == segments.size(); }
};

// The chunks as one plan: movements and segments in absolute ticks, loaded
// when the feeder first asks past what is loaded.
class ChunkSource final : public firmware::PlanSource {
 public:
  ChunkSource(const SoakOptions& o, InvariantChecker*& checker, std::ostream& err);

  const MovementSpec* peek_movement() override {
    for (;;) {
      if (ChunkBuffer* b = first_with([](const ChunkBuffer& x) { return x.next_movement < x.movements.size(); }))
        return &b->movements[b->next_movement];
      if (!load_next()) return nullptr;
    }
  }
  void take_movement() override {
    ChunkBuffer* b = first_with([](const ChunkBuffer& x) { return x.next_movement < x.movements.size(); });
    if (checker_ != nullptr) checker_->on_movement(b->movements[b->next_movement]);
    ++b->next_movement;
  }
  const LipSegment* peek_segment() override {
    for (;;) {
      if (ChunkBuffer* b = first_with([](const ChunkBuffer& x) { return x.next_segment < x.segments.size(); }))
        return &b->segments[b->next_segment];
      if (!load_next()) return nullptr;
    }
  }
  void take_segment() override {
    ++first_with([](const ChunkBuffer& x) { return x.next_segment < x.segments.size(); })->next_segment;
  }

  // Loads the first chunk (the engine is configured from it).
  bool prime() { return load_next(); }
  const EngineConfig& config() const { return config_; }
  bool failed() const { return failed_; }
  // The run's last tick once the last chunk is loaded, else "not yet known".
  Tick last_tick() const { return finished_ ? next_offset_ - 1 : std::numeric_limits<Tick>::max(); }
  std::size_t chunks_loaded() const { return loaded_; }
  std::uint64_t movements() const { return movement_count_; }
  std::uint64_t segments() const { return segment_count_; }
  std::uint64_t warnings() const { return warnings_; }
  const std::vector<std::size_t>& heap_samples() const { return heap_samples_; }

  const ChunkInfo* chunk_at(Tick k) const {
    for (const ChunkInfo& c : history_)
      if (c.offset <= k && k <= c.last) return &c;
    return nullptr;
  }
  // Every tick up to `emitted` has been checked: the files of chunks before it go.
  void checked_up_to(Tick emitted) {
    while (!history_.empty() && history_.front().last < emitted) {
      if (options_.replay.empty())
        for (const std::string& f : history_.front().files) {
          std::error_code ec;
          std::filesystem::remove(f, ec);
        }
      history_.erase(history_.begin());
    }
  }

 private:
  template <class Pred>
  ChunkBuffer* first_with(Pred pred) {
    ChunkBuffer* best = nullptr;
    for (ChunkBuffer& b : buffers_)
      if (b.busy && pred(b) && (best == nullptr || b.index < best->index)) best = &b;
    return best;
  }

  bool load_next();
  // Writes a generated chunk's files (or takes the replay file), loads it as
  // every command does and copies its plan, offset, into b.
  bool load(ChunkInfo& info, ChunkBuffer& b);
  bool refused(const ChunkInfo& info, const std::string& why);

  const SoakOptions& options_;
  ScriptGenerator generator_;
  Tick target_ticks_;
  InvariantChecker*& checker_;
  std::ostream& err_;
  std::array<ChunkBuffer, kBuffers> buffers_;
  std::vector<ChunkInfo> history_;
  std::vector<std::size_t> heap_samples_;
  std::vector<std::unique_ptr<char[]>> leaked_;  // --inject-leak
  EngineConfig config_{};
  Tick next_offset_ = 0;
  std::size_t loaded_ = 0;
  bool finished_ = false;
  bool failed_ = false;
  std::uint64_t movement_count_ = 0, segment_count_ = 0, warnings_ = 0;
};


}  // namespace mien::soak
