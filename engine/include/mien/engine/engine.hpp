// The engine: per-channel concatenation (paper §5.2, paper-notes §3), the
// cross-channel resolver with its Dmin− lookahead (paper §6, paper-notes §5),
// and the frame ring the consumer drains.
//
// Streaming model. Each step() advances the *head* tick h by one and, once the
// lookahead is primed, emits the frame of tick k = h − L, where L is the
// longest Dmin− in ticks. At h the engine evaluates every channel only to
// learn which parameters are *blocked* there (paper-notes §5: the test uses
// the channels' own curves) and stores those block masks in a lookahead ring;
// at k it evaluates the channels again for their values and applies
// aF = min(F, Ψ←, Ψ→), Ψ→ being known because the blocks up to k + L are.
// Evaluating twice costs less RAM than a delay line of 240 curve values per
// tick (the masks are 48 bytes a tick); where there are 128-bit lanes (not
// the Cortex-M4) the graded rule keeps that delay line (HeadRow) and
// evaluates once, at the head.
//
// Feeding. The caller adds each channel's movements in order of start before
// the head reaches them: every movement with start <= next_head_tick() must be
// added before the next step(). Only the movements still needed are kept
// (the one playing at k and those starting up to h), so a script of hours
// plays in fixed memory; more than SlotsPerChannel at once is
// Status::capacity_exceeded, never a silent drop.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "mien/engine/channel.hpp"
#include "mien/engine/conflicts.hpp"
#include "mien/engine/detail/q14_lanes.hpp"
#include "mien/engine/engine_storage.hpp"
#include "mien/engine/fixed.hpp"
#include "mien/engine/frame.hpp"
#include "mien/engine/limits.hpp"
#include "mien/engine/lips.hpp"
#include "mien/engine/observer.hpp"
#include "mien/engine/params.hpp"
#include "mien/engine/ring.hpp"
#include "mien/engine/rng.hpp"
#include "mien/engine/status.hpp"

namespace mien {

// One atomic movement (paper §4) on one channel, times in ticks.
struct MovementSpec {
  Channel channel = Channel::emotion;
  Tick start = 0;   // Ts
  Tick end = 0;     // Te (exclusive: the value is 0 at Te)
  Tick onset = 0;   // Do
  Tick offset = 0;  // Dr
  std::array<q14_storage, kParamCount> target{};  // PV_p, Q14; 0 where unused
};

// How a higher channel's activated muscle holds back a conflicting muscle of
// a lower channel (paper §6; docs/engine.md "Across channels").
enum class Resolution : std::uint8_t {
  // The paper's rule (<CONFIG resolution="paper"/>): blocked (0) while the
  // higher muscle is activated, min(F, Ψ←, Ψ→) around it.
  paper,
  // The default. Lowered only as far as needed: to the level
  // max(1 − r², min(0.55, 3.5 · (1 − r))), r = a/full_activation, where the
  // strongest conflicting higher muscle's value is a (0 from
  // a = full_activation on; the jaw always to 0). The ceiling falls toward a
  // level no faster than 1/Dmin− a tick, ahead of it, and comes back no
  // faster than 1/(graded_release/4 · Dmin+) a tick after it. Fully
  // activated muscles still block fully.
  graded,
};

// Graded resolution's defaults: the activation of a higher channel's muscle
// at which it blocks a conflicting lower one fully (Q14, 1.0), and how long
// a fully lowered ceiling takes to come back, in quarters of Dmin+ (4: Dmin+).
inline constexpr q14 kFullActivation = kOne;
inline constexpr std::uint8_t kGradedReleaseQuarters = 4;

// A cut of the speech (barge-in; docs/live.md "interrupt"), EngineCore::cut_speech.
struct SpeechCut {
  Tick from = 0;               // the first tick whose lips fall (>= 0, >= next_emit_tick())
  Tick fall = 1;               // the fall's offset Dr, ticks, 1..kMaxDurationTicks
  std::int32_t keep_from = 0;  // Q8 ticks: segments starting here or later are not cut (> lip_horizon())
};

struct EngineConfig {
  std::uint16_t tick_hz = 100;
  Resolution resolution = Resolution::graded;  // the default; paper on request
  // The vestibulo-ocular reflex (docs/engine.md "The eyes' counter-rotation"):
  // when set, the gaze channel's eye angles are directions in the world and
  // each frame's eyes are them minus the head as combined at that tick
  // (eye_yaw − head_yaw, eye_pitch − head_pitch · 40/30, clamped to ±1). Off
  // (the paper's rule: eye angles in the head) unless the front-end sets it,
  // which it does wherever a script's eye angles are world directions (CONFIG
  // gaze_frame="world", the default), and mien serve always.
  bool vor = false;
  q14 full_activation = kFullActivation;                   // graded: Q14, (0, 1]
  std::uint8_t graded_release = kGradedReleaseQuarters;    // graded: quarters of Dmin+, 1..255
  Priority priority = kDefaultPriority;  // high to low
  q14 threshold = 164;                   // activation ε, Q14 (164/16384 = 0.0100)
  std::array<Tick, kParamCount> dmin_onset{};   // Dmin+ per parameter, ticks
  std::array<Tick, kParamCount> dmin_offset{};  // Dmin− per parameter, ticks
  ConflictTable conflicts = kDefaultConflicts;
  const VisemeTable* visemes = &kDefaultVisemes;
  std::uint64_t seed = 0;

