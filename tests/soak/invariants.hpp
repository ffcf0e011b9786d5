// The invariants the soak test checks on every emitted tick
// (docs/reliability.md, "Soak"):
//
//  * range: every channel value and every frame value in its documented
//    range (muscles [0, 1], eyes and head [−1, 1]; paper-notes §1);
//  * blocks: a parameter the resolver blocks in a channel is 0 there
//    (paper-notes §5: aF = 0 if blocked), and every parameter a higher
//    channel's own curve activates (|F| > ε) blocks its conflicting
//    parameters below (checked independently of the engine's masks, except
//    for the speech channel's lip blend, which activates only where the
//    sounds that use it drive it: docs/engine.md);
//  * the frame is the resolved channels' max (for signed parameters the
//    largest positive plus the most negative value: docs/engine.md);
//  * concatenation continuous: no parameter of a channel, nor of the frame,
//    steps further in one tick than the curves under way allow (the bound
//    below);
//  * lips continuous: the lip parameters of the frame step at most 0.2 a
//    tick at 100 Hz (tests/firmware/host/compose/corrections_test.cpp's bound).
//
// The step bound. Every curve of paper-notes §2–§3 is a piece of 2^(x/D)
// (scaled, shifted, or mirrored) over x in [0, D] ticks: the onset
// PV·φ+(x, Do), the release PV·φ−(x, Dr), the overlap's rise h + φ+(x, Do2)
// (up to PV) and fall PV + φ−(x + x0, Dr1), and the release from c of the
// case the paper leaves open. The largest one-tick change of 2^(x/D) − 1
// over x in [0, D] is its last, 2 − 2^(1 − 1/D) = 2·(1 − 2^(−1/D)) =: u(D)
// (< 2·ln2/D). A muscle's rise or fall spans at most 1 (|PV − h| <= 1), so
// it moves at most u(D) a tick; a signed parameter's spans up to 2, and
// 2^(x/D) then runs up to 3 = 1 + |PV − h|: at most (3/2)·u(D). D is the
// smallest onset or offset among the channel's movements under way at the
// tick or just behind it (a fall follows the previous movement's Dr, which
// may outlast that movement by up to Dr; D = 0 is a step: unbounded).
// The resolver's Ψ← = φ+(·, Dmin+) and Ψ→ = φ−(·, Dmin−) are the same
// curves, so a conflicting parameter may also move u(min(Dmin+, Dmin−)) a
// tick (the block itself lands where Ψ→ has reached 0, so a block adds no
// step). The speech channel's lip parameters follow the dominance blend:
// 0.2 a tick. aF = min(F, Ψ←, Ψ→) and the frame's max of such curves move
// no faster than the fastest of them, so the frame's bound for p is the
// largest of the channels' bounds (for a signed parameter, the largest
// positive channel's plus the largest negative channel's: the frame is
// their sum). Tolerance: 4 Q14 steps plus 2 % for the
// fixed-point tables (docs/engine.md gives their error bounds).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mien/engine/engine.hpp"
#include "tick_recorder.hpp"

namespace mien::soak {

enum class ParamClass : std::uint8_t { lips, eyelids, muscles, eyes, head };
inline constexpr std::size_t kParamClassCount = 5;
extern const char* const kParamClassNames[kParamClassCount];
ParamClass class_of(std::size_t p);

struct Violation {
  Tick tick = 0;
  std::string what;
};

struct StepStats {
  double max_step = 0;   // largest one-tick change of the frame seen (fraction of the unit range)
  double max_ratio = 0;  // largest change / its bound
  Tick at = 0;           // where max_ratio was seen
};

// u(D) = 2·(1 − 2^(−1/D)): the largest one-tick step of a unit φ± over D ticks (D = 0: 2, a jump).
double unit_step(Tick d);

// The lip continuity bound: 0.2 of the range a tick at 100 Hz.
inline constexpr double kLipStepPerTick = 0.2;

class InvariantChecker {
 public:
  explicit InvariantChecker(const EngineConfig& config);

  // A movement the engine admitted (absolute ticks); before its first tick is emitted.
  void on_movement(const MovementSpec& m);

  // Checks one emitted tick (after the one before it); false if it broke an
  // invariant (violations() says which; the first 32 are kept).
  bool check(const TickRecord& r);

  std::uint64_t checks() const { return checks_; }
  const std::vector<Violation>& violations() const { return violations_; }
  std::uint64_t violation_count() const { return violation_count_; }
  const std::array<StepStats, kParamClassCount>& steps() const { return steps_; }

 private:
  struct Live {
    Tick start, until;  // the ticks whose step it may drive: (start, end + max(Do, Dr)]
    double unit;        // u(min(Do, Dr))
  };
  static constexpr std::size_t kLivePerChannel = 32;

  void fail(Tick k, std::string what);
  double channel_unit(std::size_t c, Tick k);
  void check_ranges(const TickRecord& r);
  void check_blocks(const TickRecord& r);
  void check_frame_combination(const TickRecord& r);
  void check_steps(const TickRecord& r);

  EngineConfig config_;
  std::uint64_t conflicts_[kParamCount]{};
  std::uint64_t lip_mask_ = 0;
  std::array<double, kParamCount> psi_unit_{};  // u(min(Dmin+, Dmin−)) for conflicting parameters, else 0
  std::array<std::array<Live, kLivePerChannel>, kChannelCount> live_{};
  std::array<std::size_t, kChannelCount> live_first_{}, live_count_{};
  bool have_previous_ = false;
  TickRecord previous_{};
  std::array<StepStats, kParamClassCount> steps_{};
  std::uint64_t checks_ = 0;
  std::uint64_t violation_count_ = 0;
  std::vector<Violation> violations_;
};

}  // namespace mien::soak
