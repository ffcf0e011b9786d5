// The channel generators (paper §2; docs/generators.md): random blinks
// (channel 1), idle gaze of fixations and saccades (channel 5) and slow head
// drift (channel 6). Each emits ordinary atomic movements on its channel, in
// order of start, so they concatenate and are resolved exactly like
// scripted ones. Freestanding like the rest of the engine: fixed point, no
// heap, each generator a PCG32 stream seeded from the script's seed, so the
// same script and seed give the same movements on every architecture.
//
// Whoever feeds the engine runs them ahead of its head: the hosted front-end
// when it builds a script's plan (so rehearsal, `mien compile` and `mien
// trace` see the same movements), a board from the same calls. What they
// need to know of the script comes through PlanContext.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mien/engine/channel.hpp"
#include "mien/engine/engine.hpp"
#include "mien/engine/fixed.hpp"
#include "mien/engine/limits.hpp"
#include "mien/engine/rng.hpp"

namespace mien {

// A nod the idle head drift carries (the auto signals' nods): head_pitch
// offsets from the drift's level, down to `down` (Q14, < 0) at `lowest`,
// up to `up` at `highest`, back to the level at `end`; ticks, in order.
struct HeadNod {
  Tick start = 0, lowest = 0, highest = 0, end = 0;
  std::int16_t down = 0, up = 0;
};

// What the generators ask of the scripted plan.
class PlanContext {
 public:
  // Whether the speech channel speaks at tick t (inside an utterance's
  // sounds, pauses between sentences excepted). Default: never.
  virtual bool speaking(Tick) const { return false; }
  // The first scripted movement on channel c that ends after tick t:
  // false if there is none. Generated movements keep clear of them.
  // Default: none. (Not pure: a bare-metal image then needs no
  // __cxa_pure_virtual.)
  virtual bool next_scripted(Channel, Tick, Tick&, Tick&) const { return false; }
  // The head's posture at tick t (head_pitch, head_yaw, head_roll, Q14) as
  // the frames will show it, for the eyes' counter-rotation (the
  // vestibulo-ocular reflex); false if not known (then the idle gaze does
  // not compensate). Default: not known.
  virtual bool head_at(Tick, std::int16_t*) const { return false; }
  // The first nod for the head drift to carry that starts at or after tick
  // t: false if there is none. These are not scripted movements (no
  // next_scripted span): the drift weaves them into its chain, as offsets on
  // its level, so it carries on through them. Default: none.
  virtual bool next_nod(Tick, HeadNod&) const { return false; }

 protected:
  PlanContext() = default;
  PlanContext(const PlanContext&) = default;
  PlanContext& operator=(const PlanContext&) = default;
  ~PlanContext() = default;  // owned by the caller, never deleted through this
};

struct GeneratorConfig {
  bool blinks = true;       // random_blinks
  bool idle_motion = true;  // gaze saccades and head drift
  std::uint64_t seed = 0;
  std::uint16_t tick_hz = 100;
  Tick end = 0;  // no generated movement starts at or after this tick
  // The engine's lookahead (the longest Dmin−, ticks): every movement
  // starting within it is held at once, so the gaze's pursuit steps keep
  // more than half of it apart (none when that exceeds 600 ms).
  Tick lookahead = 0;
  // The engine counter-rotates the eyes itself every tick (EngineConfig::vor):
  // the gaze's targets are then world directions as they stand, with no
  // pursuit steps and no need of PlanContext::head_at.
  bool vor = false;
};

namespace detail {

// A log-normal duration in ticks: median·2^(σ·Z) with Z an approximately
// normal variate (the sum of four uniforms, scaled: tails cut at 3.5 σ),
// σ in log2 units as Q16. Right-skewed like the measured distributions.
Tick lognormal_ticks(Pcg32& rng, Tick median, std::int32_t sigma_log2_q16);
// Uniform in [lo, hi] (Q14 or ticks).
std::int32_t uniform(Pcg32& rng, std::int32_t lo, std::int32_t hi);

// The onset (or preceding offset) that makes a paper §5.2 transition of a
// step `delta` (Q14, its magnitude) last `transition` ticks: the curve
// reaches PV after ξ = D·log2(1 + |delta|), so D = transition / log2(1 +
// |delta|), at most `cap` (a tiny step then ends sooner; it is tiny).
Tick concatenated_duration(Tick transition, std::int32_t delta, Tick cap);

// A chain of overlapping movements on one channel, each holding its targets
// until the next one takes over along a transition that lasts as long as
// asked (paper §5.2, planned with concatenated_duration): a rise into
// movement i+1 is paced by its onset, a fall by movement i's offset. The
// first movement (from rest) rises over its onset as §4 says. Ends increase
// along the chain (no nesting) and stay within the horizon given, so the
// chain is over before a scripted movement starts there.
class Chain {
 public:
  // cap: the longest onset or offset; least_fall: near a horizon, the
  // shortest offset a fall keeps (ticks; a shorter one moves too fast).
  void reset(Channel c, const std::uint8_t* params, std::size_t n, Tick cap, Tick least_fall = 1);
  // A new target from `start`, reached `transition` ticks later; every
  // movement of the chain ends by `horizon`. False (nothing pushed) if there
  // is no room for it before the horizon: the caller closes instead.
  bool push(Tick start, Tick transition, const std::int16_t* values, Tick horizon);
  // Back to rest from `start` over `transition` ticks; the chain's last
  // movement ends by `horizon` (kMaxMovementEndTick: anywhere).
  void close(Tick start, Tick transition, Tick horizon);
  // The next finished movement, in order of start.
  bool pop(MovementSpec& out);
  bool pending() const { return pending_; }
  bool queued() const { return queued_ > 0; }
  // The longest transition push() can honour from `start` before `horizon`.
  Tick room(Tick start, Tick horizon) const { return horizon - start - 4; }