  // Defaults at a given tick rate: Dmin± per parameter from kDefaultDminMs
  // (paper-notes §5's 0.3 s, faster for eyelids and jaw), rounded to the
  // nearest tick and at least one.
  static EngineConfig at_rate(std::uint16_t hz) {
    EngineConfig c;
    c.tick_hz = hz;
    for (std::size_t p = 0; p < kParamCount; ++p) {
      const std::int32_t ms = kDefaultDminMs[kParamInfo[p].muscle];
      Tick d = static_cast<Tick>((ms * static_cast<std::int32_t>(hz) + 500) / 1000);
      if (d < 1) d = 1;
      c.dmin_onset[p] = d;
      c.dmin_offset[p] = d;
    }
    return c;
  }
};

class EngineCore {
 public:
  EngineCore(const EngineCore&) = delete;
  EngineCore& operator=(const EngineCore&) = delete;

  // Resets all state. Errors: invalid_config (tick_hz outside kMinTickHz..
  // kMaxTickHz, threshold outside (0, 1), Dmin+ outside [0, kMaxDurationTicks],
  // Dmin− outside [0, max_dmin_offset_ticks(lookahead capacity)], priority not
  // a permutation, a conflict pair outside 1..19; limits.hpp).
  Status configure(const EngineConfig& config);

  // Errors: invalid_movement (end <= start, negative or too long durations,
  // onset + offset > end − start, a target outside its range), out_of_order
  // / nested_movement (paper §5.2), late_movement (start < next_head_tick()),
  // capacity_exceeded. A movement that blocks no parameter of a lower
  // channel (late_admissible) may start behind the head, down to
  // next_emit_tick(): the lookahead ring's block masks stay exact without it,
  // so it needs no Dmin− lookahead (a look's gaze and head).
  Status add_movement(const MovementSpec& m);
  // m activates no parameter that conflicts with another (nor does the
  // movement it follows on its channel), or its channel has the lowest
  // priority: it changes no block mask the head has marked.
  bool late_admissible(const MovementSpec& m) const;
  // Parameters that conflict with another (blocked in lower channels when activated).
  std::uint64_t conflicting_params() const { return conflicting_mask_; }

