#include "mien/firmware/live_plan_source.hpp"

namespace mien::firmware {

LiveCounters LivePlanSource::counters() const {
  LiveCounters c;
  c.late_movements = late_movements_.load(std::memory_order_relaxed);
  c.late_segments = late_segments_.load(std::memory_order_relaxed);
  c.cancelled = cancelled_.load(std::memory_order_relaxed);
  c.refused = refused_.load(std::memory_order_relaxed);
  c.late_cancels = late_cancels_.load(std::memory_order_relaxed);
  c.late_cuts = late_cuts_.load(std::memory_order_relaxed);
  return c;
}

bool LivePlanSource::insert_movement(const LiveItem& item) {
  if (movement_count_ == kLivePendingMovements) return false;
  std::size_t i = movement_count_;
  for (; i > 0 && movements_[i - 1].spec.start > item.movement.start; --i) movements_[i] = movements_[i - 1];
  movements_[i] = {item.movement, item.tag};
  ++movement_count_;
  return true;
}

bool LivePlanSource::insert_segment(const LiveItem& item) {
  if (segment_count_ == kLivePendingSegments) return false;
  std::size_t i = segment_count_;
  for (; i > 0 && segments_[i - 1].segment.start > item.segment.start; --i) segments_[i] = segments_[i - 1];
  segments_[i] = {item.segment, item.tag};
  ++segment_count_;
  return true;
}

bool LivePlanSource::cancels(const LiveItem& item, const PendingMovement& m) {
  if (m.spec.start < item.cancel_from) return false;
  if (item.idle_channels == 0) return m.tag >= item.tag;
  return m.tag == item.tag && ((item.idle_channels >> index(m.spec.channel)) & 1u) != 0;
}

void LivePlanSource::cancel(const LiveItem& item) {
  // Drained at the feed for the head: what was taken before started at
  // most at head − 1 (movements) or within head − 1's lip window (segments,
  // which a cancel cuts one tick later), so a cancel at or after the head
  // found all it removes still here.
  if (engine_->next_head_tick() > item.cancel_from) late_cancels_.fetch_add(1, std::memory_order_relaxed);
  std::uint32_t removed = 0;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < movement_count_; ++i) {
    const PendingMovement& m = movements_[i];
    if (cancels(item, m)) ++removed;
    else movements_[kept++] = m;
  }
  movement_count_ = kept;
  kept = 0;
  const std::int64_t from8 = item.cancel_segments_from;
  for (std::size_t i = 0; i < segment_count_; ++i) {
    const PendingSegment& s = segments_[i];
    if (item.idle_channels == 0 && s.tag >= item.tag && s.segment.start >= from8) ++removed;
    else segments_[kept++] = s;
  }
  segment_count_ = kept;
  cancelled_.fetch_add(removed, std::memory_order_relaxed);
}

// Pops while both stores have room for whatever the next item is.
void LivePlanSource::drain() {
  LiveItem item;
  while (!have_cut_ && movement_count_ < kLivePendingMovements && segment_count_ < kLivePendingSegments &&
         !queue_.empty() && queue_.pop(item)) {
    switch (item.kind) {
      case LiveItem::Kind::movement: insert_movement(item); break;
      case LiveItem::Kind::segment: insert_segment(item); break;
      case LiveItem::Kind::cancel: cancel(item); break;
      case LiveItem::Kind::cut:
        cut_ = item.cut;
        have_cut_ = true;
        break;
    }
  }
}

// The engine's own admission rules (EngineCore::add_movement, add_segment):
// what fails them now would stop the loop, so it is dropped and counted.
void LivePlanSource::drop_late() {
  const Tick head = engine_->next_head_tick();
  head_.store(head, std::memory_order_release);
  // Behind the head: late, unless the engine admits it there (a movement
  // that blocks nothing, down to the next emitted tick: a look).
  const Tick emit = engine_->next_emit_tick();
  std::size_t late = 0, kept = 0, i = 0;
  for (; i < movement_count_ && movements_[i].spec.start < head; ++i) {
    const MovementSpec& m = movements_[i].spec;
    if (m.start >= emit && engine_->late_admissible(m)) movements_[kept++] = movements_[i];
    else ++late;
  }
  if (late > 0) {
    for (; i < movement_count_; ++i) movements_[kept++] = movements_[i];
    movement_count_ = kept;
    late_movements_.fetch_add(static_cast<std::uint32_t>(late), std::memory_order_relaxed);
  }
  // Beyond the lip window of what the engine evaluated, or speech from
  // rest (EngineCore::segment_admissible), which a cut not yet taken may
  // allow (it ends the speech before it): judged once it is.
  if (have_cut_) return;
  late = 0;
  while (late < segment_count_ &&
         (!engine_->segment_admissible(segments_[late].segment) ||
          (segments_[late].segment.start < last_segment_end_ && !engine_->segment_resumes(segments_[late].segment))))
    ++late;
  if (late > 0) {
    for (std::size_t j = late; j < segment_count_; ++j) segments_[j - late] = segments_[j];
    segment_count_ -= late;
    late_segments_.fetch_add(static_cast<std::uint32_t>(late), std::memory_order_relaxed);
  }
}