 private:
  void finish(Tick next_start, Tick transition, const std::int16_t* next_values, Tick limit);
  void enqueue(const MovementSpec& m);

  Channel channel_ = Channel::gaze;
  std::uint8_t params_[3]{};
  std::size_t n_ = 0;
  Tick cap_ = 0;
  Tick least_fall_ = 1;
  bool pending_ = false;
  MovementSpec next_{};  // the pending movement: start, onset and targets set
  std::int16_t values_[3]{};
  Tick last_end_ = 0;  // the end of the last movement emitted
  MovementSpec queue_[2]{};
  std::size_t queued_ = 0;
};

}  // namespace detail

// Channel 1: blinks of orbicularis_oculi_palpebralis (both sides), closing
// in 0.1 s, closed 0.05 s, reopening over 0.2 s (Stern et al. 1984; Evinger
// et al. 1991); inter-blink intervals log-normal with medians for listening
// (17 a minute) and speaking (26 a minute; Bentivoglio et al. 1997), at
// least 0.3 s between one blink's end and the next one's start; a blink
// also comes with a large gaze shift when one is requested.
class BlinkGenerator {
 public:
  void configure(const GeneratorConfig& config, const PlanContext& context);
  // The next blink (start order); false when none starts before config.end.
  bool next(MovementSpec& out);
  // A large saccade at tick t asks for a blink there (taken if it fits).
  void request(Tick t);
  // Where next() will start (config.end or later: none).
  Tick peek_start() const;

 private:
  Tick draw_interval(Tick from);
  Tick schedule(Tick from);
  Tick fit(Tick t) const;  // the earliest start >= t clear of scripted blinks

  GeneratorConfig config_{};
  const PlanContext* context_ = nullptr;
  Pcg32 rng_{0};
  Tick close_ = 0, hold_ = 0, open_ = 0, refractory_ = 0;
  Tick median_listening_ = 0, median_speaking_ = 0;
  Tick mean_listening_ = 0, mean_speaking_ = 0;
  Tick earliest_ = 0;    // the refractory period: no blink starts before it
  Tick candidate_ = 0;   // the next random blink
  Tick requested_ = -1;  // a requested blink, -1 if none
};

// Channel 5: idle gaze. Fixations (log-normal, median 1.6 s listening, 1.0 s
// speaking) joined by saccades whose duration follows the main sequence,
// 21 ms + 2.2 ms per degree (Carpenter 1988); on the partner's face 75 % of
// the fixations listening, 40 % speaking, otherwise a look away. Targets
// are directions in the world (the head's frame at rest) within ±15° yaw
// and ±10° pitch. The eyes counter-rotate as the head moves
// (vestibulo-ocular reflex), so the gaze stays on its target: with
// GeneratorConfig::vor the engine does it every tick and the targets are
// emitted as they are; otherwise, where PlanContext::head_at knows the
// head, in small pursuit steps during each fixation. Scripted
// gaze movements take over: the idle chain ends before them and starts
// again after them.
class GazeGenerator {
 public:
  void configure(const GeneratorConfig& config, const PlanContext& context, BlinkGenerator* blinks);
  bool next(MovementSpec& out);
  Tick peek_start() const { return next_saccade_; }

