// A composed request committed (docs/live.md, "Placement", "Idle life"):
// checked against each channel's queue and the engine's slots, the idle
// life yielding to it, then handed to the plan source with its events.
#include <algorithm>

#include "mien/live/session.hpp"
#include "session_detail.hpp"
#include "mien/engine/generators.hpp"

namespace mien::live {

using firmware::LiveItem;

// A request's movements checked against the queue, before it is committed.
struct Session::Placed {
  std::array<std::vector<Queued>, kChannelCount> channels;  // the queue with them
  std::vector<MovementSpec> kept;                           // in the order the source takes them
  std::array<Tick, kChannelCount> yields{};                 // per channel: idle dropped from (kMaxMovementEndTick: none)
  std::array<bool, kChannelCount> stretched{};              // held to a running idle movement's end
  Tick last_end = 0;                                        // the request's, as it was asked for
  struct GaveWay {
    std::uint32_t tag;
    Channel channel;
    Tick from;
  };
  std::vector<GaveWay> gave_way;  // earlier requests' auto signals dropped for it
  std::array<Tick, kChannelCount> shift{};  // ticks its movements there start later: after a bridge (bridge_drift)
  // Per channel: the index in kept of its last movement held to a running
  // idle one's end (-1: none) and that movement's own offset (pace_stretched).
  std::array<int, kChannelCount> last_stretched = [] {
    std::array<int, kChannelCount> a{};
    a.fill(-1);
    return a;
  }();
  std::array<Tick, kChannelCount> stretched_offset{};
  Queued bridged{};  // the head drift piece bridge_drift took over from (its targets, onset and offset)
  bool has_bridged = false;
};

namespace {
constexpr std::int32_t kDriftReach = 1311;  // Q14: the idle drift's widest parameter (head_yaw ±0.08)
constexpr Param kHeadParams[3] = {Param::head_pitch, Param::head_yaw, Param::head_roll};
constexpr Tick kRestFall = 25;  // seconds: the offset of a request's rest the idle drift comes back from
}  // namespace

// A request's movement held to a drift piece's end (commit's stretch)
// follows the one before it on the channel (paper §5.2) where it would
// have risen from rest: a nod's upswing then snapped by 0.09 a tick. Its
// rise (and the fall of the one before it) paced so that the transition
// lasts what the two would have taken from rest, the one's offset and the
// other's onset (detail::concatenated_duration, as the drift's own chain).
void Session::pace_stretched(MovementSpec& spec, Placed& p) const {
  const std::size_t c = index(spec.channel);
  std::int32_t rise = 0, fall = 0;
  Tick transition = std::max<Tick>(1, spec.onset);
  if (p.last_stretched[c] < 0) {  // after the bridge: from the drift's level
    for (const Param q : kHeadParams) rise = std::max<std::int32_t>(rise, spec.target[static_cast<std::size_t>(q)] + kDriftReach);
  } else {
    MovementSpec& before = p.kept[static_cast<std::size_t>(p.last_stretched[c])];
    for (const Param q : kHeadParams) {
      const auto i = static_cast<std::size_t>(q);
      rise = std::max<std::int32_t>(rise, spec.target[i] - before.target[i]);
      fall = std::max<std::int32_t>(fall, before.target[i] - spec.target[i]);
    }
    // From where the one before would have started to fall (its own
    // release), so the upswing peaks when it would have.
    transition += p.stretched_offset[c];
    spec.start = std::max(before.start + 1, spec.start - p.stretched_offset[c]);
    before.offset = mien::detail::concatenated_duration(transition, fall, before.end - before.start - before.onset);
  }
  p.stretched_offset[c] = spec.offset;
  spec.onset = mien::detail::concatenated_duration(transition, rise, spec.end - spec.start - spec.offset);
  p.last_stretched[c] = static_cast<int>(p.kept.size());
}

// A request's head movement that starts inside a running piece of the idle
// drift follows it (paper §5.2): its falls would be paced by the piece's
// offset, which a slow drift makes tens of seconds long (a nod down 0.1
// then moves the head by 0.005). A bridge movement at its start, tick s,
// takes over from the piece for one tick (targets 0 and an onset as long
// as it can be: within 0.002 of the level that tick) and gives the
// request's movement, from s + 1, an offset to fall by: the fall to its
// target (at most its largest target plus the drift's 0.08 yaw) lasts its
// own onset, as a rise from rest would.
bool Session::bridge_drift(std::vector<Queued>& queue, const MovementSpec& spec, std::uint32_t tag, Placed& p) const {
  const std::size_t c = index(spec.channel);
  if (spec.channel != Channel::head || p.shift[c] != 0 || queue.empty()) return false;
  // A drift piece, or a rest the drift came back from (stretch_rests: both slow to fall from).
  const Queued& drift = queue.back();
  if (!drift.idle && drift.offset <= options_.engine.tick_hz) return false;
  const Tick s = spec.start, end = drift.end + 1;
  // Only where the piece runs on for a while (an onset of 4 s or more).
  if (s <= drift.start || end - s < 4 * options_.engine.tick_hz || held_at(queue, s) > options_.slots_per_channel) return false;
  std::int32_t largest = 0;
  for (const Param q : kHeadParams)
    largest = std::max<std::int32_t>(largest, std::abs(spec.target[static_cast<std::size_t>(q)]));
  MovementSpec b;
  b.channel = spec.channel;
  b.start = s;
  b.end = end;
  b.offset = mien::detail::concatenated_duration(std::max<Tick>(1, spec.onset), largest + kDriftReach, end - s - 1);
  b.onset = std::min<Tick>(kMaxDurationTicks, end - s - b.offset);
  p.bridged = drift;
  p.has_bridged = drift.idle || drift.drift_onset > 0;  // a piece, or a return to one (stretch_rests)
  queue.push_back({b.start, b.end, b.offset, tag, false, false, spec.end + 1, false});
  p.kept.push_back(b);
  return true;
}

// Movements the engine holds on a channel when one starting at `start` is
// fed: it, those queued that start within the window before it (fed, not
// started when it is), and the one playing before them. The feeder hands a
// movement over when the head reaches its start, and the engine's next
// emit tick is then the lookahead behind it (EngineCore::retire frees a slot
// once the next movement's start is emitted); one tick more for safety.
std::size_t Session::held_at(const std::vector<Queued>& queue, Tick start) const {
  const Tick window = options_.lookahead_ticks + 1;
  std::size_t held = 1;
  for (auto q = queue.rbegin(); q != queue.rend(); ++q) {
    ++held;
    if (q->start <= start - window) break;
  }
  return held;
}

// What waits for the engine must fit the source's pending stores with
// room to spare: a full store backs the ring up, and a cancel stuck behind
// it would come after the engine took what it cancels.
std::optional<RequestError> Session::check_queue(const Request& r, const script::Script& s, Tick base) {
  std::size_t movements = s.movements.size();
  for (const auto& q : channels_)
    movements += static_cast<std::size_t>(std::count_if(q.begin(), q.end(), [&](const Queued& m) { return m.start >= base; }));
  if (movements <= firmware::kLivePendingMovements / 2 &&
      segments_.size() + s.segments.size() <= firmware::kLivePendingSegments / 2)
    return std::nullopt;
  words_.clear();
  return error_at(r, 1, "too much is queued (" + std::to_string(segments_.size()) + " speech segments, " +
                            std::to_string(movements) + " movements with this request; at most " +
                            std::to_string(firmware::kLivePendingSegments / 2) + " and " +
                            std::to_string(firmware::kLivePendingMovements / 2) + "): wait for an 'ended', or interrupt");
}

RequestError Session::slot_error(const Request& r, const MovementSpec& m) const {
  return error_at(r, 1,
                  std::string("the ") + kChannelNames[index(m.channel)] + " channel would hold more than " +
                      std::to_string(options_.slots_per_channel) + " movements at " +
                      detail::number_text(detail::seconds(m.start, options_.engine.tick_hz)) +
                      " s (session time; the engine's slots a channel, each held from the lookahead before its "
                      "start until the next starts): time it later or use after=");
}

// A request's movement held to a running idle one's end (commit): a rest
// movement (every target 0) from when its own fall would have started, over
// its own offset, so the face shows the request as asked (on the head,
// paced as pace_stretched paces: the fall into it by the movement's
// offset, a rise by its onset); the idle life follows the rest.
void Session::stretch_rests(Placed& p, std::uint32_t tag) const {
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    auto& q = p.channels[c];
    if (!p.stretched[c] || q.empty()) continue;
    const Queued last = q.back();
    MovementSpec rest;
    rest.channel = static_cast<Channel>(c);
    rest.onset = std::max<Tick>(1, last.offset);
    rest.start = std::max(last.start + 1, last.natural_end - last.offset);
    rest.end = last.end + 1;
    // The idle drift comes back from it (offer_idle): its falls are paced
    // by this offset, 25 s (a fall of 0.05 over 1.8 s, as the drift's
    // own; with none they would drop at once). A request's head movement
    // after it takes a bridge (bridge_drift).
    rest.offset = std::max<Tick>(0, std::min<Tick>(kRestFall * options_.engine.tick_hz, rest.end - rest.start - rest.onset));
    if (rest.start + rest.onset >= rest.end || held_at(q, rest.start) > options_.slots_per_channel) continue;
    if (p.last_stretched[c] >= 0) {
      // On the head, after a bridge: back to where the drift piece was
      // going, its rises at the piece's own pace (the head keeps drifting
      // until the chain's next piece takes over from there, as planned).
      MovementSpec& before = p.kept[static_cast<std::size_t>(p.last_stretched[c])];
      std::int32_t rise = 0, fall = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        const auto i = static_cast<std::size_t>(kHeadParams[k]);
        if (p.has_bridged) rest.target[i] = p.bridged.drift[k];
        rise = std::max<std::int32_t>(rise, rest.target[i] - before.target[i]);
        fall = std::max<std::int32_t>(fall, before.target[i] - rest.target[i]);
      }
      // The return lasts until the piece would have been handed over at
      // the latest (the drift's longest step, 5 s, from its start), at
      // least a second; the chain's next piece takes over from where it is.
      Tick transition = rest.onset;
      if (p.has_bridged) {
        transition = std::max<Tick>(options_.engine.tick_hz * 5 / 2, p.bridged.start + 5 * options_.engine.tick_hz - rest.start);
        rest.offset = std::min(p.bridged.offset, rest.offset);
      }
      before.offset = mien::detail::concatenated_duration(transition, fall, before.end - before.start - before.onset);
      rest.onset = mien::detail::concatenated_duration(transition, rise, rest.end - rest.start - rest.offset);
    }
    q.push_back({rest.start, rest.end, rest.offset, tag, false, false, rest.start + std::max<Tick>(1, last.offset)});
    if (p.last_stretched[c] >= 0 && p.has_bridged) {  // a return: the next request's bridge returns there too
      q.back().drift = p.bridged.drift;
      q.back().drift_onset = std::max<Tick>(1, rest.onset);
    }
    p.kept.push_back(rest);
  }
}

