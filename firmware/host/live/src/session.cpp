// The session's dispatch, interrupt, state and events (docs/live.md). A
// request's composition (say, markup, look) is in session_compose.cpp, its
// commit against the queue in session_commit.cpp, marks in
// session_marks.cpp, the idle life in idle_life.cpp.
#include "mien/live/session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "mien/compose/auto_signals.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/did_you_mean.hpp"
#include "mien/engine/generators.hpp"
#include "mien/engine/limits.hpp"
#include "mien/script/plan.hpp"
#include "session_detail.hpp"

namespace mien::live {
using detail::id_key;
using detail::seconds;
using firmware::LiveItem;

Session::Session(const SessionOptions& options, std::int32_t lip_radius_q8, firmware::LivePlanSource& source, EventFn emit)
    : options_(options), lip_radius_q8_(lip_radius_q8), source_(&source), emit_(std::move(emit)) {}

void Session::refuse_line(const std::string& message) {
  ++count_;
  Json e = make_event("error", Json());
  e["request"] = count_;
  e["message"] = "request " + std::to_string(count_) + ": line 1:1: error: " + message;
  emit_(e, count_);
}

void Session::handle_line(const std::string& line, const NowFn& clock, const NowFn& shown) {
  ++count_;
  words_.clear();
  clock_ = &clock;
  shown_clock_ = &shown;
  placed_ = kNotPlaced;
  shown_at_.reset();
  auto parsed = parse_request(line, count_);
  std::optional<RequestError> error;
  if (!parsed.ok()) {
    error = parsed.error();
  } else {
    const Request& r = parsed.value();
    for (const std::string& w : r.warnings) {
      Json e = make_event("warning", r.id);
      e["request"] = r.number;
      e["message"] = w;
      emit_(e, r.number);
    }
    error = dispatch(r);
  }
  if (error) {
    Json e = make_event("error", error->id);
    e["request"] = error->number;
    e["message"] = error->text();
    emit_(e, error->number);
  }
  if (record_) record_(now(), shown_at_, line);
  clock_ = nullptr;
  shown_clock_ = nullptr;
}

Tick Session::shown_now() {
  if (!shown_at_) shown_at_ = (*shown_clock_)();
  return *shown_at_;
}

Tick Session::now() {
  if (placed_ == kNotPlaced) placed_ = (*clock_)();
  return placed_;
}

std::optional<RequestError> Session::dispatch(const Request& r) {
  // What a request may follow (speech queued, after='s end) is final once a say's clauses are placed.
  if (clauses_ && r.kind != Kind::interrupt && r.kind != Kind::state && r.kind != Kind::subscribe)
    place_waiting_clauses();
  switch (r.kind) {
    case Kind::say: return say(r);
    case Kind::markup: return markup(r);
    case Kind::look: return look(r);
    case Kind::interrupt: return interrupt(r);
    case Kind::state: state(r); return std::nullopt;
    case Kind::subscribe: return subscribe(r);
    case Kind::marks: return marks(r);
    case Kind::audio_started: return audio_started(r);
  }
  return std::nullopt;
}

std::optional<RequestError> Session::after_tick(const Request& r, Tick& base) const {
  const auto after = r.body.find("after");
  if (after == r.body.end()) return std::nullopt;
  const auto known = ids_.find(id_key(*after));
  if (known == ids_.end())
    return error_at(r, column_of_field(r.line, "after"), "no earlier request has the id " + after->dump());
  base = std::max(base, known->second.end);
  return std::nullopt;
}

std::optional<RequestError> Session::interrupt(const Request& r) {
  std::uint32_t first_tag = 1;  // requests count from 1: the idle life (kIdleTag) plays on
  if (const auto after = r.body.find("after"); after != r.body.end()) {
    const auto known = ids_.find(id_key(*after));
    if (known == ids_.end())
      return error_at(r, column_of_field(r.line, "after"), "no earlier request has the id " + after->dump());
    first_tag = known->second.tag + 1;
  }
  const auto release = r.body.find("release_emotions");
  const Tick placed = now();
  const Tick cut = cancel_from(first_tag, placed, static_cast<std::uint32_t>(r.number),
                               release != r.body.end() && release->get<bool>());
  if (silence_) silence_(first_tag);  // the sound stops now, within one audio buffer
  drop_waiting_marks(first_tag, placed);
  Json e = make_event("accepted", r.id);
  e["request"] = r.number;
  e["tick"] = placed;
  if (cut >= 0) add_cut_ticks(e, cut, options_.engine.tick_hz);
  emit_(e, r.number);
  pump();
  return std::nullopt;
}

// Drops what is queued from `at` on (speech from beyond the lip window the
// engine may already hold), releases what is playing on the channels the
// dropped requests drove, and closes cut speech with a rest.
Tick Session::cancel_from(std::uint32_t first_tag, Tick at, std::uint32_t tag, bool release_emotions) {
  const std::int64_t at8 = static_cast<std::int64_t>(at) * 256;
  const std::int64_t speech_at8 = at8 + lip_radius_q8_ + 256;
  const auto dropped = [&](const LiveItem& i) {
    if (i.tag < first_tag || i.kind == LiveItem::Kind::cancel || i.kind == LiveItem::Kind::cut) return false;
    return i.kind == LiveItem::Kind::movement ? i.movement.start >= at : i.segment.start >= speech_at8;
  };
  std::erase_if(outbox_, dropped);
  LiveItem cancel;
  cancel.kind = LiveItem::Kind::cancel;
  cancel.tag = first_tag;
  cancel.cancel_from = at;
  cancel.cancel_segments_from = static_cast<std::int32_t>(speech_at8);
  outbox_.push_back(cancel);
  Tick released = at;  // the releases' falls are over
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    auto& q = channels_[c];
    const Channel channel = static_cast<Channel>(c);
    // What the engine took already (a tick thread that ran ahead of the
    // head the session read) stays: released after it, not removed.
    const Tick from = std::max(at, source_->taken_start(channel) + 1);
    std::erase_if(q, [&](const Queued& m) { return m.tag >= first_tag && m.start >= from; });
    // Near the lips (Session::speech_lead): what was dropped never plays.
    // What ended before `from` ended by min(·, from); what is left after it
    // is in q.
    Tick& near = near_lips_until_[c];
    near = std::min(near, from);
    for (const Queued& m : q)
      if (m.near && m.end > near) near = m.end;
    if (q.empty() || q.back().end <= from || q.back().start >= from) continue;
    const bool theirs = q.back().tag >= first_tag && !q.back().held && channel != Channel::gaze &&
                        channel != Channel::manipulator && channel != Channel::emotion;
    if (!theirs && !(release_emotions && channel == Channel::emotion)) continue;
    // No slot for the release (a burst of movements on the channel): it plays out instead.
    if (held_at(q, from) > options_.slots_per_channel) continue;
    // Released: from where it is down to 0 over its own offset (the
    // concatenation of an overlapping movement, paper §5.2).
    MovementSpec m;
    m.channel = channel;
    m.start = from;
    // On the head at most 2 s: a return to the idle drift after a
    // request's head movement keeps the drift's offset (tens of seconds).
    m.onset = channel == Channel::head ? std::clamp<Tick>(q.back().offset, 1, 2 * options_.engine.tick_hz)
                                       : std::max<Tick>(1, q.back().offset);
    m.end = std::max(from + m.onset + 1, q.back().end + 1);
    m.offset = 0;
    LiveItem item;
    item.kind = LiveItem::Kind::movement;
    item.tag = tag;
    item.movement = m;
    outbox_.push_back(item);
    q.push_back({m.start, m.end, 0, tag});
    // Near the lips (Session::speech_lead), the channel's movements end at
    // the release's start (its curve is the release's from there), and its
    // fall is at 0 from its start + the released movement's offset on
    // (m.onset: that offset, at least 1), where the engine stops counting
    // it (EngineCore::reach_until: + 1 tick), not at its end.
    if (near > m.start) near = std::max(m.start, std::min(m.end, m.start + m.onset + 1));
    // At 0 from start + onset on: what is left of it (to a long movement's
    // end, for the channel's order) keeps no one waiting.
    released = std::max(released, m.start + m.onset);
  }
  const Tick cut_from = drop_speech(first_tag, at, tag, speech_at8);
  end_interrupted(first_tag, at, cut_from);
  // Busy until what is left has played (the requests kept, the releases,
  // the speech up to its rest), not until what was dropped would have ended.
  Tick busy = std::max(released, static_cast<Tick>((speech_end_q8_ + 255) / 256));
  for (const auto& [t, known] : open_) busy = std::max(busy, known.end);
  busy_until_ = busy;
  return cut_from;
}

