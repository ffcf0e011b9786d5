// The lip channel (paper §5.1, paper-notes §4): Cohen–Massaro dominance
// blending of viseme targets over phoneme segments, in fixed point.
//
//   D_sp(t) = α_sp · (exp(−θ_sp · τ^c) − 2^−12)⁺   τ = distance from t to s's apex
//   F_p(t)  = Σ_s D_sp(t) · T_sp / (D_rest(t) + Σ_s D_sp(t))
//
// θ− (anticipatory) applies before the apex, θ+ (carry-over) after it.
// mien's definitions (docs/speech.md, "Continuity"):
//  * the dominance is lowered by 2^−12 and cut at 0, so every segment has a
//    finite reach and its weight fades to 0 continuously (a hard cut made
//    the normalised blend jump when a segment left the reach);
//  * the rest face is a dominance of its own with all targets 0: α_rest
//    outside every run of contiguous segments, fading with the depth into a
//    run. Pauses, long silences and the edges of every utterance therefore
//    return the lips smoothly to rest, and the blend is never 0/0;
//  * a segment longer than two hold margins holds its target over its
//    interior (its apex interval spans start + margin .. end − margin), so a
//    long vowel keeps its shape instead of being reached only at its centre.
// Segments of every utterance take part (utterances that follow closely
// coarticulate); far from any segment the channel is 0.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "mien/engine/detail/q14_lanes.hpp"
#include "mien/engine/fixed.hpp"
#include "mien/engine/limits.hpp"
#include "mien/engine/params.hpp"
#include "mien/engine/result.hpp"
#include "mien/engine/status.hpp"
#include "mien/engine/viseme.hpp"

namespace mien {

// The lip parameters the dominance model drives; a paired one drives both sides.
enum class LipParam : std::uint8_t {
  funneler,                  // orbicularis_oris_funneler: rounding, protrusion
  pressor,                   // orbicularis_oris_pressor: lips pressed together
  masseter,                  // jaw opening
  depressor_labii,           // lower lip down (open vowels)
  levator_labii_superioris,  // upper lip up (f v, open vowels)
};
// Risorius and mentalis would shape i/E and f/v better, but they conflict
// with the smile's zygomatics (Table 2): speech would then block every
// smile all along, which the paper's Figure 7 does not do.
inline constexpr std::size_t kLipParamCount = 5;
// The canonical parameters each LipParam drives.
extern const std::uint64_t kLipParamMask[kLipParamCount];

// One viseme's articulation of one lip parameter.
struct Dominance {
  q14_storage target;        // T_sp, Q14
  std::uint16_t magnitude;   // α, Q8 (256 = 1.0), 1..65535
  std::uint16_t rate_before; // θ− per second^c, Q4 (16 = 1/s)
  std::uint16_t rate_after;  // θ+ per second^c, Q4
};

struct VisemeShape {
  std::array<Dominance, kLipParamCount> param;
  std::uint8_t exponent;  // c, Q4 (16 = 1.0); 8..64
  std::uint8_t apex_ms;   // Da: the apex interval around the centre, ms
};

struct VisemeTable {
  std::array<VisemeShape, kVisemeCount> viseme;
  // The rest face's dominance: α_rest (Q8, 256 = 1.0) outside every run of
  // contiguous segments; at depth d into a run (the distance to its nearer
  // end) α_rest · (2^(−θ_rest·d·log2 e) − 2^−12)⁺, θ_rest per second, Q4.
  std::uint16_t rest_magnitude;
  std::uint16_t rest_rate;
  // Segments longer than 2·hold_margin_ms hold their target from
  // start + margin to end − margin (ms, 1..255).
  std::uint8_t hold_margin_ms;
};

// mien's default table (engine/src/visemes.cpp; docs/speech.md says why).
extern const VisemeTable kDefaultVisemes;

using LipValues = std::array<q14_storage, kLipParamCount>;

// t as Q8 ticks, saturated at kMaxLipTick: past it no segment can exist.
constexpr std::int32_t lip_time(Tick t) { return (t > kMaxLipTick ? kMaxLipTick : t) * 256; }

// One phoneme segment, times in Q8 ticks (1/256 tick) so phoneme boundaries
// keep sub-tick precision. Segments of one utterance are contiguous. Speech
// must end before tick kMaxLipTick (23 hours at 100 Hz); movements alone
// may run longer.
struct LipSegment {
  std::int32_t start = 0;  // Q8 ticks
  std::int32_t end = 0;    // Q8 ticks, > start
  Viseme viseme = Viseme::sil;
  bool reduced = false;    // schwa-like: half the dominance
  std::uint16_t utterance = 0;
};

// The blend takes at most this many segments on each side of the one at (or
// next after) the tick: the nearest, those with the largest dominance.
// Speech whose phones average over 39 ms across any 12 in a row never has
// more within the dominance's cut (0.43 s with the default table), so its
// blend is exactly the model's; faster speech leaves out the farthest
// (at espeak-ng's fastest rate, 33 ms phones, those over 0.36 s away, each
// under 2^−10 of its α), and the cost of a tick stays bounded by 25
// segments instead of every segment held (docs/speech.md, docs/performance.md).
inline constexpr std::size_t kLipBlendSide = 12;

// Fixed-capacity store of the segments near the ticks being computed, and
// their evaluation. The engine owns one (its speech channel).
class LipChannel {
 public:
  // Precomputes the per-tick-rate constants and the influence radius.
  // capacity: a power of two. invalid_config for a table value out of range.
  Status configure(const VisemeTable& table, std::uint16_t tick_hz, LipSegment* storage, std::size_t capacity);