  // A phoneme segment for the speech channel's dominance model, in time
  // order. Segments starting at or before lip_horizon() (Q8 ticks) must be
  // added before the next step(): anticipatory coarticulation looks ahead.
  // Errors: late_movement (segment_admissible), out_of_order,
  // invalid_movement, capacity_exceeded.
  Status add_segment(const LipSegment& s);
  // Whether s may be added now: beyond the lip window of every tick
  // evaluated (lip_time(head − 1) + radius), or speech from rest: s starts
  // after every tick evaluated, and no speech before it reaches it (each
  // segment added ends at least the radius before it, and the fall of a
  // speech cut is over and its dropped segments lie before it), or s
  // follows such a segment whose start is not evaluated yet. Speech from
  // rest has no anticipation before its first segment's start (the lip
  // gate, LipChannel::set_gate): the ticks before it keep the lips they
  // have, whenever it comes, so the frames do not depend on how far ahead
  // the head was. Its lips ramp in from rest from that start on.
  //
  // Speech from rest may also start behind the head, down to the tick after
  // next_emit_tick() (where there are 128-bit lanes; not on the Cortex-M4):
  // the next step() marks the ticks from its start to the head again (lip
  // blend, block masks, graded levels and the ceilings they set back to the
  // next emitted tick), and the frames are those of the speech added in
  // time, whenever the condition holds that makes the blocks it would have
  // set before its start change nothing already emitted (behind_admissible):
  // speech is the highest channel, no speech cut is under way, no other
  // channel holds a movement on a parameter the lips may block or lower
  // (conflicts of a lip parameter) in the two lookaheads before the start,
  // and (graded) the shared ceilings of those parameters followed the
  // ring without rising (holding still only with no flicker window open:
  // at rest, they do) at every tick emitted from a lookahead before it. The segments after it in the same feed (before the next
  // step()) follow it there (tests/engine/late_speech_test.cpp).
  //
  // Speech may also resume behind the head after a cut (barge-in: say
  // something else now), on the same hosts: when speech is the highest
  // channel, no segment came after the cut, and its first tick `from` lies
  // from the cut's from to the head at which the cut segments were dropped
  // (every tick evaluated after the drop is then marked again with it), or
  // later where no other channel's movement is off 0 on a parameter the
  // lips may block or lower from the tick before the next emitted one on.
  // Graded, later where one is: then the ticks behind the head get its lips
  // only, and its blocks start at the head, as for speech added there (what
  // they lower yields over the lookahead while it already speaks).
  // Only at the tick after next_emit_tick(), so its frames do not depend on
  // where the head was when it came: before that it waits (segment_waits;
  // a live feed holds it back). The ticks marked again get what the head
  // gives after a drop: the lips the fall's and the new speech's by max,
  // the blocks the new speech's, and (graded) the levels the lower of those
  // marked with the cut speech and the new speech's.
  bool segment_admissible(const LipSegment& s) const { return segment_fit(s) != SegmentFit::late; }
  bool segment_waits(const LipSegment& s) const { return segment_fit(s) == SegmentFit::waits; }
  // s resumes speech after a cut, now or once it stops waiting: the cut
  // speech it follows is dropped, so it need not start after that.
  bool segment_resumes(const LipSegment& s) const {
    const SegmentFit f = segment_fit(s);
    return f == SegmentFit::after_cut || f == SegmentFit::after_cut_lips || f == SegmentFit::waits;
  }

  // Cuts the speech held and to come that starts before cut.keep_from: from
  // cut.from on its lips fall from their value at from − 1 to 0 as a cut
  // movement falls (paper §5.2, paper-notes §3: (1 + h)·2^(−x/Dr) − 1 per
  // lip parameter, floored at 0; at rest x = Dr·log2(1 + h) <= Dr ticks
  // after, a step of at most 2·(1 − 2^(−1/Dr)) a tick), blended by max with
  // the segments from keep_from on. Ticks the head has evaluated are
  // rewritten, so the result does not depend on how far ahead the head is.
  // The resolver's blocks stay the cut speech's until its segments are
  // dropped (the first head whose lip window reaches keep_from).
  // Errors: late_movement (from < next_emit_tick(), keep_from <=
  // lip_horizon()), invalid_movement (from < 0, fall out of range).
  Status cut_speech(const SpeechCut& cut);
  std::int64_t lip_horizon() const { return static_cast<std::int64_t>(lip_time(head_)) + lips_.radius(); }
  std::size_t segments_held() const { return lips_.held(); }