// The events of the requests an interrupt at `at` drops (from first_tag
// on): what was dropped never comes; a request cut short says so. Its
// words from the speech cut on (cut_from, at − the lookahead; −1: no cut)
// are not spoken either: the lips fall from there, and the audio stopped
// as the interrupt came.
void Session::end_interrupted(std::uint32_t first_tag, Tick at, Tick cut_from) {
  std::map<std::uint32_t, bool> interrupted;
  for (auto it = scheduled_.begin(); it != scheduled_.end();) {
    const bool silenced = cut_from >= 0 && it->first >= cut_from && it->second.event["event"] == "word";
    if (it->second.tag >= first_tag && (it->first >= at || silenced)) {
      interrupted[it->second.tag] = true;
      it = scheduled_.erase(it);
    } else {
      ++it;
    }
  }
  // A say dropped before its later clauses were synthesised: they never come.
  if (clauses_ && clauses_->request.number >= first_tag) {
    interrupted[static_cast<std::uint32_t>(clauses_->request.number)] = true;
    clauses_.reset();
  }
  // An interrupted request's last event is its interrupted: an ended
  // scheduled before `at` (a say's first clause, its later ones dropped) goes too.
  std::erase_if(scheduled_, [&](const auto& s) { return interrupted.count(s.second.tag) != 0 && s.second.event["event"] == "ended"; });
  for (const auto& [t, _] : interrupted) {
    const auto open = open_.find(t);
    if (open == open_.end()) continue;
    Json e = make_event("interrupted", open->second.id);
    e["request"] = t;
    e["tick"] = at;
    emit_(e, t);
    if (auto known = ids_.find(id_key(open->second.id)); known != ids_.end()) known->second.end = at;
    open_.erase(open);
  }
}