// A composed request into the queue and the source: each channel's order
// against what is queued (order), the idle life's yield and stretch, then
// the items and the events (send). Nothing changes when it is refused.
std::optional<RequestError> Session::commit(const Request& r, script::Script& s, Tick base, Tick arrived) {
  std::vector<std::int16_t> audio = std::move(audio_samples_);
  audio_samples_.clear();
  if (auto e = check_queue(r, s, base)) return e;
  base = early_base(s, base);
  Placed p;
  p.channels = channels_;
  p.yields.fill(kMaxMovementEndTick);
  p.last_end = base;
  if (auto e = order(r, s, base, arrived, p)) {
    words_.clear();
    return e;
  }
  stretch_rests(p, static_cast<std::uint32_t>(r.number));
  channels_ = std::move(p.channels);
  cancel_idle(p.yields);
  for (const Placed::GaveWay& g : p.gave_way) cancel_movements(g.tag, g.channel, g.from);
  send(r, s, base, arrived, p);
  if (audio_ && !audio.empty()) audio_(static_cast<std::uint32_t>(r.number), base, std::move(audio));
  return std::nullopt;
}

// Whether m needs the Dmin− lookahead, as EngineCore::late_admissible
// decides: it activates a conflicting parameter, or the movement before it
// on its channel may (conservatively: a release or a rest is blocking).
bool Session::blocks(const MovementSpec& m, const std::vector<Queued>& queue) const {
  if (options_.engine.priority[kChannelCount - 1] == m.channel) return false;
  for (std::size_t p = 0; p < kParamCount; ++p)
    if (m.target[p] != 0 && ((options_.conflicting_params >> p) & 1u) != 0) return true;
  for (auto q = queue.rbegin(); q != queue.rend(); ++q)
    if (q->start < m.start) return q->blocking;
  return false;
}