  // Segments arrive in time order, each starting at or after the previous
  // one's end; out_of_order / invalid_movement / capacity_exceeded otherwise.
  Status add(const LipSegment& s);

  // Q8 ticks: segments starting at or before head_tick·256 + radius() must be
  // added before the engine evaluates head_tick. At least the rest's reach,
  // so the end of a run within it is always known.
  std::int32_t radius() const { return radius_; }

  // F of every lip parameter at tick t (Q14). Returns false (all 0) when no
  // segment reaches t. needed (optional): bit g set where the segments whose
  // viseme uses lip parameter g (target >= 0.1) hold more than half of the
  // total dominance, rest included: where the blend is driven by a sound
  // that needs g, not by the tails of its neighbours. The engine lets the
  // lips block other channels' muscles only there (docs/engine.md).
  bool evaluate(Tick t, LipValues& out, std::uint8_t* needed = nullptr) const;

  // The speech channel: its movements' curve and the blend, by max (paper-
  // notes §4). out holds all 40 parameters.
  static void apply(const LipValues& lips, q14_storage* out);

  // Forgets segments that can no longer influence ticks >= t.
  void retire(Tick t);
  // Forgets the segments starting before start8 (Q8 ticks): a speech cut.
  // The last run's start moves with it: the dropped speech is not
  // spoken, so the run (and the rest's depth into it) begins at the first
  // segment left, as the walks in rest_depth() would find it.
  void drop_before(std::int32_t start8) {
    while (count_ > 0 && at(0).start < start8) {
      first_ = (first_ + 1) & (capacity_ - 1);
      --count_;
    }
    if (count_ == 0) {
      run_start_ = -1;
    } else if (run_start_ < at(0).start) {
      run_start_ = at(0).start;
      run_opens_silent_ = at(0).viseme == Viseme::sil;
    }
  }

  std::size_t held() const { return count_; }

  // Speech from rest (EngineCore::add_segment): the segments starting at
  // or after start8 (Q8 ticks) have no influence on the ticks before it,
  // so they may be added after ticks within their anticipation are
  // evaluated (those keep the lips they had). -1: no such gate.
  void set_gate(std::int32_t start8) { gate8_ = start8; }
  std::int32_t gate() const { return gate8_; }

 private:
  const LipSegment& at(std::size_t i) const { return storage_[(first_ + i) & (capacity_ - 1)]; }
  // (exp(−θ·τ^c) − 2^−12)⁺ as Q28 for viseme v at distance tau (Q8 ticks),
  // rate one of rate_[v].
  std::uint32_t falloff(std::size_t v, std::int32_t rate, std::int32_t tau) const;
  // D as Q28 (α applied) of one viseme/param at distance tau (Q8 ticks).
  std::uint64_t dominance(std::size_t viseme, std::size_t param, bool before, std::int32_t tau) const;
  // The rest face's D (Q28) at depth d (Q8 ticks) into a run of segments.
  std::uint64_t rest_dominance(std::int64_t depth) const;
  // The index of the first held segment ending after t8 (Q8 ticks); count_ if none.
  std::size_t first_ending_after(std::int64_t t8) const;
  // The same, found from the previous call's answer (here_hint_).
  std::size_t here_at(std::int64_t t8) const;
  // The depth of t8 into the run of contiguous segments around it, i the
  // first segment ending after t8; 0 outside every run, exact below rest_reach_.
  std::int64_t rest_depth(std::int64_t t8, std::size_t i) const;
  // The blend's sums over a window, per lip parameter: D as Q28 with α (up
  // to 2^36 a segment), D·T up to 2^50: 64 bits hold thousands of segments.
  using BlendSums = std::array<std::uint64_t, kLipParamCount>;
  // The first segment of t8's window, here the first ending after t8.
  std::size_t window_first(std::int64_t t8, std::size_t here) const;
  // Segment s's dominance terms at t8 into the sums of D, D·T and the D of
  // the segments whose viseme uses the parameter (none beyond its reach).
  void add_segment(const LipSegment& s, std::int64_t t8, BlendSums& sum_d, BlendSums& sum_dt, BlendSums& sum_need) const;