void add_counters(Json& e, const firmware::LiveCounters& c) {
  e["late_movements"] = c.late_movements;
  e["late_segments"] = c.late_segments;
  e["late_cancels"] = c.late_cancels;
  e["late_cuts"] = c.late_cuts;
  e["cancelled_items"] = c.cancelled;
  e["refused_items"] = c.refused;
}

void Session::state(const Request& r) {
  Json e = make_event("state", r.id);
  e["tick"] = shown_;
  e["time"] = seconds(shown_ < 0 ? 0 : shown_, options_.engine.tick_hz);
  e["queued"] = open_.size();
  bool playing = false;
  for (const auto& [tag, known] : open_) playing = playing || known.end > shown_;
  e["playing"] = playing;
  e["speaking"] = speech_end_q8_ > static_cast<std::int64_t>(shown_) * 256;
  add_counters(e, source_->counters());
  e["requests"] = count_;
  if (state_) state_(e);
  emit_(e, r.number);
}

std::optional<RequestError> Session::subscribe(const Request& r) {
  if (!subscribe_) return error_at(r, column_of_field(r.line, "type"), "this runner has no frame stream");
  const std::uint16_t hz = options_.engine.tick_hz;
  double rate = hz;
  if (const auto v = r.body.find("rate"); v != r.body.end()) rate = v->get<double>();
  if (rate < 0 || rate > hz || rate != std::floor(rate))
    return error_at(r, column_of_field(r.line, "rate"),
                    "'rate' is frames a second, a whole number in [0, " + std::to_string(hz) + "] (0 stops the stream)");
  std::string format = "parameters";
  if (const auto v = r.body.find("format"); v != r.body.end()) format = v->get<std::string>();
  if (format != "parameters" && format != "arkit")
    return error_at(r, column_of_field(r.line, "format"),
                    "unknown frame format '" + format + "'" + did_you_mean(format, std::vector<std::string>{"parameters", "arkit"}));
  subscribe_(r.id, static_cast<int>(rate), format == "arkit");
  Json e = make_event("accepted", r.id);
  e["request"] = r.number;
  e["tick"] = shown_;
  e["rate"] = static_cast<int>(rate);
  e["format"] = format;
  emit_(e, r.number);
  return std::nullopt;
}

void Session::pump() {
  while (!outbox_.empty() && source_->queue_free() > 0 && source_->push(outbox_.front())) outbox_.pop_front();
}

void Session::shown(Tick k) {
  if (k <= shown_) return;
  shown_ = k;
  while (!scheduled_.empty() && scheduled_.begin()->first <= k) {
    Scheduled s = std::move(scheduled_.begin()->second);
    scheduled_.erase(scheduled_.begin());
    if (s.event["event"] == "ended") {
      // A say whose later clauses wait ends with them (extend schedules it again).
      if (clauses_ && clauses_->request.number == s.tag) continue;
      open_.erase(s.tag);
    }
    emit_(s.event, s.tag);
  }
  // What the session still needs of each channel: the movements the engine
  // may still hold. The engine frees a movement's slot when the next one's
  // start is emitted, not when it ends (an ended movement still counts
  // while a gap follows it), so those whose successor has started go.
  for (auto& q : channels_) {
    std::size_t retired = 0;
    while (retired + 1 < q.size() && q[retired + 1].start <= k) ++retired;
    q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(retired));
  }
  const std::int64_t k8 = static_cast<std::int64_t>(k) * 256;
  std::size_t over = 0;
  while (over + 1 < segments_.size() && segments_[over].first.end < k8) ++over;
  segments_.erase(segments_.begin(), segments_.begin() + static_cast<std::ptrdiff_t>(over));
}

}  // namespace mien::live
