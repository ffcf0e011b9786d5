#include "tick_recorder.hpp"

namespace mien::soak {
namespace {

// Rows of channels with nothing under way hold no values (observer.hpp): 0.
void copy_live(const ChannelValues& from, std::uint32_t live, ChannelValues& to) {
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (((live >> c) & 1u) != 0) to[c] = from[c];
    else to[c].fill(0);
  }
}

}  // namespace

void TickRecorder::on_head(Tick h, const std::array<std::uint64_t, kChannelCount>&, const LookaheadEntry& entry) {
  HeadBlocks& b = heads_[static_cast<std::size_t>(h) % kRing];
  b.tick = h;
  for (std::size_t c = 0; c < kChannelCount; ++c) b.blocked[c] = entry.blocked[c].get();
  b.ceiling = entry.ceiling;
}

void TickRecorder::on_channel_values(Tick k, const ChannelValues& own, std::uint32_t live) {
  record_.tick = k;
  copy_live(own, live, record_.own);
}

void TickRecorder::on_emit(Tick k, const ChannelValues& resolved, std::uint32_t live, const Frame& frame) {
  record_.tick = k;
  record_.live = live;
  copy_live(resolved, live, record_.resolved);
  const HeadBlocks& b = heads_[static_cast<std::size_t>(k) % kRing];
  record_.blocks_known = b.tick == k;
  record_.blocked = b.blocked;
  record_.ceiling = b.ceiling;
  record_.frame = frame;
  emitted_ = true;
}

}  // namespace mien::soak
