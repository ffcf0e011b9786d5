// The live session (docs/live.md): turns requests into plan items for the
// tick side's LivePlanSource, and into events. Transport-agnostic: a runner
// (serve.hpp) hands it lines with the tick they may start at, and tells it
// which tick the output has shown, so events ("started", "word", "ended")
// come out when the face shows them.
//
// Placement. A request's plan starts no earlier than `now`, the tick the
// runner passes in: the engine's head plus a margin for the hand-over
// (the Dmin− lookahead already lies between the head and what the output
// shows). Speech starts no earlier than the engine's lip rule allows: a
// segment must lie beyond the lip window of every evaluated tick. A say
// while another is speaking queues after it; `after` waits for a request's end.
//
// Order. The engine takes each channel's movements one after another
// (paper §5.2); the session checks each request against what it has queued,
// so the engine never refuses an item: a movement that would nest in one
// already queued is the request's error (markup) or left out (auto signals).
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mien/engine/engine.hpp"
#include "mien/engine/generators.hpp"
#include "mien/firmware/live_plan_source.hpp"
#include "mien/live/marks.hpp"
#include "mien/live/placement.hpp"
#include "mien/live/protocol.hpp"
#include "mien/script/script.hpp"

namespace mien::live {

struct SessionOptions {
  EngineConfig engine = EngineConfig::at_rate(100);
  bool auto_signals = true;  // as a script's CONFIG auto_signals="on"
  // The engine's: a channel holds at most `slots` movements, a movement
  // from when it is fed (about the Dmin− lookahead before its start) until
  // the next one starts; the session refuses what would need more.
  std::size_t slots_per_channel = kDefaultSlotsPerChannel;
  Tick lookahead_ticks = 30;
  // Ticks the output shows behind `now`: the lookahead and the hand-over
  // (placement.hpp; each frame computed just in time, no ring ahead). A
  // client's clock maps to the tick shown (marks).
  Tick output_delay_ticks() const { return lookahead_ticks + kHandOverTicks; }
  // The engine's conflicting parameters (EngineCore::conflicting_params):
  // a request whose movements activate none of them (nor what they follow),
  // or only move the lowest channel, and has no speech, needs no Dmin−
  // lookahead and is placed up to lookahead_ticks earlier (a look).
  std::uint64_t conflicting_params = ~std::uint64_t{0};
  // Idle life (plan_idle): random blinks, gaze and head drift of the
  // engine's generators whenever serving, around what requests queue.
  bool idle_life = true;
};

// An interrupt's lips fall over 100 ms (at least 7 ticks: a fall from 1
// steps 2·(1 − 2^(−1/Dr)) <= 0.2 its first tick, less after).
Tick interrupt_fall_ticks(std::uint16_t hz);
// An interrupt's accepted event: "cut_tick", where its lips start to fall,
// and "rest_tick", the first tick they are at rest by (cut + fall).
void add_cut_ticks(Json& e, Tick cut, std::uint16_t hz);

// An event, and the number of the request it is about (the runner sends it
// to the client that sent that request).
using EventFn = std::function<void(const Json&, std::size_t request)>;
// The runner's part of a state event (pace statistics, counters).
using StateFn = std::function<void(Json&)>;
// Every line the session takes, with its `now` tick (--record).
// A handled line with the ticks it was placed at and, if it asked, the tick
// the output showed (audio_started): a replay gives both back.
// The plan source's counters (late, cancelled, refused items) into a state
// event or the session's summary.
void add_counters(Json& e, const firmware::LiveCounters& c);

// A say's clauses (session_clauses.cpp): the text up to each clause
// punctuation (, . ; : ! ?) that a space or the end follows; a piece with
// no letter or digit stays with the clause before it; text with espeak-ng
// phoneme input ([[...]]) is one clause.
struct SayClause {
  std::string text;
  int column = 0;  // code points before it in the say's text
};
std::vector<SayClause> split_clauses(const std::string& text);

using RecordFn = std::function<void(Tick placed, std::optional<Tick> shown, const std::string& line)>;
// A checked subscribe: the runner's frame stream for the requesting client
// (rate: frames a second, 0 stops it; arkit: the 52 weights, else parameters).
using SubscribeFn = std::function<void(const Json& id, int rate, bool arkit)>;
// mien's own audio (speech_audio.hpp): a request's espeak-ng samples, sample 0
// heard at tick `start`; an interrupt's silence for request `first` and later.
using AudioFn = std::function<void(std::uint32_t request, Tick start, std::vector<std::int16_t> samples)>;
using SilenceFn = std::function<void(std::uint32_t first)>;

class Session {
 public:
  // lip_radius_q8: the engine's lip window (EngineCore::lip_horizon() − head·256).
  Session(const SessionOptions& options, std::int32_t lip_radius_q8, firmware::LivePlanSource& source, EventFn emit);

