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

namespace mien::live {
namespace {

using firmware::LiveItem;

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", v);
  return buffer;
}

double seconds(Tick t, std::uint16_t hz) { return static_cast<double>(t) / hz; }

// The code points [begin, begin + length) of UTF-8 text.
std::string code_points(const std::string& text, std::size_t begin, std::size_t length) {
  std::size_t i = 0, cp = 0, from = text.size(), to = text.size();
  for (; i <= text.size(); ++i) {
    if (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0u) == 0x80u) continue;
    if (cp == begin) from = i;
    if (cp == begin + length) {
      to = i;
      break;
    }
    ++cp;
  }
  return from < to ? text.substr(from, to - from) : std::string();
}

std::string id_key(const Json& id) { return id.dump(); }

constexpr std::size_t kKeptIds = 1024;  // ids after= can name

constexpr int kScripted = -1;  // SourcedMovement::at.line of a request's own movements (compose)

constexpr const char* kChannelNames[kChannelCount] = {"manipulator", "speech", "conversational", "emotion", "gaze", "head"};

}  // namespace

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

std::optional<RequestError> Session::say(const Request& r) {
  const auto text = r.body.find("text");
  if (text == r.body.end()) return error_at(r, 1, "a say request needs \"text\"");
  std::string tag = "<PHONEME time=\"0\" text=\"" + xml_escaped(text->get<std::string>()) + "\"";
  if (const auto v = r.body.find("voice"); v != r.body.end()) tag += " voice=\"" + xml_escaped(v->get<std::string>()) + "\"";
  if (const auto v = r.body.find("rate"); v != r.body.end()) {
    if (!v->is_number_integer() || *v < 80 || *v > 450)
      return error_at(r, column_of_field(r.line, "rate"), "'rate' is words per minute, a whole number 80..450");
    tag += " rate=\"" + std::to_string(v->get<int>()) + "\"";
  }
  tag += "/>";
  script::Script s;
  Tick base = 0;
  if (auto e = compose(r, tag, column_of_field(r.line, "text"), s, base)) return e;
  if (const auto emotion = r.body.find("emotion"); emotion != r.body.end()) {
    // Over the utterance and a little after it (0.5 s), as a script would write it.
    std::string display = "<EMOTIONDISPLAY time=\"0\" duration=\"" +
                          number_text(seconds(s.last_tick, s.config.tick_hz) + 0.5) + "\"";
    for (const auto& [name, value] : emotion->items()) {
      if (!value.is_number())
        return error_at(r, column_of_field(r.line, "emotion"), "emotion intensities are numbers in [0, 1]");
      display += " " + xml_escaped(name) + "=\"" + number_text(value.get<double>()) + "\"";
    }
    display += "/>";
    script::ParseResult parsed = script::parse_script("emotion", display);
    if (!parsed.errors.empty())
      return error_at(r, column_of_field(r.line, "emotion"), parsed.errors.front().message);
    script::merge_movements(s, parsed.script.movements);
    s.last_tick = std::max(s.last_tick, parsed.script.last_tick);
  }
  return commit(r, s, base);
}

std::optional<RequestError> Session::markup(const Request& r) {
  const auto text = r.body.find("markup");
  if (text == r.body.end()) return error_at(r, 1, "a markup request needs \"markup\": tags of docs/markup.md");
  const std::string tags = text->get<std::string>();
  const int column = column_of_field(r.line, "markup");
  if (const std::size_t at = tags.find("<CONFIG"); at != std::string::npos)
    return error_at(r, column + 1 + static_cast<int>(at),
                    "CONFIG belongs to the session (mien serve's options), not to a request");
  script::Script s;
  Tick base = 0;
  if (auto e = compose(r, tags, column, s, base)) return e;
  return commit(r, s, base);
}

