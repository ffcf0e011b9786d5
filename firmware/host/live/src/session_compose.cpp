// A request's composition (docs/live.md, "say", "markup", "look"): its
// markup parsed and resolved (espeak-ng for speech), placed on its base tick
// (now, after=, the lip window and the speech queued), the auto signals
// around what is queued, and its word events; then committed
// (session_commit.cpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "mien/compose/auto_signals.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/engine/generators.hpp"
#include "mien/live/session.hpp"
#include "mien/script/plan.hpp"
#include "session_detail.hpp"

namespace mien::live {
namespace {

using detail::number_text;
using detail::seconds;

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

}  // namespace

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

// The base of a request with speech: beyond the lip window of every tick
// evaluated (EngineCore::segment_admissible) and after the speech queued,
// or, from rest, at its placement; a say's later clause exactly where the
// speech before it ends.
void Session::place_speech(script::Script& out, Tick placed, Tick& base) {
  // The lead-in silence (espeak-ng's 50 ms before the first sound) keeps no
  // segment while the face runs (placed > 0): the lips need none to ramp
  // in (they anticipate the sound within the lip window, or, from rest,
  // ramp in from the first sound's start). At tick 0 (a script's start) it stays.
  if (placed > 0 && !clause_.later && out.segments.size() > 1 && out.segments.front().viseme == Viseme::sil)
    out.segments.erase(out.segments.begin());
  if (const Tick lead = speech_lead(out, placed, base); lead < base) {
    base = lead;
    return;
  }
  if (!out.segments.empty()) {
    // Beyond the lip window of every tick evaluated, and after the speech
    // already queued. From rest (no speech reaches the placement: the
    // engine's quiet point is at or before it, as the session counts it),
    // the first segment may start at the placement itself: the engine has
    // evaluated no tick from there on (the placement is at or past its
    // head), and leaves out the anticipation before it.
    std::int64_t earliest = placed > 0 && !clause_.with_opener ? static_cast<std::int64_t>(placed - 1) * 256 + lip_radius_q8_ : 0;
    earliest = std::max<std::int64_t>(earliest, speech_end_q8_);
    if (placed > 0 && !clause_.later)
      earliest = std::min(earliest, std::max({static_cast<std::int64_t>(placed) * 256,
                                              static_cast<std::int64_t>(speech_end_q8_), quiet_q8_}));
    const std::int64_t first = out.segments.front().start;
    const std::int64_t need = earliest - first;  // Q8 ticks the base must reach
    if (clause_.later) {
      // A say's later clause: its time 0 exactly where the speech queued
      // (the clause before it) ends, to the 1/256 tick; later only when the
      // lip window of now has passed that.
      const std::int64_t at = std::max<std::int64_t>(need, static_cast<std::int64_t>(placed) * 256);
      base = static_cast<Tick>(at / 256);
      clause_.shift_q8 = static_cast<std::int32_t>(at - static_cast<std::int64_t>(base) * 256);
    } else if (need > static_cast<std::int64_t>(base) * 256) {
      base = static_cast<Tick>((need + 255) / 256);
    }
  }
}

bool Session::near_lips(const MovementSpec& m) const {
  std::uint64_t conflicts[kParamCount];
  if (!expand_conflicts(options_.engine.conflicts, conflicts)) return true;
  std::uint64_t reach = 0, near = 0;  // what the lips block or lower; what lowers that
  for (std::size_t g = 0; g < kLipParamCount; ++g)
    for (std::size_t p = 0; p < kParamCount; ++p)
      if (((kLipParamMask[g] >> p) & 1u) != 0) reach |= conflicts[p];
  near = reach;
  for (std::size_t p = 0; p < kParamCount; ++p)
    if (((reach >> p) & 1u) != 0) near |= conflicts[p];
  for (std::size_t p = 0; p < kParamCount; ++p)
    if (m.target[p] != 0 && ((near >> p) & 1u) != 0) return true;
  return false;
}

// Speech from rest whose first sound may start behind the engine's head,
// at the tick after the one it emits next (EngineCore::segment_admissible):
// from the placement less the lookahead on, its base that much earlier, so
// its first sound comes the output's hand-over after it arrives instead of
// the lookahead later. Only where the engine takes it there and the frames
// are those of speech placed in time, whatever its head was when it took
// it (a replay's differs): the lips' reach untouched by any movement a
// request queued for two lookaheads and a ceiling's recovery (Dmin+ and the
// 0.25 s flicker window) before it, and the speech before it quiet a
// lookahead and a recovery before it; speech the highest channel; a say
// without after= (its emotion, added after compose, from the placement on:
// say_clause), a markup request with speech and no movement. Its auto
// signals keep clear of the ticks before the placement (compose). Only the
// placement is recorded: a replay gives the same base.
Tick Session::speech_lead(const script::Script& out, Tick placed, Tick base) const {
  const Tick lookahead = options_.lookahead_ticks;
  if (clause_.later || placed <= lookahead + 1 || base != placed || out.segments.empty() || !out.movements.empty() ||
      options_.engine.priority[0] != Channel::speech)
    return base;
  const Tick first_tick = placed - lookahead + 1;  // after the tick the engine emits next (the fence holds its head at placed)
  const Tick near_until = *std::max_element(near_lips_until_.begin(), near_lips_until_.end());  // any channel's
  if (resume_cut_at_ != kNotPlaced && out.segments.front().start >= 0) {
    // Right after an interrupt's cut, no speech queued since (the engine's
    // after_cut_fit): the engine takes it at the head a lookahead less one
    // past its first segment's tick, live and in a replay alike. That tick
    // at or before the head at which the engine drops the cut segments (the
    // interrupt's placement + 1), and the head taking it past the drop
    // (at + 2 or later: its time 0 moved on as far as that needs).
    const Tick into = static_cast<Tick>((out.segments.front().start + 255) / 256);  // its first segment's tick from its time 0
    const Tick lead = std::max(first_tick, resume_cut_at_ + 3 - lookahead - into);
    if (lead + into <= resume_cut_at_ + 1) return std::min(lead, base);
    // Later, its first segment past that head: at first_tick, as on a quiet
    // face. Graded, always (with something on the lips' reach still moving,
    // the engine's blocks of it start at its head); by the paper's rule
    // where no movement a request queued near the lips may be off 0 from
    // the tick before the one the engine emits as it takes it (that
    // segment's tick less 2; the engine counts the lips' reach alone:
    // EngineCore's reach_quiet).
    if (first_tick + into > resume_cut_at_ + 1 &&
        (options_.engine.resolution == Resolution::graded || near_until <= first_tick + into - 2))
      return std::min(first_tick, base);
  }
  Tick onset = 0;  // the longest Dmin+, ticks
  for (const Tick d : options_.engine.dmin_onset) onset = std::max(onset, d);
  const Tick recovery = (onset * options_.engine.graded_release + 3) / 4 + options_.engine.tick_hz / 4 + 2;
  // The speech before it: its lips block nothing from blocks_q8_ on (a lip
  // radius after its end; after a cut, the tick after the interrupt's
  // placement, not its keep_from a lip radius later), and the graded
  // ceilings they lowered are back a recovery later, a lookahead before the
  // first tick (the engine's unrest_at); its first segment at or after the
  // engine's quiet point (a cut's keep_from). Another channel's movement:
  // off the lips' reach two lookaheads before it (the engine's own rule),
  // and what lowers a ceiling in reach, like the speech, a lookahead and a
  // recovery (EngineCore::behind_admissible; engine.LateSpeech.AfterSpeechAndAfterACut
  // and .AfterAMovementNearTheLips hold these windows).
  const Tick speech_quiet = first_tick - lookahead - recovery;
  const Tick movements_quiet = std::min(first_tick - 2 * lookahead, first_tick - lookahead - recovery);
  const std::int64_t first_q8 = static_cast<std::int64_t>(first_tick) * 256 + out.segments.front().start;
  if (blocks_q8_ > static_cast<std::int64_t>(speech_quiet) * 256 || first_q8 < quiet_q8_ ||
      near_until > movements_quiet)
    return base;
  // Its time 0 (the audio's first sample, espeak-ng's lead-in before the
  // first sound) there too: the audio plays a clip from its start tick, and
  // one whose start the output has passed starts into it (its first sound
  // may then be cut).
  return std::min(first_tick, base);
}

std::optional<RequestError> Session::compose(const Request& r, const std::string& text, int column,
                                             script::Script& out, Tick& base) {
  script::ParseResult parsed = script::parse_script("request", text, options_.engine.tick_hz);
  const auto at_value = [&](const Diagnostic& d) {
    // The markup's line 1 column c is the JSON string's character c (exact unless escapes come before it).
    return error_at(r, d.at.line <= 1 ? column + std::max(1, d.at.column) : column, d.message);
  };
  if (!parsed.errors.empty()) return at_value(parsed.errors.front());
  compose::SpeechResult speech;
  compose::SpeechOptions speech_options;
  speech_options.audio = static_cast<bool>(audio_);  // mien's own audio output plays the samples
  if (clause_.later) speech_options.lead_in_s = 0;  // the clause before it ends in its pause
  if (auto errors = compose::resolve_speech(parsed.script, speech_options, speech); !errors.empty())
    return at_value(errors.front());
  audio_samples_ = std::move(speech.track.samples);
  out = std::move(parsed.script);
  out.config = options_.engine;
  // The request's own movements are its; what add_auto_signals adds may be left out (commit).
  for (script::SourcedMovement& m : out.movements) m.at.line = detail::kScripted;
  // Placed now that espeak-ng is done: what it took delays the request, never makes it late.
  const Tick placed = now();
  base = placed;
  if (!clause_.later)
    if (auto e = after_tick(r, base)) return e;
  place_speech(out, placed, base);
  clause_.start_q8 = static_cast<std::int64_t>(base) * 256 + clause_.shift_q8;
  if (clause_.several) fit_clause_audio(out, speech.track.sample_rate);
  // Signals after the base is known, around what the session has queued
  // (in this request's ticks), as a script's avoid its scripted movements.
  if (options_.auto_signals) {
    compose::TakenSpans queued;
    for (std::size_t c = 0; c < kChannelCount; ++c) {
      for (const Queued& q : channels_[c])
        if (!q.idle) queued[c].push_back({q.start - base, q.end - base});  // the idle life yields to signals
      // Speech behind the head (speech_lead): no signal before the placement.
      if (base < placed) queued[c].push_back({std::numeric_limits<Tick>::min() / 2, placed + 1 - base});
    }
    compose::add_auto_signals(out, speech, queued);
  }
  // Words for the events.
  const std::uint16_t hz = options_.engine.tick_hz;
  // A later clause's words count on from the say's, their times from its start.
  const double from_say = clause_.later ? static_cast<double>(clause_.start_q8 - clause_.say_start_q8) / (256.0 * hz) : 0;
  clause_.words = 0;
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
      e["index"] = clause_.first_word + i;
      e["text"] = code_points(u.spec->source, w.text_begin, w.text_length);
      e["time"] = std::round((start - u.spec->time + from_say) * 1000.0) / 1000.0;
      // From the request's base (commit adds it); a later clause's time 0 is shift_q8 past it.
      e["tick"] = static_cast<Tick>(std::llround(start * hz + clause_.shift_q8 / 256.0));
      words_.push_back(std::move(e));
      ++clause_.words;
    }
  }
  return std::nullopt;
}