// The base of a request that needs no lookahead (docs/live.md, "Latency"):
// no speech, placed at now (no after=), and every movement blocks nothing:
// it may start from now − the lookahead, the engine's next emitted tick,
// where the output shows it a frame ring and a hand-over after it arrives.
// Not where a movement would start before one queued on its channel from
// then to now (the engine may hold that one already; it cannot yield).
// Only now is recorded: a replay gives the same base.
Tick Session::early_base(const script::Script& s, Tick base) {
  if (!s.segments.empty() || s.movements.empty() || base != now()) return base;
  Tick early = std::max<Tick>(0, base - options_.lookahead_ticks);
  for (bool moved = true; moved && early < base;) {  // each pass only moves it later
    moved = false;
    for (const script::SourcedMovement& m : s.movements) {
      MovementSpec spec = m.spec;
      spec.start += early;
      spec.end += early;
      const auto& queue = channels_[index(spec.channel)];
      if (blocks(spec, queue)) return base;
      for (const Queued& q : queue)
        if (q.start >= spec.start && q.start <= base) {  // after it (an idle saccade the engine may hold)
          early = q.start + 1 - m.spec.start;
          moved = true;
        }
    }
  }
  return std::min(early, base);
}

// Each movement of the request against its channel's queue (paper §5.2):
// the idle movements from its start on yield to it; a running idle one
// plays into it and so must end before it; a movement that would nest, or
// need a sixth slot, is the request's error (an auto signal: left out).
std::optional<RequestError> Session::order(const Request& r, const script::Script& s, Tick base, Tick arrived,
                                           Placed& p) const {
  const auto tag = static_cast<std::uint32_t>(r.number);
  for (const script::SourcedMovement& m : s.movements) {
    MovementSpec spec = m.spec;
    spec.start += base;
    spec.end += base;
    const bool scripted = m.at.line == detail::kScripted;
    auto& queue = p.channels[index(spec.channel)];
    yield_idle(queue, spec, p.yields);
    // A running idle movement plays into it, which must end after it
    // (paper §5.2; the idle chain's slow drift ends far ahead): held to
    // that end, so are this request's next movements on the channel, and a
    // rest after them falls as their own offsets would (stretch_rests).
    bool& stretch = p.stretched[index(spec.channel)];
    if (scripted && bridge_drift(queue, spec, tag, p)) {
      ++p.shift[index(spec.channel)];
      stretch = true;  // it ends after the bridge: held to its end, with a rest after it (stretch_rests)
    }
    spec.start += p.shift[index(spec.channel)];
    spec.end += p.shift[index(spec.channel)];
    const Tick natural_end = spec.end;
    if (!queue.empty() && (queue.back().idle || stretch) && spec.start > queue.back().start &&
        spec.end <= queue.back().end) {
      if (!scripted) continue;
      spec.end = queue.back().end + 1;
      stretch = true;
    }
    // An earlier say's auto signals queued from this movement's start on
    // (its sentence-end blink) give way to it, as a script's generated
    // movements keep clear of its scripted ones.
    while (scripted && !queue.empty() && queue.back().generated && queue.back().start >= spec.start) {
      p.gave_way.push_back({queue.back().tag, spec.channel, queue.back().start});
      queue.pop_back();
    }
    if (!queue.empty() && (spec.start <= queue.back().start || spec.end <= queue.back().end)) {
      if (!scripted) continue;  // an auto signal: left out, as in a script
      const Queued& q = queue.back();
      const std::uint16_t hz = options_.engine.tick_hz;
      return error_at(r, 1,
                      std::string("the ") + kChannelNames[index(spec.channel)] + " channel has a movement from " +
                          detail::number_text(detail::seconds(q.start, hz)) + " s to " +
                          detail::number_text(detail::seconds(q.end, hz)) +
                          " s (session time): this one must start and end after it (paper §5.2); time it later, "
                          "use after=, or interrupt first");
    }
    if (held_at(queue, spec.start) > options_.slots_per_channel) {
      if (!scripted) continue;
      return slot_error(r, spec);
    }
    if (stretch && spec.channel == Channel::head) pace_stretched(spec, p);
    const bool blocking = blocks(spec, queue);
    queue.push_back({spec.start, spec.end, m.spec.offset, tag, arrived >= 0, false, natural_end, blocking, !scripted});
    queue.back().near = near_lips(spec);
    p.kept.push_back(spec);
    p.last_end = std::max(p.last_end, natural_end);
  }
  return std::nullopt;
}

