#include "mien/live/serve.hpp"

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/hal/steady_clock.hpp"
#include "mien/live/line_reader.hpp"

namespace mien::live {
namespace {

using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;

// The application's engine with a ring of 4 frames: run_paced produces
// only that far ahead of the output, so a request waits for the Dmin−
// lookahead and 4 ticks, not 16 (docs/live.md, "Latency"). Frames are the
// same whatever the ring's size.
using LiveEngine = Engine<kDefaultSlotsPerChannel, firmware::kAppLookaheadCapacity, 4, firmware::kAppSegmentCapacity>;

// Ticks between the head the session reads and the first tick it may
// place a request at: the hand-over through the queue (20 ms, at least 2).
Tick hand_over_ticks(std::uint16_t hz) { return std::max<Tick>(2, hz / 50); }

// The output stage of a headless session: publishes the tick shown, writes
// frames to a CSV when asked, and ends run_paced when the session stops.
class LiveSink final : public hal::FrameSink {
 public:
  explicit LiveSink(hal::CsvFrameSink* csv) : csv_(csv) {}
  // The frame of stop_at is the last one written (stop_after).
  bool write(const Frame& f) override {
    const Tick stop = stop_at_.load(std::memory_order_acquire);
    if (f.tick > stop) return false;
    if (csv_ != nullptr && !csv_->write(f)) return false;
    shown_.store(f.tick, std::memory_order_release);
    return f.tick < stop;
  }
  Tick shown() const { return shown_.load(std::memory_order_acquire); }
  void stop_after(Tick t) { stop_at_.store(t, std::memory_order_release); }

 private:
  hal::CsvFrameSink* csv_;
  std::atomic<Tick> shown_{-1};
  std::atomic<Tick> stop_at_{kMaxMovementEndTick};
};

class Output {
 public:
  explicit Output(std::FILE* out) : out_(out) {}
  void operator()(const Json& e) {
    const std::string line = event_line(e);
    std::fwrite(line.data(), 1, line.size(), out_);
    std::fflush(out_);
  }