std::optional<RequestError> Session::compose(const Request& r, const std::string& text, int column,
                                             script::Script& out, Tick& base) {
  script::ParseResult parsed = script::parse_script("request", text);
  const auto at_value = [&](const Diagnostic& d) {
    // The markup's line 1 column c is the JSON string's character c (exact unless escapes come before it).
    return error_at(r, d.at.line <= 1 ? column + std::max(1, d.at.column) : column, d.message);
  };
  if (!parsed.errors.empty()) return at_value(parsed.errors.front());
  compose::SpeechResult speech;
  compose::SpeechOptions speech_options;
  speech_options.audio = static_cast<bool>(audio_);  // mien's own audio output plays the samples
  if (auto errors = compose::resolve_speech(parsed.script, speech_options, speech); !errors.empty())
    return at_value(errors.front());
  audio_samples_ = std::move(speech.track.samples);
  out = std::move(parsed.script);
  out.config = options_.engine;
  // The request's own movements are its; what add_auto_signals adds may be left out (commit).
  for (script::SourcedMovement& m : out.movements) m.at.line = kScripted;
  // Placed now that espeak-ng is done: what it took delays the request, never makes it late.
  const Tick placed = now();
  base = placed;
  if (auto e = after_tick(r, base)) return e;
  if (!out.segments.empty()) {
    // Beyond the lip window of every tick evaluated (EngineCore::add_segment),
    // and after the speech already queued.
    std::int64_t earliest = placed > 0 ? static_cast<std::int64_t>(placed - 1) * 256 + lip_radius_q8_ : 0;
    earliest = std::max<std::int64_t>(earliest, speech_end_q8_);
    const std::int64_t first = out.segments.front().start;
    const std::int64_t need = earliest - first;  // Q8 ticks the base must reach
    if (need > static_cast<std::int64_t>(base) * 256) base = static_cast<Tick>((need + 255) / 256);
  }
  // Signals after the base is known, around what the session has queued
  // (in this request's ticks), as a script's avoid its scripted movements.
  if (options_.auto_signals) {
    compose::TakenSpans queued;
    for (std::size_t c = 0; c < kChannelCount; ++c)
      for (const Queued& q : channels_[c])
        if (!q.idle) queued[c].push_back({q.start - base, q.end - base});  // the idle life yields to signals
    compose::add_auto_signals(out, speech, queued);
  }
  // Words for the events.
  const std::uint16_t hz = options_.engine.tick_hz;
  for (const compose::ResolvedUtterance& u : speech.utterances) {
    for (std::size_t i = 0; i < u.words.size(); ++i) {
      const speech::Word& w = u.words[i];
      // As spoken: at the first phoneme from espeak-ng's word mark on (the
      // mark comes ≈ 12 ms before the word's first sound).
      double start = w.start_s;
      for (const speech::Segment& seg : u.segments)
        if (seg.start_s >= w.start_s - 1e-9) {
          start = seg.start_s;
          break;
        }
      Json e = make_event("word", r.id);
      e["index"] = i;
      e["text"] = code_points(u.spec->source, w.text_begin, w.text_length);
      e["time"] = std::round((start - u.spec->time) * 1000.0) / 1000.0;
      e["tick"] = static_cast<Tick>(std::llround(start * hz));  // from the request's base; commit adds it
      words_.push_back(std::move(e));
    }
  }
  return std::nullopt;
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
                      number_text(seconds(m.start, options_.engine.tick_hz)) +
                      " s (session time; the engine's slots a channel, each held from the lookahead before its "
                      "start until the next starts): time it later or use after=");
}

