// What serve.cpp (the live runners) and serve_replay.cpp (the replay)
// share: the engine type, the session's files, the event outlet to a FILE
// and the subscriptions (not part of the live library's interface).
#pragma once
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "mien/firmware/app_engine.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/live/frame_stream.hpp"
#include "mien/live/net.hpp"
#include "mien/live/serve.hpp"
#include "mien/live/session.hpp"

namespace mien::live::detail {

// The application's engine with a ring of 2 frames. The tick thread
// (run_just_in_time) computes each frame a budget before its deadline, so
// a request waits for the Dmin− lookahead (when it needs it) and the next
// frame not yet computed, not for a ring of frames (docs/live.md,
// "Latency"); the ring only lets a budget of up to 2 periods (a loaded
// machine) compute a frame before the one before it is shown. Frames are
// the same whatever the ring's size and the budget. run_paced, which
// produced as far ahead as the ring let it, cost R = 2 ticks on every
// request; with a ring of 1 it counted 4,446 of 4,568 frames late
// (scripts/bench-serve -n 300 --kind look at load 12).
constexpr std::size_t kLiveFrameRing = 2;  // frames the tick thread may hold computed ahead of the output
using LiveEngine = Engine<kDefaultSlotsPerChannel, firmware::kAppLookaheadCapacity, kLiveFrameRing, firmware::kAppSegmentCapacity>;

// Events to a FILE (stdout), one line each, flushed.
class FileOutlet final : public Outlet {
 public:
  explicit FileOutlet(std::FILE* out) : out_(out) {}
  void send(std::uint32_t, const std::string& line) override {
    std::fwrite(line.data(), 1, line.size(), out_);
    std::fflush(out_);
  }

 private:
  std::FILE* out_;
};

// The subscriptions, one a client (a new subscribe replaces its last).
class Subscribers {
 public:
  void set(std::uint32_t client, const Json& id, int rate, bool arkit) {
    if (rate == 0) subs_.erase(client);
    else subs_[client] = {id, rate, arkit};
  }
  void drop(std::uint32_t client) { subs_.erase(client); }
  bool any() const { return !subs_.empty(); }
  void forward(const Frame& f, int tick_hz, Outlet& out) const {
    for (const auto& [client, s] : subs_)
      if (frame_due(f.tick, s.rate, tick_hz)) out.send(client, event_line(frame_event(f, tick_hz, s.arkit, s.id)));
  }

 private:
  struct Sub {
    Json id;
    int rate;
    bool arkit;
  };
  std::map<std::uint32_t, Sub> subs_;
};

// The session's files: --frames (a CSV of every frame shown) and --record
// (every request line with its tick, the idle life's plans, the end).
struct Files {
  std::FILE* frames = nullptr;
  std::unique_ptr<hal::CsvFrameSink> csv;
  std::ofstream record;
  ~Files() {
    if (frames != nullptr) std::fclose(frames);
  }
  Files() = default;
  Files(const Files&) = delete;
  Files& operator=(const Files&) = delete;
  bool open(const ServeOptions& o, std::ostream& err);
  void record_line(Tick t, std::optional<Tick> shown, const std::string& line);
  void record_idle(Tick t);
  void record_clause(Tick t);  // a say's later clause placed (Session::next_clause)
};

// The lip window's radius in the engine's lip time (Session's lip_radius).
std::int32_t lip_radius(const EngineCore& e);

// The session's view of the engine's capacity (SessionOptions).
SessionOptions with_engine(SessionOptions o, const EngineCore& e);

}  // namespace mien::live::detail