  // Movements starting at or before this tick must be added before step().
  Tick next_head_tick() const { return head_; }
  // The tick of the next frame step() will emit.
  Tick next_emit_tick() const { return head_ - lookahead_; }
  Tick lookahead_ticks() const { return lookahead_; }

  // Advances one tick; emits one frame into frames() once primed.
  // ring_full: nothing was done, drain frames() first.
  Status step();

  // Advances one tick doing only the bookkeeping that decides whether
  // movements and segments fit (admission, retirement): no curves, no frames.
  // A whole plan rehearsed this way fails exactly where step() would, at a
  // fraction of the cost. Afterwards step() refuses (not_configured) until
  // configure() is called again.
  Status rehearse_step();

  RingBufferBase<Frame>& frames() { return *frames_; }
  Pcg32& rng() { return rng_; }
  const EngineConfig& config() const { return config_; }
  std::size_t slots_per_channel() const { return slots_per_channel_; }
  std::size_t movements_held(Channel c) const { return count_[index(c)]; }
  // Attaches an observer (nullptr detaches); it must outlive its use.
  void set_observer(EngineObserver* observer) { observer_ = observer; }

 protected:
  EngineCore(MovementSlot* slots, std::size_t slots_per_channel, LookaheadEntry* lookahead,
             std::size_t lookahead_capacity, LipSegment* segments, std::size_t segment_capacity,
             RingBufferBase<Frame>& frames, HeadRow* head_rows = nullptr, std::size_t head_row_capacity = 0)
      : segments_(segments),
        segment_capacity_(segment_capacity),
        slots_(slots),
        slots_per_channel_(slots_per_channel),
        lookahead_ring_(lookahead),
        lookahead_mask_(lookahead_capacity - 1),
        frames_(&frames) {
    if constexpr (detail::kSimdLanes) {
      head_rows_[0].rows = head_rows;
      head_rows_[0].capacity = head_row_capacity;
    }
  }
  ~EngineCore() = default;

 private:
  static constexpr Tick kNone = detail::kNoTick;  // "no such tick"

  // How a segment fits (segment_admissible): refused, beyond the lip
  // window, opening speech from rest (its start the lip gate), or after
  // such a start not yet evaluated.
  // after_cut_lips: resuming after a cut, its lips behind the head and its
  // blocks from the head on (after_cut_fit).
  enum class SegmentFit : std::uint8_t { late, window, opens_gate, in_gate, behind, after_cut, after_cut_lips, waits };
  SegmentFit segment_fit(const LipSegment& s) const;
  // Speech from rest behind the head (segment_admissible), where there are
  // 128-bit lanes: whether its first tick `from` may be, the parameters the
  // lips may block or lower (reach), a retired movement's reach; the
  // re-marking of [from, head) at the next step() and the block runs'
  // bookkeeping after it (engine/src/late_speech.cpp).
  bool behind_admissible(Tick from) const;
  bool reach_quiet(Tick from, Tick quiet) const;
  SegmentFit after_cut_fit(Tick from) const;  // after_cut, after_cut_lips, waits or late
  Tick reach_until(const MovementSlot& s, Tick next) const;
  void note_retired(std::size_t c, const MovementSlot& s, Tick next);
  void remark_behind();
  void remark_tick(Tick t);
  void retrack_blocks();

