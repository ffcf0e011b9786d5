// Idle life: the engine's generators (random blinks, idle gaze, head drift;
// engine/include/mien/engine/generators.hpp) run as one stream for the
// whole session and are drawn from over a rolling window ahead of the tick,
// so the face is alive whenever it serves, between and around requests.
//
// As a script's generated movements keep clear of its scripted ones, the
// idle ones keep clear of what requests queue: the generators see the
// requests' movements (IdleView::next_scripted: a look holds the gaze and
// the head until the next), blink at the speaking rate while speech is
// queued, and an idle movement that would break a channel's order against
// them is left out. A request that comes after the idle movements of its
// channels were planned takes over: those from its start on are dropped
// (yield_idle, here and in the source through a cancel item with a channel
// mask), and a running one plays into it as a movement followed early does
// (paper §5.2). A say's own blinks and the idle ones then share one budget.
//
// Determinism: the stream is seeded from the session's seed, and drawn from
// only in plan_idle(now), which the runner records with its tick; a replay
// makes the same calls in the same order, so the same movements.
#include <algorithm>
#include <cstdlib>

#include "mien/live/session.hpp"

namespace mien::live {

class Session::IdleView final : public PlanContext {
 public:
  explicit IdleView(const Session& s) : s_(&s) {}

  // Speech queued over tick t (rests excepted; pauses under 0.3 s bridged).
  bool speaking(Tick t) const override {
    const std::int64_t t8 = static_cast<std::int64_t>(t) * 256;
    const std::int64_t bridge = 256LL * s_->options_.engine.tick_hz * 3 / 10;
    for (const auto& [seg, tag] : s_->segments_) {
      if (seg.viseme == Viseme::sil) continue;
      if (seg.start <= t8 + bridge && t8 < seg.end + bridge) return true;
    }
    return false;
  }

  // The first request's movement on channel c that ends after tick t.
  bool next_scripted(Channel c, Tick t, Tick& start, Tick& end) const override {
    for (const Queued& q : s_->channels_[index(c)]) {
      const Tick e = q.natural_end > 0 ? q.natural_end : q.end;
      if (q.idle || e <= t) continue;
      start = q.start;
      end = e;
      return true;
    }
    return false;
  }

 private:
  const Session* s_;
};

void Session::plan_idle(Tick now) {
  if (!options_.idle_life) return;
  if (!idle_) {
    idle_view_ = std::make_shared<IdleView>(*this);
    GeneratorConfig config;
    config.seed = options_.engine.seed;
    // With the engine's reflex the idle gaze's targets go out as world
    // directions; without it they are angles in the head (the session
    // knows no future head to plan pursuit steps against).
    config.vor = options_.engine.vor;
    config.tick_hz = options_.engine.tick_hz;
    config.end = kMaxMovementEndTick - 1;  // as long as the session lasts
    for (const Tick d : options_.engine.dmin_offset) config.lookahead = std::max(config.lookahead, d);
    idle_ = std::make_unique<Generators>();
    idle_->configure(config, *idle_view_);
  }
  const Tick to = now + options_.lookahead_ticks + idle_window();
  for (;;) {
    if (!idle_have_) idle_have_ = idle_->next(idle_next_);
    if (!idle_have_ || idle_next_.start >= to) break;
    idle_have_ = false;
    offer_idle(idle_next_, now);
  }
  idle_to_ = to;
  pump();
}

// An idle movement joins the queue if it keeps its channel's order (paper
// §5.2) and a slot, and keeps clear of the requests' movements there;
// otherwise it is left out, as a script's generated misfits are.
void Session::offer_idle(const MovementSpec& drawn, Tick now) {
  if (drawn.start < now) return;  // the session fell behind (a starved thread): too late to show
  auto& q = channels_[index(drawn.channel)];
  Tick st = 0, en = 0;
  if (idle_view_->next_scripted(drawn.channel, drawn.start, st, en) && st < drawn.end) return;
  MovementSpec m = drawn;
  // The head drift after a request held to a drift piece's far end (commit:
  // the stretch and its rest), or after a drift piece stretched so: its
  // pieces end after it, as the request did. A chain piece only holds its
  // targets until the next takes over, so its end matters only to the
  // channel's order (a blink or a saccade is not stretched: left out).
  if (m.channel == Channel::head && !q.empty() && m.start > q.back().start && m.end <= q.back().end) {
    m.end = q.back().end + 1;
    // After a request's rest the chain starts again from rest, its first
    // piece planned to rise over its onset (paper §4); it follows the rest
    // instead (§5.2), which would rise in a tenth of that and hold: the
    // onset that makes the rise last as planned (the rest's offset paces
    // the falls the same way, stretch_rests).
    if (!q.back().idle) {
      std::int32_t largest = 0;
      for (std::size_t p = 0; p < kParamCount; ++p) largest = std::max<std::int32_t>(largest, std::abs(m.target[p]));
      m.onset = std::max(m.onset, mien::detail::concatenated_duration(m.onset, largest, m.end - m.start - m.offset));
    }
  }
  if (!q.empty() && (m.start <= q.back().start || m.end <= q.back().end)) return;
  if (m.end > kMaxMovementEndTick || held_at(q, m.start) > options_.slots_per_channel) return;
  const bool blocking = blocks(m, q);
  q.push_back({m.start, m.end, m.offset, firmware::kIdleTag, false, true, 0, blocking});
  for (std::size_t i = 0; i < 3; ++i) q.back().drift[i] = m.target[index(Param::head_pitch) + i];
  q.back().drift_onset = m.onset;
  firmware::LiveItem item;
  item.kind = firmware::LiveItem::Kind::movement;
  item.tag = firmware::kIdleTag;
  item.movement = m;
  outbox_.push_back(item);
}

void Session::yield_idle(std::vector<Queued>& queue, const MovementSpec& m, std::array<Tick, kChannelCount>& yields) const {
  const auto before = queue.size();
  std::erase_if(queue, [&](const Queued& q) { return q.idle && q.start >= m.start; });
  Tick& y = yields[index(m.channel)];
  if (queue.size() != before) y = std::min(y, m.start);
}

// What yield_idle dropped, from the outbox and from the source's stores.
void Session::cancel_idle(const std::array<Tick, kChannelCount>& yields) {
  for (std::size_t c = 0; c < kChannelCount; ++c)
    if (yields[c] != kMaxMovementEndTick) cancel_movements(firmware::kIdleTag, static_cast<Channel>(c), yields[c]);
}

void Session::cancel_movements(std::uint32_t tag, Channel c, Tick from) {
  std::erase_if(outbox_, [&](const firmware::LiveItem& i) {
    return i.kind == firmware::LiveItem::Kind::movement && i.tag == tag && i.movement.channel == c && i.movement.start >= from;
  });
  firmware::LiveItem cancel;
  cancel.kind = firmware::LiveItem::Kind::cancel;
  cancel.tag = tag;
  cancel.idle_channels = static_cast<std::uint8_t>(1u << index(c));
  // From now at the earliest: a request placed behind now (early_base)
  // starts after every movement queued on its channel up to now, so none
  // is left to cancel before it, and the cancel then reaches the tick side
  // ahead of its head (the placement's fence), never late.
  cancel.cancel_from = std::max(from, now());
  outbox_.push_back(cancel);
}

}  // namespace mien::live
