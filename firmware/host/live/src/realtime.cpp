#include "mien/live/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

namespace mien::live {

bool parse_realtime(const std::string& text, RealtimeMode& out) {
  if (text == "auto") out = RealtimeMode::automatic;
  else if (text == "on") out = RealtimeMode::on;
  else if (text == "off") out = RealtimeMode::off;
  else return false;
  return true;
}

const char* realtime_name(RealtimeMode mode) {
  switch (mode) {
    case RealtimeMode::automatic: return "auto";
    case RealtimeMode::on: return "on";
    case RealtimeMode::off: break;
  }
  return "off";
}

namespace {

std::string limit_text(int resource, const char* unit) {
  rlimit l{};
  if (::getrlimit(resource, &l) != 0) return "unknown";
  if (l.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(l.rlim_cur) + unit;
}

// Whether the effective capabilities hold CAP_IPC_LOCK (bit 14 of CapEff):
// root's, or one granted (systemd AmbientCapabilities=CAP_IPC_LOCK).
bool can_lock_past_limit() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("CapEff:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> 14 & 1U) != 0;
  return false;
}

class SystemRealtime final : public RealtimeOs {
 public:
  std::string set_fifo(int priority) override {
    sched_param p{};
    p.sched_priority = priority;
    const int e = ::pthread_setschedparam(::pthread_self(), priority > 0 ? SCHED_FIFO : SCHED_OTHER, &p);
    if (e == 0) return {};
    return "SCHED_FIFO priority " + std::to_string(priority) + ": " + std::strerror(e) + " (RLIMIT_RTPRIO " +
           limit_text(RLIMIT_RTPRIO, "") + ")";
  }
  std::string set_nice(int nice) override {
    if (::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), nice) == 0) return {};
    return "nice " + std::to_string(nice) + ": " + std::strerror(errno) + " (RLIMIT_NICE " + limit_text(RLIMIT_NICE, "") +
           ")";
  }
  std::string lock_memory() override {
    rlimit l{};
    if (::getrlimit(RLIMIT_MEMLOCK, &l) == 0 && l.rlim_cur != RLIM_INFINITY && !can_lock_past_limit())
      return "memory not locked: RLIMIT_MEMLOCK " + std::to_string(l.rlim_cur / 1024) +
             " KiB (locked, later allocations past it would fail: memlock unlimited is needed)";
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
    return std::string("memory not locked: mlockall: ") + std::strerror(errno);
  }
  std::string limit_runaway() override {
    rlimit l{};
    if (::getrlimit(RLIMIT_RTTIME, &l) != 0) return std::strerror(errno);
    l.rlim_cur = l.rlim_max == RLIM_INFINITY || l.rlim_max > kRunawayLimitUs ? kRunawayLimitUs : l.rlim_max;
    return ::setrlimit(RLIMIT_RTTIME, &l) == 0 ? std::string() : std::strerror(errno);
  }
};

}  // namespace

RealtimeOs& system_realtime() {
  static SystemRealtime os;
  return os;
}

bool start_realtime(RealtimeMode mode, RealtimeOs& os, RealtimeState& out, std::ostream& err) {
  out = RealtimeState{};
  out.mode = mode;
  if (mode == RealtimeMode::off) return true;
  const std::string memory = os.lock_memory();
  out.locked = memory.empty();
  // The tick thread's priority probed on this thread, then dropped (always
  // allowed): granted once, the tick thread may take it again itself.
  std::string scheduling = os.set_fifo(kTickPriority);
  out.fifo = scheduling.empty();
  if (out.fifo) (void)os.set_fifo(0);
  out.niced = os.set_nice(kIoNice).empty();  // a refusal leaves nice 0: only the state says so
  if (out.fifo) (void)os.limit_runaway();  // a guard: without it the kernel's RT throttling still holds
  out.note = scheduling.empty() ? memory : memory.empty() ? scheduling : scheduling + "; " + memory;
  if (out.note.empty()) return true;
  if (mode == RealtimeMode::on) {
    err << "mien: error: --realtime on: " << out.note
        << ": run as root, or give the user rtprio " << kTickPriority
        << " and memlock unlimited (limits.conf; systemd LimitRTPRIO=, LimitMEMLOCK=infinity) or CAP_SYS_NICE and "
           "CAP_IPC_LOCK, or use --realtime auto to run without (docs/live.md, \"Real time\")\n";
    return false;
  }
  err << "mien serve: note: not real-time: " << out.note << " (--realtime auto runs without it; docs/live.md, \"Real time\")\n";
  return true;
}

std::string enter_tick_thread(const RealtimeState& state, RealtimeOs& os) {
  return state.fifo ? os.set_fifo(kTickPriority) : std::string();
}

Json realtime_json(const RealtimeState& state) {
  Json j = {{"mode", realtime_name(state.mode)},
            {"scheduling", state.fifo ? "SCHED_FIFO" : "SCHED_OTHER"},
            {"tick_priority", state.fifo ? kTickPriority : 0},
            {"session_nice", state.niced ? kIoNice : 0},
            {"memory_locked", state.locked}};
  if (!state.note.empty()) j["note"] = state.note;
  return j;
}

}  // namespace mien::live