  MovementSlot& slot(std::size_t c, std::size_t i) const {
    return slots_[c * slots_per_channel_ + (first_[c] + i) % slots_per_channel_];
  }
  const MovementSlot* piece_at(std::size_t c, Tick t) const;
  // The movements of all channels at tick t; returns the mask of channels
  // with a movement under way. The others are all 0 and their rows of out
  // are not written.
  std::uint32_t evaluate_channels(Tick t, ChannelValues& out) const;
  std::uint32_t evaluate_head_channels(Tick h, ChannelValues& out);
  // Tick t's head row, nullptr where there are none (a scalar core, or a
  // lookahead longer than the ring of them).
  HeadRow* head_row(Tick t) const {
    if constexpr (detail::kSimdLanes) {
      const HeadRowRing& r = head_rows_[0];
      return r.on ? &r.rows[static_cast<std::size_t>(t) & (r.capacity - 1)] : nullptr;
    }
    return nullptr;
  }
  // The parameters of channel c activated at the head tick h (|F| > ε),
  // among the conflicting ones, mostly without evaluating a curve.
  std::uint64_t head_activation(std::size_t c, Tick h) const;
  void find_next_block(std::size_t c, std::size_t p, Tick after);
  // The phases of step(): the head's block masks; the channels' own curves
  // at the emitted tick (concatenation, lip blend); the resolver per
  // channel; the combination across channels into the frame.
  void mark_head(Tick h);
  std::uint64_t lips_activation(Tick h, LookaheadEntry& entry) const;
  // vals is k's head row where there is one (head_row), evaluated at the head.
  std::uint32_t channel_curves(Tick k, const LookaheadEntry& at_k, ChannelValues& vals) const;
  void track_block_ends(std::size_t c, Tick k, std::uint64_t blocked);
  void resolve_channel(std::size_t c, Tick k, std::uint64_t blocked, q14_storage* v);
  Frame combine(Tick k, const ChannelValues& vals, std::uint32_t live) const;
  Frame combine_scalar(Tick k, const ChannelValues& vals, std::uint32_t live) const;
  // Graded resolution: the levels of the head tick from the strongest
  // activation of each parameter in the set any over the higher channels,
  // and the ceilings they set on the ticks before h still in the ring
  // (entry.ceiling and back); graded_activation: one channel's activated
  // set at the head, its values folded into strongest.
  void grade_head(Tick h, const q14_storage* strongest, std::uint64_t any, LookaheadEntry& entry);
  // grade_head's parts: the levels of one tick, and their ramps back over the
  // ring's ticks from h − 1 down to stop (lowering only).
  void graded_levels(const q14_storage* strongest, std::uint64_t any, std::uint8_t* level) const;
  void walk_back(Tick h, const std::uint8_t* level, Tick stop);
  std::uint64_t graded_activation(std::size_t c, Tick h, const LookaheadEntry& entry, std::uint64_t lips_active,
                                  q14_storage* strongest) const;
  // mark_head's blocks and activations at t over the channels (rows: graded with fresh head rows).
  inline std::uint64_t mark_blocks(Tick t, LookaheadEntry& entry, std::uint64_t lips_active, const HeadRow* rows,
                                   q14_storage* strongest, std::uint64_t* active_in);  // engine/src/mark_blocks.hpp
  // The same over every channel where the head rows are evaluated (mark_blocks).
  std::uint64_t graded_head_rows(const HeadRow& row, LookaheadEntry& entry, std::uint64_t lips_active,
                                 q14_storage* strongest, std::uint64_t* active_in);
  // Graded resolution at k: the shared ceiling follows the ring's down and
  // recovers at its rate; each channel's rows are capped where a block of
  // its own is at k, ahead (up to the head) or recovering behind.
  void resolve_graded(Tick k, const LookaheadEntry& at_k, ChannelValues& vals, std::uint32_t live);
  std::uint64_t begin_caps(std::size_t c, Tick k, std::uint64_t capped, q14_storage* v);
  void advance_graded_ceiling(Tick k, const LookaheadEntry& at_k);
  void lowest_in_view(Tick k, std::uint8_t* out) const;
  bool view_by_runs(Tick k, std::uint8_t* out) const;
  void start_view_run(Tick from, bool build);
  // Their loops on a scalar core (where lane code costs flash).
  void walk_back_scalar(Tick h, const std::uint8_t* level);
  void recover_scalar(const LookaheadEntry& at_k, const std::uint8_t* in_view);
  // engine/src/resolve.cpp: the rates and reset of the resolver's state
  // (configure), and the resolver at k by the configured rule (step).
  void configure_resolution();
  void resolve(Tick k, const LookaheadEntry& at_k, ChannelValues& vals, std::uint32_t live);
  void retire(Tick next_emit);
  // engine/src/speech_cut.cpp: around mark_head(h) while a cut is on: drops
  // the cut segments and takes the level at from − 1 (before), writes the
  // fall into h's lips (after).
  void cut_before_head(Tick h);
  void cut_after_head(Tick h, LookaheadEntry& entry);

