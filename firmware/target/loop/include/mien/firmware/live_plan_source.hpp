// A plan that grows while the loop runs (mien serve): the session thread
// pushes items through a single-producer single-consumer ring (lock-free,
// the engine's RingBuffer); the tick side drains it into fixed pending
// stores kept sorted by start, and hands the feeder the earliest item, as
// ArrayPlanSource does. Nothing on the tick side allocates.
//
// Items carry a tag (the session's request serial). A cancel item removes,
// from the pending stores, the items of tags >= its tag that start at or
// after its tick: queued requests are dropped, what the engine already
// holds plays on (the session adds a release movement for a running one).
// A cancel with a channel mask removes only the movements of its own tag
// on those channels, from its tick on: the idle life's (kIdleTag: its
// blinks, gaze and head drift) and a say's auto signals yield to a request
// that comes after them.
//
// A cut item (barge-in) is handed to the feeder for EngineCore::cut_speech
// before anything queued after it is drained; a cut that comes too late
// for its ticks (a starved tick thread) is moved to the first tick the
// engine can still change, and counted.
//
// Lateness and order: an item the engine would refuse (a movement starting
// before the head, or not after the last one taken on its channel, or on a
// channel whose slots are full; a segment within the lip window of a tick
// already evaluated, or before the last one's end) is dropped and counted
// rather than handed over, so neither a late nor a wrong session ever stops
// the loop. The session places items so that this does not happen while
// the tick thread keeps up (docs/live.md).
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "mien/engine/engine.hpp"
#include "mien/engine/ring.hpp"
#include "mien/firmware/plan_source.hpp"

namespace mien::firmware {

struct LiveItem {
  enum class Kind : std::uint8_t { movement, segment, cancel, cut };
  Kind kind = Kind::movement;
  std::uint8_t idle_channels = 0;  // cancel: 0, or bit index(c) per channel whose items of `tag` it removes
  std::uint32_t tag = 0;    // request serial (cancel: the first tag it removes); kIdleTag: the idle life's
  Tick cancel_from = 0;     // cancel: movements starting at or after this tick
  std::int32_t cancel_segments_from = 0;  // cancel: segments starting at or after this, Q8 ticks
  MovementSpec movement{};  // kind movement
  LipSegment segment{};     // kind segment
  SpeechCut cut{};          // kind cut
};

inline constexpr std::uint32_t kIdleTag = 0;  // requests count from 1
inline constexpr std::size_t kLiveQueueItems = 512;      // in flight from the session to the tick side
inline constexpr std::size_t kLivePendingMovements = 256;  // admitted by the source, not yet by the engine
inline constexpr std::size_t kLivePendingSegments = 512;

struct LiveCounters {
  std::uint32_t late_movements = 0;  // dropped: start < the engine's head when they arrived
  std::uint32_t late_segments = 0;   // dropped: within the lip window of an evaluated tick
  std::uint32_t cancelled = 0;       // removed by cancel items, and pending segments a cut drops
  std::uint32_t refused = 0;         // dropped: out of order on their channel, or no slot free
  // Cancels that arrived with the engine's head past their tick: it may
  // have taken what they meant to remove (a replay, whose head is exactly
  // at the recorded tick, then differs from the live run).
  std::uint32_t late_cancels = 0;
  std::uint32_t late_cuts = 0;       // speech cuts moved later: the engine had emitted their tick
};

class LivePlanSource final : public PlanSource {
 public:
  // engine: the one this source feeds (read for its head and lip window).
  explicit LivePlanSource(const EngineCore& engine) : engine_(&engine) {}

  // Session side (one thread). false: the ring is full, nothing was pushed.
  bool push(const LiveItem& item) { return queue_.push(item); }
  std::size_t queue_free() const { return queue_.capacity() - queue_.size(); }
  // Tick side's view, published for the session: the engine's head tick as
  // of the last peek, and the counters.
  Tick head() const { return head_.load(std::memory_order_acquire); }
  LiveCounters counters() const;
  // The start of the last movement the engine took on channel c (-1: none
  // yet): what an interrupt can no longer remove there, only release.
  Tick taken_start(Channel c) const { return taken_start_[index(c)].load(std::memory_order_acquire); }

  // Tick side.
  const MovementSpec* peek_movement() override;
  void take_movement() override;
  const LipSegment* peek_segment() override;
  void take_segment() override;
  const SpeechCut* peek_cut() override;
  void take_cut() override;
  std::size_t pending_movements() const { return movement_count_; }
  std::size_t pending_segments() const { return segment_count_; }

 private:
  struct PendingMovement {
    MovementSpec spec;
    std::uint32_t tag;
  };
  struct PendingSegment {
    LipSegment segment;
    std::uint32_t tag;
  };
  void drain();
  bool insert_movement(const LiveItem& item);
  bool insert_segment(const LiveItem& item);
  void cancel(const LiveItem& item);
  static bool cancels(const LiveItem& item, const PendingMovement& m);
  void drop_late();
  void drop_refused();

  const EngineCore* engine_;
  RingBuffer<LiveItem, kLiveQueueItems> queue_{};
  PendingMovement movements_[kLivePendingMovements]{};  // sorted by start, arrival order among equals
  std::size_t movement_count_ = 0;
  PendingSegment segments_[kLivePendingSegments]{};  // sorted by start
  std::size_t segment_count_ = 0;
  std::atomic<Tick> head_{0};
  std::atomic<std::uint32_t> late_movements_{0};
  std::atomic<std::uint32_t> late_segments_{0};
  std::atomic<std::uint32_t> cancelled_{0};
  std::atomic<std::uint32_t> refused_{0};
  std::atomic<std::uint32_t> late_cancels_{0};
  std::atomic<std::uint32_t> late_cuts_{0};
  SpeechCut cut_{};
  bool have_cut_ = false;  // cut_ waits for the feeder; nothing after it is drained
  std::atomic<Tick> taken_start_[kChannelCount] = {-1, -1, -1, -1, -1, -1};  // last_start_, published
  Tick last_start_[kChannelCount] = {};   // of the last movement taken per channel
  Tick last_end_[kChannelCount] = {};
  bool taken_[kChannelCount] = {};
  std::int32_t last_segment_end_ = 0;     // Q8 ticks
};

}  // namespace mien::firmware