  void set_state(StateFn f) { state_ = std::move(f); }
  void set_record(RecordFn f) { record_ = std::move(f); }
  void set_subscribe(SubscribeFn f) { subscribe_ = std::move(f); }
  // Without it espeak-ng's samples are not kept (replay, --no-audio).
  void set_audio(AudioFn play, SilenceFn silence) {
    audio_ = std::move(play);
    silence_ = std::move(silence);
  }

  // One request line. now(): the earliest tick its plan may start at (the
  // engine's head plus the hand-over), asked once, when the request is
  // composed (after espeak-ng), and recorded with the line. shown(): the
  // tick the output shows on the wall clock, asked at most once (by
  // audio_started, whose client clock maps to it), recorded too.
  using NowFn = std::function<Tick()>;
  void handle_line(const std::string& line, const NowFn& now, const NowFn& shown);
  // An error for a line that never became a request (too long, cut off).
  void refuse_line(const std::string& message);
  // Moves queued items into the source while its ring has room.
  void pump();
  // The output has shown every tick up to k: emits the events due.
  void shown(Tick k);

  // Idle life (idle_life.cpp; docs/live.md, "Idle life"): the generators'
  // movements over a rolling window, up to a second beyond now + the
  // lookahead; due when less than half of it is left. A runner calls
  // plan_idle(now) when due and records the call, so a replay makes the
  // same ones at the same points (its frames then match bit for bit).
  bool idle_due(Tick now) const {
    return options_.idle_life && now + options_.lookahead_ticks + idle_window() / 2 >= idle_to_;
  }
  void plan_idle(Tick now);

  // A say of several clauses (session_clauses.cpp; docs/live.md, "say"):
  // its first clause is synthesised and placed as the request is handled,
  // each later one by next_clause, which a runner calls while clause_due()
  // (one clause a call, between requests). It synthesises, then asks now()
  // once and places the clause where the speech queued ends (or beyond the
  // lip window of now), and records {"tick": now, "clause": true}
  // (set_record_clause), so a replay continues at the same points. A
  // request (not state, subscribe or interrupt) that comes while clauses
  // wait places them first, each recorded the same way; an interrupt that
  // drops the say drops them.
  bool clause_due() const { return clauses_.has_value(); }
  void next_clause(const NowFn& now);
  void set_record_clause(std::function<void(Tick)> f) { record_clause_ = std::move(f); }

  // Nothing queued, playing or due: a runner may end.
  bool idle() const { return !clauses_ && scheduled_.empty() && outbox_.empty() && shown_ >= busy_until_; }
  std::size_t requests() const { return count_; }
  // Request n was accepted and its last event has not come yet.
  // (Or, marks, waits for its audio_started.)
  bool playing(std::size_t n) const { return open_.count(static_cast<std::uint32_t>(n)) > 0 || waiting_marks(n); }

 private:
  struct Queued {
    Tick start, end, offset;
    std::uint32_t tag;
    bool held = false;  // a look's: held until the next look, never released by an interrupt
    bool idle = false;  // the idle life's (tag kIdleTag): yields to what requests queue
    Tick natural_end = 0;  // a request's, before a running idle movement stretched it (0: end)
    bool blocking = true;  // may activate a conflicting parameter (or follows one that does): needs the lookahead
    bool generated = false;  // an auto signal (a say's nod, its sentence-end blink): gives way to a request's own
    bool near = false;       // a request's, near_lips (speech_lead)
    // An idle head drift piece's targets (pitch, yaw, roll, Q14) and onset: a
    // request's head movement inside it returns to them (stretch_rests).
    std::array<std::int16_t, 3> drift{};
    Tick drift_onset = 0;
  };
  class IdleView;  // the session's queue as the generators see it (PlanContext)
  struct Placed;  // a composed request, before it is committed