// The movements due now that the engine would refuse: not after the last
// one taken on their channel (start and end, paper §5.2), or no slot free.
void LivePlanSource::drop_refused() {
  const Tick head = engine_->next_head_tick();
  while (movement_count_ > 0 && movements_[0].spec.start <= head) {
    const MovementSpec& m = movements_[0].spec;
    const std::size_t c = index(m.channel);
    const bool in_order = !taken_[c] || (m.start > last_start_[c] && m.end > last_end_[c]);
    if (in_order && engine_->movements_held(m.channel) < engine_->slots_per_channel()) return;
    for (std::size_t i = 1; i < movement_count_; ++i) movements_[i - 1] = movements_[i];
    --movement_count_;
    refused_.fetch_add(1, std::memory_order_relaxed);
  }
}

const MovementSpec* LivePlanSource::peek_movement() {
  drain();
  drop_late();
  drop_refused();
  return movement_count_ > 0 ? &movements_[0].spec : nullptr;
}

void LivePlanSource::take_movement() {
  if (movement_count_ == 0) return;
  const std::size_t c = index(movements_[0].spec.channel);
  last_start_[c] = movements_[0].spec.start;
  taken_start_[c].store(last_start_[c], std::memory_order_release);
  last_end_[c] = movements_[0].spec.end;
  taken_[c] = true;
  for (std::size_t i = 1; i < movement_count_; ++i) movements_[i - 1] = movements_[i];
  --movement_count_;
}

const LipSegment* LivePlanSource::peek_segment() {
  drain();
  drop_late();
  // A cut goes in before the segments after it (the feeder takes it first);
  // speech resuming after a cut behind the head goes in at one head only
  // (EngineCore::segment_waits), so a replay's frames are the live ones.
  if (segment_count_ == 0 || have_cut_ || engine_->segment_waits(segments_[0].segment)) return nullptr;
  return &segments_[0].segment;
}

void LivePlanSource::take_segment() {
  if (segment_count_ == 0) return;
  last_segment_end_ = segments_[0].segment.end;
  for (std::size_t i = 1; i < segment_count_; ++i) segments_[i - 1] = segments_[i];
  --segment_count_;
}

// The engine's conditions (EngineCore::cut_speech) met by moving a late
// cut on: from to the next tick to emit, keep_from past the lip window.
const SpeechCut* LivePlanSource::peek_cut() {
  drain();
  if (!have_cut_) return nullptr;
  const Tick emit = engine_->next_emit_tick();
  const std::int64_t window = engine_->lip_horizon();
  if (cut_.from < emit || cut_.keep_from <= window) {
    if (cut_.from < emit) cut_.from = emit < 0 ? 0 : emit;
    if (cut_.keep_from <= window) cut_.keep_from = static_cast<std::int32_t>(window + 1);
    late_cuts_.fetch_add(1, std::memory_order_relaxed);
  }
  return &cut_;
}

// The engine drops every segment starting before keep_from, held or to
// come (EngineCore::cut_speech): those still pending here go with them,
// removed rather than refused as late once the cut has made their speech
// no longer speech from rest (a say placed from rest just before the
// interrupt that cuts it).
void LivePlanSource::take_cut() {
  have_cut_ = false;
  std::size_t cut = 0;
  while (cut < segment_count_ && segments_[cut].segment.start < cut_.keep_from) ++cut;
  if (cut == 0) return;
  for (std::size_t j = cut; j < segment_count_; ++j) segments_[j - cut] = segments_[j];
  segment_count_ -= cut;
  cancelled_.fetch_add(static_cast<std::uint32_t>(cut), std::memory_order_relaxed);
}

}  // namespace mien::firmware
