// What the engine's observer (mien/engine/observer.hpp) shows of one emitted
// tick, gathered for the soak checks: each channel's own values and its
// values after the resolver, the resolver's block masks for that tick (the
// head learnt them L ticks earlier), and the frame. The recorder only
// copies (about 1 KiB a tick, no allocation), so the per-tick time measured
// around EngineCore::step() stays the engine's; the checks run afterwards.
#pragma once
#include <array>
#include <cstdint>

#include "mien/engine/engine.hpp"
#include "mien/engine/observer.hpp"

namespace mien::soak {

struct TickRecord {
  Tick tick = 0;
  ChannelValues own{};       // rows of channels not in live are 0
  ChannelValues resolved{};  // the same after the resolver
  std::uint32_t live = 0;    // bit c: channel c had something under way
  std::array<std::uint64_t, kChannelCount> blocked{};  // the resolver's blocks at this tick, per channel
  std::array<std::uint8_t, kParamCount> ceiling{};     // graded resolution: the ring's ceiling (Q8, 255 = 1)
  bool blocks_known = false;  // the head recorded this tick's blocks (false: the lookahead lost it)
  Frame frame{};
};

class TickRecorder final : public EngineObserver {
 public:
  void on_head(Tick h, const std::array<std::uint64_t, kChannelCount>& active, const LookaheadEntry& entry) override;
  void on_channel_values(Tick k, const ChannelValues& own, std::uint32_t live) override;
  void on_emit(Tick k, const ChannelValues& resolved, std::uint32_t live, const Frame& frame) override;

  // The last emitted tick's record; emitted() says whether the last step emitted one.
  const TickRecord& record() const { return record_; }
  bool take_emitted() {
    const bool e = emitted_;
    emitted_ = false;
    return e;
  }

 private:
  // Blocks by head tick; the application engine's lookahead is at most 1023 ticks.
  static constexpr std::size_t kRing = 1024;
  struct HeadBlocks {
    Tick tick = -1;
    std::array<std::uint64_t, kChannelCount> blocked{};
    std::array<std::uint8_t, kParamCount> ceiling{};
  };
  std::array<HeadBlocks, kRing> heads_{};
  TickRecord record_{};
  bool emitted_ = false;
};

}  // namespace mien::soak