  // The speech cut under way (cut_speech).
  using CutState = detail::CutState;
  CutState cut_{};
  // Q8 ticks: where speech from rest may start (segment_admissible): each
  // segment added ends the lip radius before it, and a cut's fall and
  // dropped segments are behind it.
  std::int64_t quiet8_ = 0;

  LipSegment* segments_;
  std::size_t segment_capacity_;
  LipChannel lips_;
  MovementSlot* slots_;
  std::size_t slots_per_channel_;
  LookaheadEntry& lookahead_at(Tick t) const { return lookahead_ring_[static_cast<std::size_t>(t) & lookahead_mask_]; }

  LookaheadEntry* lookahead_ring_;
  std::size_t lookahead_mask_;  // capacity − 1, capacity a power of two
  RingBufferBase<Frame>* frames_;

  EngineConfig config_{};
  bool configured_ = false;
  bool rehearsed_ = false;  // rehearse_step() left the curves' state behind
  Tick head_ = 0;
  Tick lookahead_ = 0;  // L = max Dmin− in ticks
  std::array<std::uint64_t, kParamCount> conflicts_{};
  std::uint64_t conflicting_mask_ = 0;  // parameters that conflict with any other
  bool conflicting_below_32_ = true;  // the head may evaluate the first 32 parameters only
  std::array<std::uint32_t, kParamCount> recip_dmin_onset_{};
  std::array<std::uint32_t, kParamCount> recip_dmin_offset_{};
  std::array<std::size_t, kChannelCount> first_{};
  std::array<std::size_t, kChannelCount> count_{};
  // Per channel and parameter: the last blocked tick already emitted (for
  // Ψ←, written when a block ends) and the earliest blocked tick in (k, h]
  // (for Ψ→; while p stays blocked it may be stale and is looked up again
  // when p is free), kNone if none.
  std::array<std::array<Tick, kParamCount>, kChannelCount> last_block_{};
  std::array<std::array<Tick, kParamCount>, kChannelCount> next_block_{};
  std::array<std::uint64_t, kChannelCount> pending_{};  // next_block_ is set (a block ahead in the ring)
  std::array<std::uint64_t, kChannelCount> recent_{};   // last_block_ may be within Dmin+
  std::array<std::uint64_t, kChannelCount> blocked_prev_{};  // blocked at the previous emitted tick
  // Graded resolution: the ceiling applied at the emitted tick (Q14, per
  // parameter, shared by the channels blocked on it); per parameter the
  // descent (Q8 a tick), the recovery (Q14 a tick) and the ticks a recovery
  // from 0 takes; per channel the head's blocks at the previous head tick
  // and the parameters whose latest block run ended ahead of the emitted
  // tick (its last tick in next_block_, which graded does not otherwise use).
  std::array<q14_storage, kParamCount> graded_ceiling_{};
  // Against flicker: per parameter, the ticks left in the window after a
  // fall of 0.1 or more (settle_), the peak before the current fall and its
  // bottom (Q14); the window's length in ticks.
  std::array<std::uint8_t, kParamCount> settle_{};
  std::array<q14_storage, kParamCount> dip_top_{}, dip_bottom_{};
  std::uint8_t settle_ticks_ = 25;
  std::array<std::uint8_t, kParamCount> descent_q8_{};
  std::array<q14_storage, kParamCount> recovery_step_{};
  std::array<Tick, kParamCount> recovery_ticks_{};
  std::array<std::uint64_t, kChannelCount> head_prev_{};
  std::array<std::uint64_t, kChannelCount> ahead_{};
  // Graded, per channel: the parameters it was capped on at the previous
  // emitted tick, and those whose cap began below the channel's value (the
  // shared ceiling lowered for the channels under it, by its own or a lower
  // channel's activation): there the cap falls from 1 at the descent a tick
  // from the tick it began (in last_block_, free while a cap begins) and is
  // the ceiling once that is higher.
  std::array<std::uint64_t, kChannelCount> capped_prev_{};
  std::array<std::uint64_t, kChannelCount> starting_{};
  // mark_head: per rank, the last activated set and the union of its conflicts.
  std::array<std::uint64_t, kChannelCount - 1> memo_active_{};
  std::array<std::uint64_t, kChannelCount - 1> memo_conflicts_{};
  std::uint32_t full_recip_ = 0;  // graded: 2^30 / full_activation
  // Graded, only where there are 128-bit lanes (the levels in byte lanes):
  // per parameter q, 0 on the parameters q conflicts with, 0xFF elsewhere.
  // Set by configure; no bytes on a scalar core.
  [[no_unique_address]] std::array<std::array<std::uint8_t, kParamCount>, detail::kSimdLanes ? kParamCount : 0> conflict_free_{};
  // And by the 16-, 16- and 8-byte vectors (bits 1, 2, 4 of the index) that
  // the parameters of their rows fall in, the parameters q (bits).
  [[no_unique_address]] std::array<std::uint64_t, detail::kSimdLanes ? 8 : 0> level_classes_{};
  // Graded, only there too: per block of kViewBlockTicks head ticks (ring of
  // kViewBlocks by tick / kViewBlockTicks), the lowest level set in it, so
  // that the lowest ceiling in view takes a row a block (resolve_graded.cpp).
  static constexpr std::size_t kViewBlockTicks = 8, kViewBlocks = 16;
  [[no_unique_address]] std::array<std::array<std::uint8_t, kParamCount>, detail::kSimdLanes ? kViewBlocks : 0> view_blocks_{};
  // Graded: the latest head tick that set a ceiling below 1 (it and the
  // ticks before it may hold one), and whether every ceiling is at 1 with
  // no flicker window open: then the emitted tick has nothing to do.
  Tick graded_low_until_ = -1;
  bool graded_rest_ = true;
  // Speech from rest behind the head (behind_admissible), only where there
  // are 128-bit lanes (detail::BehindState).
  using Behind = detail::BehindState;
  [[no_unique_address]] std::array<Behind, detail::kSimdLanes ? 1 : 0> behind_{};
  // The head rows (HeadRow), only where there are 128-bit lanes
  // (detail::HeadRowRing).
  static constexpr Tick kMaxTick = detail::kMaxTick;
  using HeadPiece = detail::HeadPiece;
  using HeadRowRing = detail::HeadRowRing;
  [[no_unique_address]] std::array<HeadRowRing, detail::kSimdLanes ? 1 : 0> head_rows_{};
  Pcg32 rng_{0};
  EngineObserver* observer_ = nullptr;
};


// The application's static storage handed to the engine core (QP style);
// capacities are compile-time, the code is shared (ETL style).
template <std::size_t SlotsPerChannel = kDefaultSlotsPerChannel, std::size_t LookaheadCapacity = kDefaultLookaheadCapacity,
          std::size_t RingFrames = kDefaultRingFrames, std::size_t Segments = kDefaultSegmentCapacity>
class Engine : private detail::EngineStorage<SlotsPerChannel, LookaheadCapacity, RingFrames, Segments>,
               public EngineCore {
  static_assert(SlotsPerChannel >= 2, "a channel needs room for the playing and the next movement");
  static_assert(Segments >= 1 && (Segments & (Segments - 1)) == 0, "segment capacity: a power of two");
  static_assert(LookaheadCapacity >= 1 && (LookaheadCapacity & (LookaheadCapacity - 1)) == 0,
                "lookahead capacity: a power of two");
  using Storage = detail::EngineStorage<SlotsPerChannel, LookaheadCapacity, RingFrames, Segments>;

 public:
  Engine()
      : EngineCore(Storage::slot_storage_.data(), SlotsPerChannel, Storage::lookahead_storage_.data(),
                   LookaheadCapacity, Storage::segment_storage_.data(), Segments, Storage::ring_,
                   Storage::head_row_storage_.data(), head_row_ticks(LookaheadCapacity)) {}
};

}  // namespace mien
