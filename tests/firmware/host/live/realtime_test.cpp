// --realtime (firmware/host/live realtime.hpp) through a fake of the OS's
// calls, so neither the machine's permissions nor its speed matter: auto
// refused runs with one note (and says so in the state event), on refused
// is exit 2 naming the option and what to do, granted puts the tick thread
// at kTickPriority and leaves the session's threads SCHED_OTHER at nice
// kIoNice, off asks nothing of the OS.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "mien/live/protocol.hpp"
#include "mien/live/realtime.hpp"
#include "mien/live/serve.hpp"

namespace mien::live {
namespace {

// Grants or refuses; records the priorities asked for (any thread).
class FakeOs final : public RealtimeOs {
 public:
  explicit FakeOs(bool grant) : grant_(grant) {}
  std::string set_fifo(int priority) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    asked_.push_back(priority);
    return grant_ || priority == 0 ? std::string() : "SCHED_FIFO priority " + std::to_string(priority) + ": refused";
  }
  std::string set_nice(int nice) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    nices_.push_back(nice);
    return grant_ || nice >= 0 ? std::string() : "nice " + std::to_string(nice) + ": refused";
  }
  std::string lock_memory() override {
    ++locks;
    return grant_ ? std::string() : "memory not locked: refused";
  }
  std::string limit_runaway() override {
    ++runaway_limits;
    return {};
  }
  std::vector<int> asked() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return asked_;
  }
  std::vector<int> nices() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return nices_;
  }
  int locks = 0;
  int runaway_limits = 0;

 private:
  bool grant_;
  mutable std::mutex mutex_;
  std::vector<int> asked_;
  std::vector<int> nices_;
};

TEST(Realtime, AutoRefusedRunsWithOneNote) {
  FakeOs os(false);
  RealtimeState s;
  std::ostringstream err;
  EXPECT_TRUE(start_realtime(RealtimeMode::automatic, os, s, err));
  EXPECT_FALSE(s.fifo);
  EXPECT_FALSE(s.locked);
  EXPECT_EQ(os.runaway_limits, 0);
  const std::string e = err.str();
  EXPECT_EQ(e.rfind("mien serve: note: not real-time: SCHED_FIFO priority 20: refused; memory not locked: refused", 0), 0U) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  const Json j = realtime_json(s);
  EXPECT_EQ(j["mode"], "auto");
  EXPECT_EQ(j["scheduling"], "SCHED_OTHER");
  EXPECT_EQ(j["tick_priority"], 0);
  EXPECT_EQ(j["session_nice"], 0);  // refused too
  EXPECT_EQ(j["memory_locked"], false);
  EXPECT_EQ(j["note"], s.note);
}

TEST(Realtime, OnRefusedIsAnErrorNamingTheOptionAndWhatToDo) {
  FakeOs os(false);
  RealtimeState s;
  std::ostringstream err;
  EXPECT_FALSE(start_realtime(RealtimeMode::on, os, s, err));
  const std::string e = err.str();
  EXPECT_EQ(e.rfind("mien: error: --realtime on: ", 0), 0U) << e;
  for (const char* what : {"root", "rtprio 20", "LimitRTPRIO", "CAP_SYS_NICE", "--realtime auto"})
    EXPECT_NE(e.find(what), std::string::npos) << what << " in " << e;
}

TEST(Realtime, GrantedLeavesTheSessionThreadsOffRealTime) {
  FakeOs os(true);
  RealtimeState s;
  std::ostringstream err;
  EXPECT_TRUE(start_realtime(RealtimeMode::on, os, s, err));
  EXPECT_EQ(err.str(), "");
  EXPECT_TRUE(s.fifo);
  EXPECT_TRUE(s.locked);
  EXPECT_EQ(os.runaway_limits, 1);
  // The tick thread's priority probed, then dropped: a flood of requests
  // keeps the session's threads busy, and real-time they would starve the
  // machine. They run ahead of its other work at nice kIoNice.
  EXPECT_EQ(os.asked(), (std::vector<int>{kTickPriority, 0}));
  EXPECT_EQ(os.nices(), (std::vector<int>{kIoNice}));
  EXPECT_TRUE(s.niced);
  EXPECT_LT(kIoNice, 0);
  EXPECT_EQ(enter_tick_thread(s, os), "");
  const Json j = realtime_json(s);
  EXPECT_EQ(j["scheduling"], "SCHED_FIFO");
  EXPECT_EQ(j["tick_priority"], kTickPriority);
  EXPECT_EQ(j["session_nice"], kIoNice);
  EXPECT_FALSE(j.contains("note"));
}

