// A real-time tick thread for `mien serve` (docs/live.md, "Real time"):
// --realtime auto|on|off. Granted, the tick thread runs SCHED_FIFO at
// kTickPriority and the process's memory is locked (mlockall MCL_CURRENT |
// MCL_FUTURE) so the tick path takes no page faults. The session's threads
// (the session, the request reader or network thread, the board output,
// the audio device's) stay SCHED_OTHER at nice kIoNice: ahead of the
// machine's other work, yet never able to take a core from it. Their work
// is the clients' to make (a flood of requests keeps them busy for as long
// as it lasts), so real-time they would starve everything else on the
// machine, and RLIMIT_RTTIME would end serve.
//
// The tick thread blocks each tick (it sleeps to each wake-up and deadline,
// SteadyClock with no spin); the kernel's RT throttling
// (sched_rt_runtime_us, 95% by default) and RLIMIT_RTTIME (kRunawayLimitUs:
// SIGXCPU to a thread that runs that long without blocking) are the guards
// if it ever stops blocking.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>

#include "mien/live/protocol.hpp"

namespace mien::live {

enum class RealtimeMode : std::uint8_t { off, automatic, on };

// "auto", "on", "off".
bool parse_realtime(const std::string& text, RealtimeMode& out);
const char* realtime_name(RealtimeMode mode);

// SCHED_FIFO priorities (1-99): below the kernel's threaded interrupts (50),
// so a board's serial or USB interrupt still preempts the tick thread.
// RLIMIT_RTPRIO (limits.conf rtprio, systemd LimitRTPRIO=) must be at least
// kTickPriority for a user other than root (or CAP_SYS_NICE).
inline constexpr int kTickPriority = 20;
// The session's threads' nice value (−20..19; below 0 needs CAP_SYS_NICE or
// RLIMIT_NICE, limits.conf nice): CFS gives a nice −10 thread about ten
// times the share of a nice 0 one.
inline constexpr int kIoNice = -10;
// A real-time thread that runs 10 s without blocking is a runaway (a tick
// is 10 ms; a session round a few, one clause of a say's synthesis at most
// a second or so for the longest line taken): the kernel sends it SIGXCPU.
inline constexpr std::uint64_t kRunawayLimitUs = 10000000;

// The operating system's calls, a seam so the policy is tested without
// depending on the machine. Each returns "" when done, else why not.
class RealtimeOs {
 public:
  virtual ~RealtimeOs() = default;
  // The calling thread to SCHED_FIFO at priority (0: back to SCHED_OTHER).
  // Threads it starts afterwards inherit it.
  virtual std::string set_fifo(int priority) = 0;
  // The calling thread's nice value (Linux: per thread); threads it starts
  // afterwards inherit it.
  virtual std::string set_nice(int nice) = 0;
  // mlockall(MCL_CURRENT | MCL_FUTURE), refused when RLIMIT_MEMLOCK would
  // make later allocations fail (a limit other than unlimited, no CAP_IPC_LOCK).
  virtual std::string lock_memory() = 0;
  // RLIMIT_RTTIME to kRunawayLimitUs (a guard: "" or why not; never refused as a whole).
  virtual std::string limit_runaway() = 0;
};
RealtimeOs& system_realtime();

// What the OS granted the session: the state event's and summary's "realtime".
struct RealtimeState {
  RealtimeMode mode = RealtimeMode::off;
  bool fifo = false;    // the tick thread SCHED_FIFO at kTickPriority
  bool niced = false;   // the session's threads at nice kIoNice
  bool locked = false;  // memory locked
  std::string note;     // auto: what the OS refused, and why
};

// Applies mode on the calling thread (the session's, before it starts any
// other): on --realtime auto a refusal is one note on err and the session
// runs without it; on --realtime on it is an error on err and false (exit 2).
bool start_realtime(RealtimeMode mode, RealtimeOs& os, RealtimeState& out, std::ostream& err);

// The tick thread's own, at its start: "" or why not (a note then).
std::string enter_tick_thread(const RealtimeState& state, RealtimeOs& os);

Json realtime_json(const RealtimeState& state);

}  // namespace mien::live