// A clause of a say of several: its audio up to the end of its speech (the
// track runs on to where the lips are at rest, which the next clause's
// audio overlaps), and for a later clause its sub-tick start as zeros in
// front, so each clip's sample 0 is heard at a whole tick.
void Session::fit_clause_audio(const script::Script& s, int sample_rate) {
  if (audio_samples_.empty() || s.segments.empty()) return;
  const double per_q8 = sample_rate / (256.0 * options_.engine.tick_hz);  // samples a Q8 tick
  const auto end = static_cast<std::size_t>(std::llround(s.segments.back().end * per_q8));
  if (end < audio_samples_.size()) audio_samples_.resize(end);
  const auto lead = static_cast<std::size_t>(std::llround(clause_.shift_q8 * per_q8));
  audio_samples_.insert(audio_samples_.begin(), lead, std::int16_t{0});
}

// A look follows the movement before it on its channels (paper §5.2): a
// component that rises gets there in log2(1 + its step) of the movement's
// onset, and one that falls in that share of the offset of the movement it
// follows (a look held for an hour, offset 0.3 s: a 26° saccade took
// 212 ms against the main sequence's 78; the head 0 → 0.45 in 0.21 s,
// 0.025 a tick). So the onset is planned from the largest rise
// (detail::concatenated_duration, as the generators' chains), and where a
// component falls a bridge takes over for one tick: a movement at the
// targets it follows (the eyes or head are there or on the way) whose
// offset is planned from the largest fall, which the look follows a tick
// later. Both end after what they follow: one movement after another.
bool Session::pace_follow(script::Script& s, const LookPart& part, Tick base) {
  const auto at = std::find_if(s.movements.begin(), s.movements.end(),
                               [&](const script::SourcedMovement& m) { return m.spec.channel == part.channel; });
  const auto& queue = channels_[index(part.channel)];
  if (at == s.movements.end() || queue.empty() || queue.back().end <= now()) return false;  // from rest: over its onset
  MovementSpec& look = at->spec;
  std::int32_t rise = 0, fall = 0;  // Q14: the largest step up and down
  for (std::size_t i = 0; i < 2; ++i) {
    const std::int32_t step = look.target[index(part.params[i])] - part.from[i];
    rise = std::max(rise, step);
    fall = std::max(fall, -step);
  }
  if (rise > 0) look.onset = mien::detail::concatenated_duration(part.transition, rise, look.end - look.start - look.offset);
  if (fall == 0) return false;
  MovementSpec bridge = look;
  bridge.end = std::max(look.end, queue.back().end - base + 2);  // + 2: after it whatever tick commit places at
  bridge.onset = 10 * options_.engine.tick_hz;  // s: it barely moves a rising component in its one tick
  bridge.offset = mien::detail::concatenated_duration(part.transition, fall, bridge.end - bridge.onset);
  for (std::size_t i = 0; i < 2; ++i) bridge.target[index(part.params[i])] = part.from[i];
  look.start += 1;
  look.end = bridge.end + 1;
  s.last_tick = std::max(s.last_tick, look.end);
  s.movements.insert(at, script::SourcedMovement{bridge, at->at, false});
  return true;
}

