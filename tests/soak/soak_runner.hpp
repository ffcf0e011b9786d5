// The soak run: one application engine (firmware::AppEngine) plays a long
// stream of generated script chunks back to back, each made ready the one
// way every command does it (compose::load_for_run: parse, speech,
// automatic signals, generators, rehearsal) and fed just in time
// (firmware::Feeder), while every emitted tick is checked (invariants.hpp),
// the frame ring is drained at random moments and checked for order, the
// heap and the per-tick time are watched. docs/reliability.md, "Soak".
#pragma once
#include <cstdint>
#include <ostream>
#include <string>

namespace mien::soak {

struct SoakOptions {
  std::uint64_t seed = 1;
  double minutes = 60;         // simulated
  int chunk_seconds = 30;
  std::string out_dir = "out/soak";  // chunk scripts and TextGrids; failing chunks stay
  bool espeak = false;         // also espeak-ng text= utterances (not repeatable within one process)
  bool progress = false;       // a line every simulated minute
  std::string replay;          // play this one script (a saved chunk) instead of generating
  double time_ratio_limit = 2.0;     // last tenth's median tick time / first tenth's, at most (0: not checked)
  std::size_t heap_growth_limit = 16 * 1024;  // bytes the heap may grow over the run after warm-up
  // Faults on purpose, so the tests see the heap and time checks fail:
  std::size_t inject_leak_bytes = 0;  // leaked at every chunk
  bool inject_slowdown = false;       // each tick spins longer than the one before
};

// Exit status: 0 all invariants held; 1 a violation (the message names the
// seed, chunk, tick and the chunk file); 2 the options or the replay file
// are bad.
int run_soak(const SoakOptions& options, std::ostream& out, std::ostream& err);

}  // namespace mien::soak