 private:
  std::FILE* out_;
};

struct Files {
  std::FILE* frames = nullptr;
  std::unique_ptr<hal::CsvFrameSink> csv;
  std::ofstream record;
  ~Files() {
    if (frames != nullptr) std::fclose(frames);
  }
  bool open(const ServeOptions& o, std::ostream& err) {
    if (!o.frames.empty()) {
      frames = std::fopen(o.frames.c_str(), "w");
      if (frames == nullptr) {
        err << "mien: cannot write " << o.frames << "\n";
        return false;
      }
      csv = std::make_unique<hal::CsvFrameSink>(frames, o.session.engine.tick_hz);
      if (!csv->write_header()) return false;
    }
    if (!o.record.empty()) {
      record.open(o.record);
      if (!record) {
        err << "mien: cannot write " << o.record << "\n";
        return false;
      }
    }
    return true;
  }
  void record_line(Tick t, const std::string& line) {
    if (!record.is_open()) return;
    Json r = {{"tick", t}, {"line", line}};
    record << r.dump(-1, ' ', false, Json::error_handler_t::replace) << '\n';
  }
};

std::int32_t lip_radius(const EngineCore& e) {
  return static_cast<std::int32_t>(e.lip_horizon() - static_cast<std::int64_t>(lip_time(e.next_head_tick())));
}

void add_pace(Json& e, const firmware::PaceStats& p) {
  e["pace"] = {{"ticks", p.ticks},           {"deadline_misses", p.deadline_misses},
               {"repeated_frames", p.repeated_frames}, {"late_frames", p.late_frames},
               {"dropped_frames", p.dropped_frames},   {"worst_lateness_us", p.worst_lateness_us},
               {"worst_step_us", p.worst_step_us}};
}

}  // namespace

int serve_live(const ServeOptions& options, int in_fd, std::FILE* out, std::ostream& err) {
  Files files;
  if (!files.open(options, err)) return kExitFailure;
  auto engine = std::make_unique<LiveEngine>();
  if (!ok(engine->configure(options.session.engine))) {
    err << "mien: error: the engine refused the session's configuration\n";
    return kExitBadInput;
  }
  auto source = std::make_unique<firmware::LivePlanSource>(*engine);
  LiveSink sink(files.csv.get());
  hal::SteadyClock clock;
  firmware::PacedResult result;
  std::thread ticker([&] { result = firmware::run_paced(*engine, *source, kMaxMovementEndTick - 1, sink, clock); });
  while (sink.shown() < 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // primed: head() is live

  Output emit(out);
  Session session(options.session, lip_radius(*engine), *source, emit);
  session.set_record([&](Tick t, const std::string& line) { files.record_line(t, line); });
  session.set_state([&](Json& e) {
    e["head"] = source->head();
    e["lookahead_ticks"] = engine->lookahead_ticks();
  });
  const Tick margin = hand_over_ticks(options.session.engine.tick_hz);
  const Session::NowFn now = [&] { return source->head() + margin; };
  LineReader reader(kMaxRequestBytes);
  bool open = true;
  while (open || !session.idle()) {
    if (open) {
      pollfd p{in_fd, POLLIN, 0};
      if (::poll(&p, 1, 2) > 0) {
        char buffer[65536];
        const ssize_t n = ::read(in_fd, buffer, sizeof buffer);
        if (n <= 0) open = false;
        else reader.feed(buffer, static_cast<std::size_t>(n));
        if (!open) reader.finish();
      }
      session.shown(sink.shown());
      for (LineReader::Line l; reader.next(l);) {
        if (!l.error.empty()) session.refuse_line(l.error);
        else if (!l.text.empty()) session.handle_line(l.text, now);
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    session.pump();
    session.shown(sink.shown());
  }
  const Tick end = sink.shown() + 2;  // ahead of the tick being written now
  sink.stop_after(end);
  ticker.join();
  if (files.record.is_open()) files.record << Json{{"end", end}}.dump() << '\n';
  Json summary = {{"requests", session.requests()}, {"ticks", end + 1}};
  add_pace(summary, result.pace);
  const firmware::LiveCounters c = source->counters();
  summary["late_movements"] = c.late_movements;
  summary["late_segments"] = c.late_segments;
  summary["refused_items"] = c.refused;
  err << "mien serve: " << summary.dump() << "\n";
  return kExitOk;
}

int serve_replay(const ServeOptions& options, const std::string& path, std::FILE* out, std::ostream& err) {
  std::ifstream in(path);
  if (!in) {
    err << path << ":1:1: error: cannot read the recorded session\n";
    return kExitBadInput;
  }
  Files files;
  if (!files.open(options, err)) return kExitFailure;
  auto engine = std::make_unique<LiveEngine>();
  if (!ok(engine->configure(options.session.engine))) return kExitBadInput;
  auto source = std::make_unique<firmware::LivePlanSource>(*engine);
  hal::HashFrameSink hash;
  hal::FrameSink& sink = files.csv ? static_cast<hal::FrameSink&>(*files.csv) : hash;
  Output emit(out);
  Session session(options.session, lip_radius(*engine), *source, emit);
  // Steps until the engine's head is at `head` (nothing emitted past what
  // that leaves), pumping the session's items in on the way.
  const auto advance = [&](Tick last_frame) {
    while (engine->next_emit_tick() <= last_frame) {
      session.pump();
      const Tick to = std::max<Tick>(engine->next_emit_tick(), 0);  // one frame at a time: events as they show
      const firmware::RunResult r = firmware::run_to_end(*engine, *source, to, sink);
      if (!ok(r.status) || r.sink_failed) {
        err << "mien: internal error: the engine refused an item of the live source (" << status_name(r.status)
            << (r.failed_on_segment ? ", a segment" : ", a movement") << ")\n";
        return false;
      }
      session.shown(engine->next_emit_tick() - 1);
    }
    return true;
  };
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    Json r = Json::parse(text, nullptr, false);
    if (r.is_discarded() || !r.is_object() || !(r.contains("line") || r.contains("end"))) {
      err << path << ":" << line << ":1: error: not a line of a recorded session ({\"tick\": N, \"line\": ...})\n";
      return kExitBadInput;
    }
    if (r.contains("end")) {
      if (!advance(r["end"].get<Tick>())) return kExitFailure;
      break;
    }
    if (!r["line"].is_string() || !r.value("tick", Json()).is_number_integer()) {
      err << path << ":" << line << ":1: error: a recorded request needs \"tick\" (a whole number) and \"line\" (a string)\n";
      return kExitBadInput;
    }
    const Tick t = r["tick"].get<Tick>();
    if (!advance(t - engine->lookahead_ticks() - 1)) return kExitFailure;
    session.handle_line(r["line"].get<std::string>(), [t] { return t; });
  }
  while (!session.idle())
    if (!advance(engine->next_emit_tick())) return kExitFailure;
  if (!files.csv) emit(Json{{"event", "frames"}, {"hash", hal::format_hash(hash.value())}});
  return kExitOk;
}

}  // namespace mien::live