// The eyes from the last look's target; the head too where the head's last
// movement is the last look's (elsewhere, e.g. the idle drift, where it is
// is not known here: it rises over its onset as before).
Tick Session::pace_look(script::Script& s, Tick saccade) {
  const auto q14_of = [](double v) { return static_cast<q14_storage>(std::lround(v * kOne)); };
  const Tick base = early_base(s, now());
  bool bridged = pace_follow(s, {Channel::gaze, {Param::eye_yaw, Param::eye_pitch}, {q14_of(look_yaw_), q14_of(look_pitch_)}, saccade}, base);
  const auto& head = channels_[index(Channel::head)];
  if (!head.empty() && head.back().end == look_head_end_)
    bridged |= pace_follow(s, {Channel::head, {Param::head_yaw, Param::head_pitch}, {q14_of(look_head_[0]), q14_of(look_head_[1])},
                               static_cast<Tick>(std::lround(kLookHeadOnset * options_.engine.tick_hz))}, base);
  return bridged ? 1 : 0;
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
  const std::uint16_t hz = options_.engine.tick_hz;
  const double saccade = std::max(0.021 + 0.0022 * degrees, 1.0 / hz);
  // Held for an hour: the next look starts later and so ends later (one channel, one movement after another).
  constexpr double kHold = 3600;
  std::string tags = "<GAZE time=\"0\" duration=\"" + number_text(kHold) + "\" yaw=\"" + number_text(yaw) +
                     "\" pitch=\"" + number_text(pitch) + "\" onset=\"" + number_text(saccade) + "\" offset=\"0.3\"/>";
  if (share > 0)
    tags += "<HEAD time=\"0\" duration=\"" + number_text(kHold) + "\" yaw=\"" + number_text(yaw * share) +
            "\" pitch=\"" + number_text(pitch * share) + "\" onset=\"" + number_text(kLookHeadOnset) + "\" offset=\"0.4\"/>";
  script::ParseResult parsed = script::parse_script("look", tags, hz);
  if (!parsed.errors.empty()) return error_at(r, 1, parsed.errors.front().message);
  parsed.script.config = options_.engine;
  const auto saccade_ticks = std::max<Tick>(1, static_cast<Tick>(std::lround(saccade * hz)));
  const Tick bridge = pace_look(parsed.script, saccade_ticks);
  const double arrival = share > 0 ? kLookHeadOnset : saccade;  // s: the head's onset, or the eyes'
  if (auto e = commit(r, parsed.script, now(), static_cast<Tick>(std::lround(arrival * hz)) + bridge)) return e;
  look_yaw_ = yaw;
  look_pitch_ = pitch;
  if (share > 0) {
    look_head_ = {yaw * share, pitch * share};
    look_head_end_ = channels_[index(Channel::head)].back().end;
  }
  return std::nullopt;
}

}  // namespace mien::live