std::optional<RequestError> Session::commit(const Request& r, script::Script& s, Tick base, Tick arrived) {
  const auto tag = static_cast<std::uint32_t>(r.number);
  std::vector<std::int16_t> audio = std::move(audio_samples_);
  audio_samples_.clear();
  if (auto e = check_queue(r, s, base)) return e;
  // Each channel's order against what is queued (paper §5.2).
  auto channels = channels_;
  std::vector<MovementSpec> kept;
  std::array<Tick, kChannelCount> yields;
  yields.fill(kMaxMovementEndTick);
  std::array<bool, kChannelCount> stretched{};
  Tick last_end = base;  // the request's, as it was asked for
  for (const script::SourcedMovement& m : s.movements) {
    MovementSpec spec = m.spec;
    spec.start += base;
    spec.end += base;
    auto& queue = channels[index(spec.channel)];
    yield_idle(queue, spec, yields);
    // A running idle movement plays into it, which must end after it
    // (paper §5.2; the idle chain's slow drift ends far ahead): held to
    // that end, so are this request's next movements on the channel, and a
    // rest after them falls as their own offsets would (stretch_rests).
    bool& stretch = stretched[index(spec.channel)];
    const Tick natural_end = spec.end;
    if (!queue.empty() && (queue.back().idle || stretch) && spec.start > queue.back().start &&
        spec.end <= queue.back().end) {
      if (m.at.line != kScripted) continue;
      spec.end = queue.back().end + 1;
      stretch = true;
    }
    if (!queue.empty() && (spec.start <= queue.back().start || spec.end <= queue.back().end)) {
      if (m.at.line != kScripted) continue;  // an auto signal: left out, as in a script
      const Queued& q = queue.back();
      words_.clear();
      return error_at(r, 1,
                      std::string("the ") + kChannelNames[index(spec.channel)] + " channel has a movement from " +
                          number_text(seconds(q.start, options_.engine.tick_hz)) + " s to " +
                          number_text(seconds(q.end, options_.engine.tick_hz)) +
                          " s (session time): this one must start and end after it (paper §5.2); time it later, "
                          "use after=, or interrupt first");
    }
    if (held_at(queue, spec.start) > options_.slots_per_channel) {
      if (m.at.line != kScripted) continue;
      words_.clear();
      return slot_error(r, spec);
    }
    queue.push_back({spec.start, spec.end, m.spec.offset, tag, arrived >= 0, false, natural_end});
    kept.push_back(spec);
    last_end = std::max(last_end, natural_end);
  }
  stretch_rests(channels, stretched, tag, kept);
  channels_ = std::move(channels);
  cancel_idle(yields);
  for (Json& w : words_) {
    const Tick t = w["tick"].get<Tick>() + base;
    w["tick"] = t;
    schedule(t, std::move(w), tag);
  }
  words_.clear();
  Tick first = kept.empty() ? base : kept.front().start;
  Tick end = last_end;
  for (const MovementSpec& m : kept) {
    LiveItem item;
    item.kind = LiveItem::Kind::movement;
    item.tag = tag;
    item.movement = m;
    outbox_.push_back(item);
  }
  for (LipSegment seg : s.segments) {
    seg.start += base * 256;
    seg.end += base * 256;
    segments_.push_back({seg, tag});
    speech_end_q8_ = seg.end;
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
  const std::uint16_t hz = options_.engine.tick_hz;
  Json accepted = make_event("accepted", r.id);
  accepted["request"] = r.number;
  accepted["tick"] = first;
  accepted["start"] = seconds(first, hz);
  accepted["end"] = seconds(end, hz);
  emit_(accepted, r.number);
  Json started = make_event("started", r.id);
  started["tick"] = first;
  schedule(first, std::move(started), tag);
  Json ended = make_event("ended", r.id);
  ended["tick"] = end;
  schedule(end, std::move(ended), tag);
  open_[tag] = {tag, end, r.id};
  if (!r.id.is_null()) {
    ids_[id_key(r.id)] = {tag, end, r.id};
    // after= names a recent request; a long session keeps the newest
    // kKeptIds ids, so its memory does not grow with its length.
    if (ids_.size() > kKeptIds)
      ids_.erase(std::min_element(ids_.begin(), ids_.end(),
                                  [](const auto& a, const auto& b) { return a.second.tag < b.second.tag; }));
  }
  if (audio_ && !audio.empty()) audio_(tag, base, std::move(audio));
  pump();
  return std::nullopt;
}

std::optional<RequestError> Session::look(const Request& r) {
  const auto get = [&](const char* name, double fallback) {
    const auto v = r.body.find(name);
    return v == r.body.end() ? fallback : v->get<double>();
  };
  const bool has_yaw = r.body.contains("yaw"), has_pitch = r.body.contains("pitch");
  if (!has_yaw && !has_pitch) return error_at(r, 1, "a look needs \"yaw\" or \"pitch\" (or both), each in [-1, 1]");
  const double yaw = get("yaw", look_yaw_), pitch = get("pitch", look_pitch_), share = get("head", 0.3);
  for (const char* name : {"yaw", "pitch"})
    if (std::fabs(get(name, 0)) > 1) return error_at(r, column_of_field(r.line, name), std::string("'") + name + "' is in [-1, 1]");
  if (share < 0 || share > 1) return error_at(r, column_of_field(r.line, "head"), "'head' (the head's share) is in [0, 1]");
  // A saccade's duration from the main sequence, as the gaze generator's: 21 ms + 2.2 ms a degree.
  const double degrees = std::hypot((yaw - look_yaw_) * kEyeYawDegreesPerUnit,
                                    (pitch - look_pitch_) * kEyePitchDegreesPerUnit);
  const double saccade = std::max(0.021 + 0.0022 * degrees, 1.0 / options_.engine.tick_hz);
  // Held for an hour: the next look starts later and so ends later (one channel, one movement after another).
  constexpr double kHold = 3600;
  std::string tags = "<GAZE time=\"0\" duration=\"" + number_text(kHold) + "\" yaw=\"" + number_text(yaw) +
                     "\" pitch=\"" + number_text(pitch) + "\" onset=\"" + number_text(saccade) + "\" offset=\"0.3\"/>";
  if (share > 0)
    tags += "<HEAD time=\"0\" duration=\"" + number_text(kHold) + "\" yaw=\"" + number_text(yaw * share) +
            "\" pitch=\"" + number_text(pitch * share) + "\" onset=\"0.4\" offset=\"0.4\"/>";
  script::ParseResult parsed = script::parse_script("look", tags);
  if (!parsed.errors.empty()) return error_at(r, 1, parsed.errors.front().message);
  parsed.script.config = options_.engine;
  const double arrival = share > 0 ? 0.4 : saccade;  // s: the head's onset, or the eyes'
  if (auto e = commit(r, parsed.script, now(), static_cast<Tick>(std::lround(arrival * options_.engine.tick_hz))))
    return e;
  look_yaw_ = yaw;
  look_pitch_ = pitch;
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
    m.onset = std::max<Tick>(1, q.back().offset);
    m.end = std::max(from + m.onset + 1, q.back().end + 1);
    m.offset = 0;
    LiveItem item;
    item.kind = LiveItem::Kind::movement;
    item.tag = tag;
    item.movement = m;
    outbox_.push_back(item);
    q.push_back({m.start, m.end, 0, tag});
    // At 0 from start + onset on: what is left of it (to a long movement's
    // end, for the channel's order) keeps no one waiting.
    released = std::max(released, m.start + m.onset);
  }
  const Tick cut_from = cut_speech(first_tag, at, tag);  // before the segments it looks at are dropped
  const bool cut = std::any_of(segments_.begin(), segments_.end(),
                               [&](const auto& s) { return s.second >= first_tag && s.first.start >= speech_at8; });
  std::erase_if(segments_, [&](const auto& s) { return s.second >= first_tag && s.first.start >= speech_at8; });
  if (!segments_.empty()) speech_end_q8_ = segments_.back().first.end;
  else if (speech_end_q8_ > speech_at8) speech_end_q8_ = static_cast<std::int32_t>(speech_at8);
  if (cut_from >= 0) {
    // The engine drops every segment starting before speech_at8: speech
    // that follows starts after them (and after the end of the last one
    // it may hold, for the order of its lip store until the drop).
    speech_end_q8_ = std::max(static_cast<std::int32_t>(speech_at8), segments_.empty() ? 0 : segments_.back().first.end);
    segments_.clear();
  } else if (cut && !segments_.empty()) {
    // Speech cut mid-run: a rest after it, so the lips close through the
    // dominance model instead of dropping at the run's end.
    LiveItem rest;
    rest.kind = LiveItem::Kind::segment;
    rest.tag = tag;
    rest.segment.start = speech_end_q8_;
    rest.segment.end = speech_end_q8_ + 256 * std::max(1, options_.engine.tick_hz * 3 / 10);
    rest.segment.viseme = Viseme::sil;
    outbox_.push_back(rest);
    segments_.push_back({rest.segment, tag});
    speech_end_q8_ = rest.segment.end;
    busy_until_ = std::max(busy_until_, (speech_end_q8_ + 255) / 256);
  }
  // Events: what was dropped never comes; a request cut short says so.
  std::map<std::uint32_t, bool> interrupted;
  for (auto it = scheduled_.begin(); it != scheduled_.end();) {
    if (it->second.tag >= first_tag && it->first >= at) {
      interrupted[it->second.tag] = true;
      it = scheduled_.erase(it);
    } else {
      ++it;
    }
  }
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
  // Busy until what is left has played (the requests kept, the releases,
  // the speech up to its rest), not until what was dropped would have ended.
  Tick busy = std::max(released, static_cast<Tick>((speech_end_q8_ + 255) / 256));
  for (const auto& [t, known] : open_) busy = std::max(busy, known.end);
  busy_until_ = busy;
  return cut_from;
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
  const firmware::LiveCounters c = source_->counters();
  e["late_movements"] = c.late_movements;
  e["late_segments"] = c.late_segments;
  e["late_cancels"] = c.late_cancels;
  e["late_cuts"] = c.late_cuts;
  e["cancelled_items"] = c.cancelled;
  e["refused_items"] = c.refused;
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
    if (s.event["event"] == "ended") open_.erase(s.tag);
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