  // Degrees per unit: limits.hpp (kEyeYawDegreesPerUnit, kEyePitchDegreesPerUnit).

 private:
  void step();
  bool track();
  void close(Tick s, Tick rest_by, Tick horizon);
  // The eye angles (Q14) that look at the world direction (yaw_, pitch_)
  // with the head as it is at tick t.
  void eyes_at(Tick t, std::int16_t* out) const;
  bool straight(Tick t, const std::int16_t* to) const;
  static std::int32_t apart(const std::int16_t* a, const std::int16_t* b);

  GeneratorConfig config_{};
  const PlanContext* context_ = nullptr;
  BlinkGenerator* blinks_ = nullptr;
  Pcg32 rng_{0};
  detail::Chain chain_;
  Tick next_saccade_ = 0;
  std::int32_t yaw_ = 0, pitch_ = 0;  // current target in the world, tenths of a degree
  Tick tracked_ = 0;          // the eyes' last planned point of the fixation
  Tick horizon_ = 0;          // the chain's horizon for this fixation
  std::int16_t eyes_[2]{};    // the eye angles planned for tracked_ (Q14)
  bool tracking_ = false;
};

// Channel 6: continuous slow head drift, a new small posture every 2.5–5 s
// reached just as the next one starts (head_pitch ±0.05, head_yaw ±0.08,
// head_roll ±0.03). The nods PlanContext::next_nod gives ride on it: the
// chain goes down and up from the drift's level, which keeps moving
// towards its next posture meanwhile. Scripted head movements take over as
// for gaze; the head is back at rest by the last frame.
class HeadDriftGenerator {
 public:
  void configure(const GeneratorConfig& config, const PlanContext& context);
  bool next(MovementSpec& out);
  Tick peek_start() const { return next_move_; }
  // How many of the context's nods the chain carried (the others: no room).
  std::uint16_t nods_carried() const { return carried_; }

 private:
  void step();
  bool carry(const HeadNod& n, Tick s, Tick horizon);
  bool continue_nod(Tick horizon);
  void draw_target(Tick s);
  void level_at(Tick t, std::int16_t* out) const;
  bool push(Tick start, Tick transition, const std::int16_t* values, Tick horizon);

  GeneratorConfig config_{};
  const PlanContext* context_ = nullptr;
  Pcg32 rng_{0};
  detail::Chain chain_;
  Tick next_move_ = 0;
  std::int16_t current_[3]{};  // the posture last pushed (Q14)
  // The drift's step under way: from `from_` at from_at_ to target_ at
  // target_at_ (Q14, ticks); a nod inside it rides on the line between.
  std::int16_t from_[3]{}, target_[3]{};
  Tick from_at_ = 0, target_at_ = 0;
  bool has_target_ = false;
  Tick nod_from_ = 0;   // nods starting before this are done with
  Tick free_from_ = 0;  // after a yield: the chain may start again from here
  Tick starts_[4]{};    // the last four movement starts (the engine's slots)
  HeadNod nod_{};       // the nod under way
  Tick lead_at_ = 0;    // where the drift's lead into it starts
  std::uint8_t nod_stage_ = 0;  // its next movement (0: none under way)
  std::uint16_t carried_ = 0;
};

// All generators of a script, merged in order of start.
class Generators {
 public:
  void configure(const GeneratorConfig& config, const PlanContext& context);
  // The next generated movement, any channel, in order of start; false
  // when every generator is done.
  bool next(MovementSpec& out);
  std::uint16_t nods_carried() const { return head_.nods_carried(); }

 private:
  bool fill(std::size_t g);
  GeneratorConfig config_{};
  BlinkGenerator blinks_;
  GazeGenerator gaze_;
  HeadDriftGenerator head_;
  // One movement looked ahead per chain generator (gaze, head).
  MovementSpec ahead_[2]{};
  bool have_[2]{};
  bool done_[2]{};
};

}  // namespace mien