// The committed request to the plan source (its movements and lip
// segments, through the outbox) and its events: accepted now; started,
// its words and ended when the output shows their ticks.
void Session::send(const Request& r, const script::Script& s, Tick base, Tick arrived, const Placed& p) {
  const auto tag = static_cast<std::uint32_t>(r.number);
  for (Json& w : words_) {
    const Tick t = w["tick"].get<Tick>() + base;
    w["tick"] = t;
    schedule(t, std::move(w), tag);
  }
  words_.clear();
  Tick first = p.kept.empty() ? base : p.kept.front().start;
  Tick end = p.last_end;
  for (const MovementSpec& m : p.kept) {
    if (Tick& until = near_lips_until_[index(m.channel)]; m.end > until && near_lips(m)) until = m.end;
    LiveItem item;
    item.kind = LiveItem::Kind::movement;
    item.tag = tag;
    item.movement = m;
    outbox_.push_back(item);
  }
  if (!s.segments.empty()) resume_cut_at_ = kNotPlaced;
  for (LipSegment seg : s.segments) {
    seg.start += base * 256 + clause_.shift_q8;
    seg.end += base * 256 + clause_.shift_q8;
    segments_.push_back({seg, tag});
    speech_end_q8_ = seg.end;
    quiet_q8_ = std::max(quiet_q8_, static_cast<std::int64_t>(seg.end) + lip_radius_q8_);
    blocks_q8_ = std::max(blocks_q8_, static_cast<std::int64_t>(seg.end) + lip_radius_q8_);
    end = std::max(end, static_cast<Tick>((seg.end + 255) / 256));
    first = std::min(first, static_cast<Tick>(seg.start / 256));
    LiveItem item;
    item.kind = LiveItem::Kind::segment;
    item.tag = tag;
    item.segment = seg;
    outbox_.push_back(item);
  }
  if (arrived >= 0) end = base + arrived;  // a held movement (look): ended when it has arrived
  busy_until_ = std::max(busy_until_, end);
  if (clause_.later) extend(r, end);  // a say's later clause: its ended moves, nothing else comes
  else announce(r, first, end);
  pump();
}

void Session::announce(const Request& r, Tick first, Tick end) {
  const auto tag = static_cast<std::uint32_t>(r.number);
  const std::uint16_t hz = options_.engine.tick_hz;
  Json accepted = make_event("accepted", r.id);
  accepted["request"] = r.number;
  accepted["tick"] = first;
  accepted["start"] = detail::seconds(first, hz);
  accepted["end"] = detail::seconds(end, hz);
  emit_(accepted, r.number);
  Json started = make_event("started", r.id);
  started["tick"] = first;
  schedule(first, std::move(started), tag);
  Json ended = make_event("ended", r.id);
  ended["tick"] = end;
  schedule(end, std::move(ended), tag);
  open_[tag] = {tag, end, r.id};
  if (!r.id.is_null()) {
    ids_[detail::id_key(r.id)] = {tag, end, r.id};
    // after= names a recent request; a long session keeps the newest
    // kKeptIds ids, so its memory does not grow with its length.
    if (ids_.size() > detail::kKeptIds)
      ids_.erase(std::min_element(ids_.begin(), ids_.end(),
                                  [](const auto& a, const auto& b) { return a.second.tag < b.second.tag; }));
  }
}

}  // namespace mien::live