  static constexpr Tick kNotPlaced = -1;
  Tick now();
  Tick shown_now();
  std::optional<RequestError> dispatch(const Request& r);
  std::optional<RequestError> say(const Request& r);
  // session_clauses.cpp: one clause of a say composed, placed and committed.
  std::optional<RequestError> say_clause(const Request& r, const SayClause& clause);
  void place_waiting_clauses();
  void place_clause(bool with_opener);
  void fit_clause_audio(const script::Script& s, int sample_rate);
  void place_speech(script::Script& out, Tick placed, Tick& base);
  // session_compose.cpp: speech from rest behind the engine's head, where
  // the engine gives it the frames of speech placed in time (docs/live.md
  // "Latency"): the base (< placed), or placed where it may not.
  Tick speech_lead(const script::Script& out, Tick placed, Tick base) const;
  // Whether m moves a parameter the lips may block or lower, or one that
  // lowers those (the conflicts of the lip parameters' conflicts).
  bool near_lips(const MovementSpec& m) const;
  void extend(const Request& r, Tick end);
  std::optional<RequestError> markup(const Request& r);
  std::optional<RequestError> look(const Request& r);
  std::optional<RequestError> interrupt(const Request& r);
  void state(const Request& r);
  std::optional<RequestError> subscribe(const Request& r);
  // marks and audio_started: session_marks.cpp.
  std::optional<RequestError> marks(const Request& r);
  std::optional<RequestError> audio_started(const Request& r);
  std::optional<RequestError> play_marks(const Request& marks, MarkTimeline timeline, Tick base);
  void drop_waiting_marks(std::uint32_t first_tag, Tick at);
  bool waiting_marks(std::size_t n) const;
  // session_compose.cpp: markup text (times relative to the request's start) to a placed plan.
  std::optional<RequestError> compose(const Request& r, const std::string& text, int column, script::Script& out,
                                      Tick& base);
  // arrived >= 0: ticks after base at which the request counts as ended (a held look).
  // session_commit.cpp: commit = order (each channel's order against the
  // queue, the idle life's yield and stretch) + send (to the source, events).
  std::optional<RequestError> commit(const Request& r, script::Script& s, Tick base, Tick arrived = -1);
  bool blocks(const MovementSpec& m, const std::vector<Queued>& queue) const;
  bool bridge_drift(std::vector<Queued>& queue, const MovementSpec& spec, std::uint32_t tag, Placed& p) const;
  Tick early_base(const script::Script& s, Tick base);
  // A look's movement on one channel and where that channel's last look left it (pace_follow).
  struct LookPart {
    Channel channel;
    std::array<Param, 2> params;
    std::array<q14_storage, 2> from;  // Q14
    Tick transition;                  // ticks the move is to take
  };
  bool pace_follow(script::Script& s, const LookPart& part, Tick base);  // true: with a bridge
  Tick pace_look(script::Script& s, Tick saccade);                       // ticks the bridges delay the look (0 or 1)
  std::optional<RequestError> order(const Request& r, const script::Script& s, Tick base, Tick arrived, Placed& p) const;
  void send(const Request& r, const script::Script& s, Tick base, Tick arrived, const Placed& p);
  void announce(const Request& r, Tick first, Tick end);
  std::optional<RequestError> after_tick(const Request& r, Tick& base) const;
  std::size_t held_at(const std::vector<Queued>& queue, Tick start) const;
  std::optional<RequestError> check_queue(const Request& r, const script::Script& s, Tick base);
  RequestError slot_error(const Request& r, const MovementSpec& m) const;
  // Returns the speech cut's first tick (cut_speech), -1 if none was sent.
  Tick cancel_from(std::uint32_t first_tag, Tick at, std::uint32_t tag, bool release_emotions);
  // session_interrupt.cpp: the queued speech from speech_at8 on dropped,
  // what plays cut (or closed with a rest); returns the cut's first tick, or -1.
  Tick drop_speech(std::uint32_t first_tag, Tick at, std::uint32_t tag, std::int64_t speech_at8);
  void end_interrupted(std::uint32_t first_tag, Tick at, Tick cut_from);
  // The speech cut of an interrupt at `at` (its lips fall from what the
  // output shows then), unless a kept request still speaks past it;
  // returns the cut's first tick, or -1.
  Tick cut_speech(std::uint32_t first_tag, Tick at, std::uint32_t tag);
  Tick idle_window() const { return options_.engine.tick_hz; }  // 1 s
  void offer_idle(const MovementSpec& m, Tick now);
  // Drops the idle movements queued on m's channel from m's start on
  // (yields: the channels a request's movements use, for cancel_idle).
  void yield_idle(std::vector<Queued>& queue, const MovementSpec& m, std::array<Tick, kChannelCount>& yields) const;
  void cancel_idle(const std::array<Tick, kChannelCount>& yields);
  // Removes tag's movements on channel c from `from` on, here and in the source.
  void cancel_movements(std::uint32_t tag, Channel c, Tick from);
  void stretch_rests(Placed& p, std::uint32_t tag) const;
  void pace_stretched(MovementSpec& spec, Placed& p) const;
  void schedule(Tick t, Json event, std::uint32_t tag) { scheduled_.emplace(t, Scheduled{std::move(event), tag}); }