TEST(Realtime, OffAsksNothing) {
  FakeOs os(true);
  RealtimeState s;
  std::ostringstream err;
  EXPECT_TRUE(start_realtime(RealtimeMode::off, os, s, err));
  EXPECT_TRUE(os.asked().empty());
  EXPECT_TRUE(os.nices().empty());
  EXPECT_EQ(os.locks, 0);
  EXPECT_EQ(enter_tick_thread(s, os), "");
  EXPECT_TRUE(os.asked().empty());
}

// A live session over a pipe: a state request, then the input's end.
struct Served {
  int status = -1;
  std::string err;
  std::vector<Json> events;
};

Served serve_state(RealtimeMode mode, RealtimeOs& os) {
  ServeOptions o;
  o.session.engine = EngineConfig::at_rate(100);
  o.session.idle_life = false;
  o.audio = false;
  o.realtime = mode;
  o.realtime_os = &os;
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const std::string line = "{\"type\":\"state\",\"id\":1}\n";
  EXPECT_EQ(::write(fds[1], line.data(), line.size()), static_cast<ssize_t>(line.size()));
  ::close(fds[1]);
  std::FILE* out = std::tmpfile();
  std::ostringstream err;
  Served r;
  r.status = serve_live(o, fds[0], out, err);
  ::close(fds[0]);
  std::rewind(out);
  char buffer[65536];
  while (std::fgets(buffer, sizeof buffer, out) != nullptr) r.events.push_back(Json::parse(buffer));
  std::fclose(out);
  r.err = err.str();
  return r;
}

const Json* state_event(const Served& r) {
  for (const Json& e : r.events)
    if (e.value("event", "") == "state") return &e;
  return nullptr;
}

TEST(Realtime, ServeGrantedRunsTheTickThreadAtItsPriority) {
  FakeOs os(true);
  const Served r = serve_state(RealtimeMode::automatic, os);
  EXPECT_EQ(r.status, 0) << r.err;
  // The probe, dropped on the session thread, then the tick thread's own.
  EXPECT_EQ(os.asked(), (std::vector<int>{kTickPriority, 0, kTickPriority}));
  const Json* s = state_event(r);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ((*s)["realtime"]["scheduling"], "SCHED_FIFO");
  EXPECT_EQ((*s)["realtime"]["memory_locked"], true);
  EXPECT_EQ(r.err.find("note"), std::string::npos) << r.err;
}

TEST(Realtime, ServeAutoRefusedSaysSoInTheStateAndTheSummary) {
  FakeOs os(false);
  const Served r = serve_state(RealtimeMode::automatic, os);
  EXPECT_EQ(r.status, 0) << r.err;
  const Json* s = state_event(r);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ((*s)["realtime"]["scheduling"], "SCHED_OTHER");
  EXPECT_EQ((*s)["realtime"]["note"], "SCHED_FIFO priority 20: refused; memory not locked: refused");
  EXPECT_NE(r.err.find("\"realtime\":{"), std::string::npos) << r.err;  // the summary's
  EXPECT_EQ(os.asked(), (std::vector<int>{kTickPriority}));             // nothing more asked once refused
}

TEST(Realtime, ServeOnRefusedExitsTwoBeforeAnyEvent) {
  FakeOs os(false);
  const Served r = serve_state(RealtimeMode::on, os);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.events.empty());
  EXPECT_EQ(r.err.rfind("mien: error: --realtime on: ", 0), 0U) << r.err;
}

}  // namespace
}  // namespace mien::live