  const VisemeTable* table_ = nullptr;
  LipSegment* storage_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t first_ = 0;
  std::size_t count_ = 0;
  std::int32_t radius_ = 0;  // Q8 ticks
  std::int32_t last_end_ = 0;
  // The start (Q8 ticks; −1 before any) of the run of contiguous segments
  // that ends at last_end_, and whether it opens with a silence:
  // rest_depth() in that run without a walk. Whatever removes segments
  // from the end must keep these with last_end_.
  std::int32_t run_start_ = -1;
  bool run_opens_silent_ = false;
  std::int32_t gate8_ = -1;  // set_gate(): Q8 ticks
  // The ring position of the last here_at() answer: a hint for the next,
  // which checks it, so any value gives the same blend.
  mutable std::size_t here_hint_ = 0;
  // Per viseme and lip parameter, before (0) / after (1) the apex: for c = 1
  // the exponent of 2 is y = τ·rate >> 8 (τ Q8 ticks, y Q16); for other c,
  // log2(θ·log2 e) as Q16, used with log2 τ.
  std::array<std::array<std::array<std::int32_t, 2>, kLipParamCount>, kVisemeCount> rate_{};
  std::array<std::int32_t, kVisemeCount> half_apex_{};  // Da/2, Q8 ticks
  std::int32_t hold_margin_ = 0;                         // Q8 ticks
  std::int32_t rest_rate_ = 0;                           // like rate_ (c = 1)
  std::int32_t rest_reach_ = 0;                          // Q8 ticks: rest D is 0 at this depth
  // How far from the apex D stays above 0, per viseme (Q8 ticks): the
  // largest over its lip parameters and sides.
  std::array<std::int32_t, kVisemeCount> reach_{};
  std::int32_t window_ = 0;  // Q8 ticks: the largest reach_[v] + half_apex_[v], a segment's influence beyond its extent
  // The lip parameters of a viseme that share a rate on one side of the
  // apex share their falloff: per viseme and side, the distinct rates (as
  // rate_) and which of them each lip parameter takes, so the blend
  // computes one 2^−y per distinct rate (the "don't care" parameters all
  // share one) and then every parameter without a branch.
  // 32 bytes on hosts (28 + padding): the blend indexes it by a shift.
  struct alignas(detail::kSimdLanes ? 32 : 4) SideRates {
    std::array<std::int32_t, kLipParamCount> rate{};
    std::array<std::uint8_t, kLipParamCount> of_param{};  // index into rate
    std::uint8_t count = 0;
    bool linear = false;  // c = 1: y = τ·rate >> 8 (in the struct's padding)
  };
  std::array<std::array<SideRates, 2>, kVisemeCount> side_rates_{};
  // e[k] = falloff() for every rate of sr (c != 1), tau > 0 (Q8 ticks).
  void general_falloffs(std::size_t v, const SideRates& sr, std::int32_t tau, std::uint32_t* e) const;
  // Per viseme and lip parameter: α (Q8), T (Q14), and all ones where the
  // viseme uses the parameter (target >= 0.1), for the "needed" sums.
  // 64-bit lanes where the blend's loop vectorises (hosts); 16 bits on a
  // scalar core, where the 1,800 B of 64-bit terms would not fit the
  // board's RAM (α is 1..65535, T is Q14 in 0..16384, the mask 0 or 1s).
  using Term = std::conditional_t<detail::kSimdLanes, std::uint64_t, std::uint16_t>;
  struct ParamTerms {
    std::array<Term, kLipParamCount> magnitude{};
    std::array<Term, kLipParamCount> target{};
    // All ones where needed, else 0; on hosts one more (unused), for 128
    // bytes a viseme: the blend indexes terms_ by a shift.
    std::array<Term, kLipParamCount + (detail::kSimdLanes ? 1 : 0)> need_mask{};
  };
  std::array<ParamTerms, kVisemeCount> terms_{};
  std::int32_t log2_q8_tick_per_second_ = 0;            // log2(256·hz), Q16
};

// Q8 ticks: the radius() of a LipChannel configured with table at tick_hz,
// for a host that needs it without a channel (the last segment's end plus
// the radius is the first tick with the lips at rest). invalid_config as
// configure() reports it.
Result<std::int32_t> lip_radius(const VisemeTable& table, std::uint16_t tick_hz);

// log2(x) for x >= 1 as Q16 (table + interpolation; error < 2e-5).
std::int32_t log2_q16(std::uint32_t x);
// 2^u for u Q16 in [−16, 14], result Q16 (u > 14 saturates).
std::uint32_t exp2_q16(std::int32_t u_q16);

}  // namespace mien