  struct Scheduled {
    Json event;
    std::uint32_t tag;
  };
  struct Known {
    std::uint32_t tag;
    Tick end;
    Json id;
  };

  SessionOptions options_;
  std::int32_t lip_radius_q8_;
  firmware::LivePlanSource* source_;
  EventFn emit_;
  StateFn state_;
  RecordFn record_;
  SubscribeFn subscribe_;
  AudioFn audio_;
  SilenceFn silence_;
  std::vector<std::int16_t> audio_samples_;  // the request being composed: from its base tick
  std::size_t count_ = 0;
  const NowFn* clock_ = nullptr;        // the line being handled's
  const NowFn* shown_clock_ = nullptr;  // the line being handled's
  Tick placed_ = kNotPlaced;
  std::optional<Tick> shown_at_;  // asked by the line being handled
  Tick shown_ = -1;
  Tick busy_until_ = 0;  // the end of the last thing queued (a look: its arrival)
  // Per channel, the latest tick a request movement queued near_lips may
  // be off 0 there (its end; cut to a release's start, then the release's fall).
  std::array<Tick, kChannelCount> near_lips_until_ = [] {
    std::array<Tick, kChannelCount> never;
    never.fill(-(1 << 30));
    return never;
  }();
  std::array<std::vector<Queued>, kChannelCount> channels_{};  // per channel, in start order
  std::vector<std::pair<LipSegment, std::uint32_t>> segments_;  // queued speech, in time order
  std::int32_t speech_end_q8_ = 0;
  // Q8 ticks: where speech from rest may start, as the engine counts it
  // (EngineCore::segment_admissible): the last segment's end plus the lip
  // radius, or a speech cut's keep_from.
  std::int64_t quiet_q8_ = 0;
  // Q8 ticks: from where the speech queued or cut blocks nothing (speech_lead):
  // the last segment's end plus the lip radius, or, after a cut, the tick
  // after the interrupt's placement (the engine drops the cut segments there).
  std::int64_t blocks_q8_ = 0;
  // The placement of the interrupt whose cut no speech has followed yet
  // (speech_lead: speech may resume behind the head), kNotPlaced if none.
  Tick resume_cut_at_ = kNotPlaced;
  double look_yaw_ = 0, look_pitch_ = 0;  // the last look's target
  std::array<double, 2> look_head_{};      // the last look's head (yaw, pitch) with a head share
  Tick look_head_end_ = -1;                // the end of that look's head movement (-1: none)
  static constexpr double kLookHeadOnset = 0.4;  // s: a look's head turn
  std::vector<Json> words_;  // the request being composed: word events, ticks from its base
  std::deque<firmware::LiveItem> outbox_;
  std::multimap<Tick, Scheduled> scheduled_;
  std::map<std::string, Known> ids_;      // by id (JSON text), for after=
  std::map<std::uint32_t, Known> open_;   // requests not ended yet, by tag
  struct WaitingMarks {
    Request request;
    MarkTimeline timeline;
  };
  std::map<std::string, WaitingMarks> waiting_marks_;  // by id (JSON text), until their audio_started
  std::map<std::string, Tick> started_marks_;          // by id: the tick their audio started at (the newest)
  // A say's clauses not yet synthesised (next_clause), and where the one
  // being composed continues it (compose, send).
  struct WaitingSay {
    Request request;
    std::vector<SayClause> clauses;
    std::size_t next = 1;             // the next clause's index
    std::size_t words = 0;            // words so far: the next clause's first word index
    std::int64_t start_q8 = 0;        // the say's time 0 (Q8 ticks): word times count from it
  };
  std::optional<WaitingSay> clauses_;
  struct ClauseAt {
    bool later = false;        // a later clause: placed where the speech queued ends, no events of its own but words and ended
    bool several = false;      // of a say of several clauses: its audio ends with its speech
    bool with_opener = false;  // a later clause placed with a first one behind the head: in its feed, not held by the lip window
    std::size_t first_word = 0;
    std::size_t words = 0;      // the clause's words (compose)
    std::int64_t say_start_q8 = 0;
    std::int32_t shift_q8 = 0;  // its time 0 is this far past its base tick (0..255)
    std::int64_t start_q8 = 0;  // its time 0, as placed (compose)
  } clause_;
  std::function<void(Tick)> record_clause_;
  std::shared_ptr<IdleView> idle_view_;
  std::unique_ptr<Generators> idle_;  // one stream for the session, seeded from --seed
  MovementSpec idle_next_{};          // drawn, not yet before the window's end
  bool idle_have_ = false;
  Tick idle_to_ = 0;                  // planned: every idle movement starting before this
};

}  // namespace mien::live
