#include "mien/live/serve.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/hal/steady_clock.hpp"
#include "mien/live/board_output.hpp"
#include "mien/live/frame_stream.hpp"
#include "mien/live/line_reader.hpp"
#include "mien/live/net.hpp"
#include "mien/live/speech_audio.hpp"

namespace mien::live {
namespace {

using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;

// The application's engine with a ring of 4 frames: run_paced produces
// only that far ahead of the output, so a request waits for the Dmin−
// lookahead and 4 ticks, not 16 (docs/live.md, "Latency"). Frames are the
// same whatever the ring's size.
constexpr std::size_t kLiveFrameRing = 4;  // frames run_paced produces ahead of the output
using LiveEngine = Engine<kDefaultSlotsPerChannel, firmware::kAppLookaheadCapacity, kLiveFrameRing, firmware::kAppSegmentCapacity>;

// Ticks between the head the session reads and the first tick it may
// place a request at: the hand-over through the queue (20 ms, at least 2).
Tick hand_over_ticks(std::uint16_t hz) { return std::max<Tick>(2, hz / 50); }

// Where the session places what it queues (its `now`), robust to a starved
// tick thread and a starved session thread. The head the source publishes
// is stale while the tick thread is descheduled, and run_paced then catches
// up in a burst; the head can never get beyond the output tick the clock
// has reached plus the lookahead and the frame ring, so placing at the
// greater of the two is never late for the tick side. The margin covers the
// session's own hand-over (from placing to the source's store): 2 ticks,
// plus the longest recent gap between two rounds of the session loop (a
// descheduled session thread; decaying, at most the lookahead); never
// earlier than the tick placed last. Only
// the tick placed is recorded, so a replay is exact whatever the margin was.
class Placement {
 public:
  Placement(const firmware::LivePlanSource& source, std::uint16_t hz, Tick ahead)
      : source_(&source), hz_(hz), ahead_(ahead), start_(Steady::now()), last_(start_) {}
  // Never earlier than the last: a margin that shrinks again must not
  // place a request before the one placed just before it.
  Tick now() {
    placed_ = std::max(placed_, std::max(source_->head(), clock_head()) + margin());
    return placed_;
  }
  // Each round of the session loop.
  void round() {
    const auto t = Steady::now();
    const auto gap = t - last_;
    worst_ = std::max(worst_ > gap / 10 ? worst_ - gap / 10 : Steady::duration::zero(), gap);
    last_ = t;
  }
  Tick margin() const { return hand_over_ticks(hz_) + std::min(ahead_, ticks(worst_)); }
  // The tick the pacer is due to show now (frame 0 at start_).
  Tick shown() const { return ticks(Steady::now() - start_); }

 private:
  using Steady = std::chrono::steady_clock;
  Tick ticks(Steady::duration d) const {
    return static_cast<Tick>(std::chrono::duration_cast<std::chrono::microseconds>(d).count() * hz_ / 1000000);
  }
  // The output tick the pacer is due at (frame 0 was shown at start_), plus
  // the lookahead and the ring the producer may run ahead of it.
  Tick clock_head() const { return shown() + ahead_; }
  const firmware::LivePlanSource* source_;
  std::uint16_t hz_;
  Tick ahead_;
  Steady::time_point start_, last_;
  // The longest round seen, decaying by a tenth of the time since: the
  // placement then still moves forward (0.9 tick a tick) as it shrinks.
  Steady::duration worst_{};
  Tick placed_ = 0;
};

// The output stage of a headless session: publishes the tick shown, writes
// frames to a CSV when asked, hands frames to the session thread for its
// subscribers (a lock-free ring; full: dropped and counted, never waited
// for), and ends run_paced when the session stops.
class LiveSink final : public hal::FrameSink {
 public:
  LiveSink(hal::CsvFrameSink* csv, BoardOutput* board) : csv_(csv), board_(board) {}
  // The frame of stop_at is the last one written (stop_after).
  bool write(const Frame& f) override {
    const Tick stop = stop_at_.load(std::memory_order_acquire);
    if (f.tick > stop) return false;
    if (f.tick == 0 && offered_ < 0) start_ns_.store(steady_ns(), std::memory_order_release);  // not a repeat
    if (csv_ != nullptr && !csv_->write(f)) return false;
    if (board_ != nullptr && f.tick > offered_) board_->offer(f);  // a frame repeated (the producer late) once
    offered_ = std::max(offered_, f.tick);
    if (tap_.load(std::memory_order_acquire) && !frames_.push(f)) dropped_.fetch_add(1, std::memory_order_relaxed);
    shown_.store(f.tick, std::memory_order_release);
    return f.tick < stop;
  }
  Tick shown() const { return shown_.load(std::memory_order_acquire); }
  // The output tick shown now, fractional: run_paced writes tick k at
  // k / hz s after tick 0 (the audio's clock, speech_audio.hpp).
  double tick_now(int hz) const {
    return static_cast<double>(steady_ns() - start_ns_.load(std::memory_order_acquire)) * hz / 1e9;
  }
  void stop_after(Tick t) { stop_at_.store(t, std::memory_order_release); }
  // Session side.
  void tap(bool on) { tap_.store(on, std::memory_order_release); }
  bool next_frame(Frame& f) { return !frames_.empty() && frames_.pop(f); }
  std::uint64_t dropped_frames() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  static std::int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  hal::CsvFrameSink* csv_;
  BoardOutput* board_;
  Tick offered_ = -1;  // the tick thread's
  std::atomic<std::int64_t> start_ns_{0};
  std::atomic<Tick> shown_{-1};
  std::atomic<Tick> stop_at_{kMaxMovementEndTick};
  std::atomic<bool> tap_{false};
  RingBuffer<Frame, 256> frames_{};  // 2.56 s at 100 Hz
  std::atomic<std::uint64_t> dropped_{0};
};

// A replay's sink: the frame to the subscribers, then to the file or hash.
class TapSink final : public hal::FrameSink {
 public:
  TapSink(hal::FrameSink& inner, std::function<void(const Frame&)> tap) : inner_(inner), tap_(std::move(tap)) {}
  bool write(const Frame& f) override {
    tap_(f);
    return inner_.write(f);
  }

 private:
  hal::FrameSink& inner_;
  std::function<void(const Frame&)> tap_;
};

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

// Which client an event goes to: the one that sent the request it is about.
class Router {
 public:
  explicit Router(Outlet& out) : out_(&out) {}
  std::uint32_t current = 0;  // the client whose line is being handled
  void own(std::size_t request) { owner_[request] = current; }
  // After a line: request's entry goes unless it plays on, and so does any
  // other's that no longer plays (an audio_started that fails after taking
  // its marks ends the marks request without an event).
  void release(const Session& s, std::size_t request) {
    (void)request;
    std::erase_if(owner_, [&](const auto& o) { return !s.playing(o.first); });
  }
  void operator()(const Json& e, std::size_t request) {
    const auto o = owner_.find(request);
    out_->send(o == owner_.end() ? current : o->second, event_line(e));
    if (o != owner_.end() && (e["event"] == "ended" || e["event"] == "interrupted")) owner_.erase(o);
  }

 private:
  Outlet* out_;
  std::map<std::size_t, std::uint32_t> owner_;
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
  void record_line(Tick t, std::optional<Tick> shown, const std::string& line) {
    if (!record.is_open()) return;
    Json r = {{"tick", t}, {"line", line}};
    if (shown) r["shown"] = *shown;
    record << r.dump(-1, ' ', false, Json::error_handler_t::replace) << '\n';
  }
  void record_idle(Tick t) {
    if (record.is_open()) record << Json{{"tick", t}, {"idle", true}}.dump() << '\n';
  }
  void record_clause(Tick t) {  // a say's later clause placed (Session::next_clause)
    if (record.is_open()) record << Json{{"tick", t}, {"clause", true}}.dump() << '\n';
  }
};

std::int32_t lip_radius(const EngineCore& e) {
  return static_cast<std::int32_t>(e.lip_horizon() - static_cast<std::int64_t>(lip_time(e.next_head_tick())));
}

// The session's view of the engine's capacity (SessionOptions).
SessionOptions with_engine(SessionOptions o, const EngineCore& e) {
  o.slots_per_channel = e.slots_per_channel();
  o.lookahead_ticks = e.lookahead_ticks();
  o.conflicting_params = e.conflicting_params();
  o.output_delay_ticks = e.lookahead_ticks() + static_cast<Tick>(kLiveFrameRing) + hand_over_ticks(o.engine.tick_hz);
  return o;
}

void add_pace(Json& e, const firmware::PaceStats& p) {
  e["pace"] = {{"ticks", p.ticks},           {"deadline_misses", p.deadline_misses},
               {"repeated_frames", p.repeated_frames}, {"late_frames", p.late_frames},
               {"dropped_frames", p.dropped_frames},   {"worst_lateness_us", p.worst_lateness_us},
               {"worst_step_us", p.worst_step_us}};
}

// mien's own audio output, unless --no-audio; no device is a note, not an error.
std::unique_ptr<SpeechAudio> open_audio(const ServeOptions& o, std::function<double()> tick_now, std::ostream& err) {
  if (!o.audio) return nullptr;
  std::string error;
  auto audio = SpeechAudio::open(o.session.engine.tick_hz, std::move(tick_now), error);
  if (!audio) err << "mien serve: " << error << ": say plays without sound (--no-audio: no sound asked for)\n";
  return audio;
}

// The audio's part of a state event and of the summary (sample counts since the device opened).
Json audio_state(const SpeechAudio& a) {
  const AudioStats s = a.stats();
  Json j = {{"driver", a.driver()}, {"rate", a.sample_rate()}, {"buffer_samples", a.buffer_samples()},
            {"samples", s.samples}, {"clips", s.clips}, {"cut", s.cut}, {"late", s.late}};
  if (s.clips > 0)
    j["last"] = {{"request", s.last_request}, {"tick", s.last_tick}, {"start_sample", s.last_start},
                 {"stop_sample", s.last_stop}, {"sound_ns", s.last_sound_ns}, {"silent_ns", s.last_silent_ns}};
  return j;
}

// The session thread's loop, whatever the transport: requests from the
// inbox, events through the router, frames to the subscribers. Ends when
// `over` says the input is over and everything queued has played.
struct Transport {
  Inbox* inbox;
  Outlet* out;
  std::function<bool(const Incoming&)> over;  // after each incoming (stdin's end), and with none (a signal)
  std::function<void(Json&)> state;           // the transport's part of a state event
  std::function<void()> ready;                // the engine runs: requests may come
  bool keep_subscribers = false;              // stdin's end is no client leaving: its stream plays to the end
};

int run_session(const ServeOptions& options, const Transport& t, std::ostream& err) {
  Files files;
  if (!files.open(options, err)) return kExitFailure;
  auto engine = std::make_unique<LiveEngine>();
  if (!ok(engine->configure(options.session.engine))) {
    err << "mien: error: the engine refused the session's configuration\n";
    return kExitBadInput;
  }
  auto source = std::make_unique<firmware::LivePlanSource>(*engine);
  std::unique_ptr<BoardOutput> board;
  if (options.board != nullptr) board = std::make_unique<BoardOutput>(*options.board);
  LiveSink sink(files.csv.get(), board.get());
  hal::SteadyClock clock;
  firmware::PacedResult result;
  std::thread ticker([&] { result = firmware::run_paced(*engine, *source, kMaxMovementEndTick - 1, sink, clock); });
  while (sink.shown() < 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // primed: head() is live

  const int hz = options.session.engine.tick_hz;
  const std::unique_ptr<SpeechAudio> audio = open_audio(options, [&sink, hz] { return sink.tick_now(hz); }, err);
  Router router(*t.out);
  Subscribers subscribers;
  Session session(with_engine(options.session, *engine), lip_radius(*engine), *source, std::ref(router));
  session.set_record(
      [&](Tick tick, std::optional<Tick> shown, const std::string& line) { files.record_line(tick, shown, line); });
  session.set_record_clause([&](Tick tick) { files.record_clause(tick); });
  if (audio)
    session.set_audio([&](std::uint32_t request, Tick start, std::vector<std::int16_t> samples) {
      audio->schedule().add({request, start, std::move(samples)});
    }, [&](std::uint32_t first) { audio->schedule().silence(first); });
  session.set_subscribe([&](const Json& id, int rate, bool arkit) {
    subscribers.set(router.current, id, rate, arkit);
    sink.tap(subscribers.any());
  });
  session.set_state([&](Json& e) {
    e["head"] = source->head();
    e["lookahead_ticks"] = engine->lookahead_ticks();
    e["frames_dropped"] = sink.dropped_frames();
    e["events_dropped"] = t.out->dropped(router.current);
    if (board) e["board_frames_dropped"] = board->dropped();
    if (audio) e["audio"] = audio_state(*audio);
    if (t.state) t.state(e);
  });
  Placement placement(*source, options.session.engine.tick_hz,
                      engine->lookahead_ticks() + static_cast<Tick>(engine->frames().capacity()));
  const Session::NowFn now = [&] { return placement.now(); };
  const Session::NowFn shown = [&] { return placement.shown(); };
  if (t.ready) t.ready();
  std::vector<Incoming> batch;
  bool over = false;
  Tick deadline = kMaxMovementEndTick;  // a signal: what is queued gets 2 s more, not all it would take
  const auto live_idle = [&] {
    if (const Tick at = now(); session.idle_due(at)) {
      session.plan_idle(at);
      files.record_idle(at);
    }
  };
  while ((!over || (!session.idle() && sink.shown() < deadline)) && !(board && board->stopped())) {
    placement.round();
    live_idle();
    batch.clear();
    t.inbox->take(batch, std::chrono::milliseconds(2));
    session.shown(sink.shown());
    for (Incoming& in : batch) {
      router.current = in.client;
      const std::size_t n = session.requests() + 1;
      if (in.what == Incoming::What::closed && !t.keep_subscribers) subscribers.drop(in.client);
      if (in.what != Incoming::What::closed) router.own(n);
      if (in.what == Incoming::What::too_long) session.refuse_line(in.text);
      if (in.what == Incoming::What::line) session.handle_line(in.text, now, shown);
      router.release(session, n);
      over = over || t.over(in);
    }
    if (!over && t.over(Incoming{0, Incoming::What::line, {}})) {
      over = true;
      deadline = sink.shown() + 2 * hz;
    }
    if (session.clause_due()) session.next_clause(now);  // one clause a round: an interrupt waits for one at most
    sink.tap(subscribers.any());
    for (Frame f; sink.next_frame(f);) subscribers.forward(f, hz, *t.out);
    session.pump();
    session.shown(sink.shown());
  }
  const Tick end = sink.shown() + 2;  // ahead of the tick being written now
  sink.stop_after(end);
  ticker.join();
  if (board) board->finish();
  if (options.end_tick != nullptr) *options.end_tick = end;
  if (files.record.is_open()) files.record << Json{{"end", end}}.dump() << '\n';
  Json summary = {{"requests", session.requests()}, {"ticks", end + 1}};
  add_pace(summary, result.pace);
  add_counters(summary, source->counters());
  summary["frames_dropped"] = sink.dropped_frames();
  if (board) summary["board_frames_dropped"] = board->dropped();
  if (audio) summary["audio"] = audio_state(*audio);
  err << "mien serve: " << summary.dump() << "\n";
  return kExitOk;
}

// Lines of the stdin reader into the inbox, waiting while the session has
// not taken enough of them (a flood waits in the pipe, not in memory).
void pass_lines(LineReader& reader, Inbox& inbox) {
  for (LineReader::Line l; reader.next(l);) {
    while (inbox.pending(0) >= kInboxLinesPerClient) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (!l.error.empty()) inbox.push({0, Incoming::What::too_long, std::move(l.error)});
    else if (!l.text.empty()) inbox.push({0, Incoming::What::line, std::move(l.text)});
  }
}

}  // namespace

int serve_live(const ServeOptions& options, int in_fd, std::FILE* out, std::ostream& err) {
  // Shared with the reader: a board that stops (Ctrl-C on a rig, the window
  // closed) ends the session while stdin may stay open, the reader blocked in read().
  auto inbox = std::make_shared<Inbox>();
  auto read_all = std::make_shared<std::atomic<bool>>(false);
  std::thread reader([inbox, read_all, in_fd] {
    LineReader lines(kMaxRequestBytes);
    char buffer[65536];
    for (;;) {
      const ssize_t n = ::read(in_fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      lines.feed(buffer, static_cast<std::size_t>(n));
      pass_lines(lines, *inbox);
    }
    lines.finish();
    pass_lines(lines, *inbox);
    inbox->push({0, Incoming::What::closed, {}});
    read_all->store(true);
  });
  FileOutlet outlet(out);
  Transport t;
  t.inbox = inbox.get();
  t.out = &outlet;
  t.over = [](const Incoming& in) { return in.what == Incoming::What::closed; };
  t.keep_subscribers = true;
  const int status = run_session(options, t, err);
  if (read_all->load()) reader.join();
  else reader.detach();  // the process ends; the reader holds its own inbox
  return status;
}

int serve_listen(const ServeOptions& options, const ListenOptions& listen, std::ostream& err) {
  Inbox inbox;
  std::string error;
  std::unique_ptr<NetServer> server = NetServer::open(listen, inbox, error);
  if (!server) {
    err << "mien: error: " << error << "\n";
    return kExitBadInput;
  }
  Transport t;
  t.inbox = &inbox;
  t.out = server.get();
  t.over = [&](const Incoming&) { return server->stopping(); };
  t.state = [&](Json& e) { e["clients"] = server->clients(); };
  t.ready = [&] {
    err << "mien serve: listening on " << listen.address << ":" << server->port() << std::endl;
  };
  return run_session(options, t, err);
}

namespace {

// The "end" tick of a recording (its last line), or the most a session can run.
Tick recorded_end(const std::string& path) {
  std::ifstream in(path);
  Tick end = kMaxMovementEndTick;
  for (std::string text; std::getline(in, text);) {
    const Json r = Json::parse(text, nullptr, false);
    if (r.is_object() && r.contains("end") && r["end"].is_number_integer()) end = r["end"].get<Tick>();
  }
  return end;
}

}  // namespace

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
  FileOutlet outlet(out);
  Subscribers subscribers;
  TapSink sink(files.csv ? static_cast<hal::FrameSink&>(*files.csv) : hash, [&](const Frame& f) {
    subscribers.forward(f, options.session.engine.tick_hz, outlet);
    if (options.board != nullptr) options.board->write(f);  // a refusal (Ctrl-C) shows in the rig's finish
  });
  Session session(with_engine(options.session, *engine), lip_radius(*engine), *source,
                  [&](const Json& e, std::size_t) { outlet.send(0, event_line(e)); });
  session.set_subscribe([&](const Json& id, int rate, bool arkit) { subscribers.set(0, id, rate, arkit); });
  const Tick delay = with_engine(options.session, *engine).output_delay_ticks;
  // Steps until the engine's head is at `head` (nothing emitted past what
  // that leaves), pumping the session's items in on the way.
  // Never past the live run's last frame: the idle life records plans a
  // lookahead ahead, after the end's tick (a rig's capture ends where the live one did).
  const Tick last_shown = recorded_end(path);
  const auto advance = [&](Tick to_frame) {
    const Tick last_frame = std::min(to_frame, last_shown);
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
  bool ended = false;
  for (int line = 1; std::getline(in, text); ++line) {
    Json r = Json::parse(text, nullptr, false);
    if (r.is_discarded() || !r.is_object() || !(r.contains("line") || r.contains("end") || r.contains("idle") || r.contains("clause"))) {
      err << path << ":" << line << ":1: error: not a line of a recorded session ({\"tick\": N, \"line\": ...})\n";
      return kExitBadInput;
    }
    if (r.contains("end")) {
      if (!advance(r["end"].get<Tick>())) return kExitFailure;
      if (options.end_tick != nullptr) *options.end_tick = r["end"].get<Tick>();
      ended = true;  // the live run's last frame: nothing after it (a rig's capture ends where the live one did)
      break;
    }
    if (r.contains("idle") && r.value("tick", Json()).is_number_integer()) {  // the idle life planned here (record_idle)
      const Tick t = r["tick"].get<Tick>();
      if (!advance(t - engine->lookahead_ticks() - 1)) return kExitFailure;
      session.plan_idle(t);
      continue;
    }
    if (r.contains("clause") && r.value("tick", Json()).is_number_integer()) {  // a say's later clause (record_clause)
      const Tick t = r["tick"].get<Tick>();
      if (!advance(t - engine->lookahead_ticks() - 1)) return kExitFailure;
      session.next_clause([t] { return t; });
      continue;
    }
    if (!r["line"].is_string() || !r.value("tick", Json()).is_number_integer()) {
      err << path << ":" << line << ":1: error: a recorded request needs \"tick\" (a whole number) and \"line\" (a string)\n";
      return kExitBadInput;
    }
    const Tick t = r["tick"].get<Tick>();
    if (!advance(t - engine->lookahead_ticks() - 1)) return kExitFailure;
    // "shown": the wall-clock tick an audio_started mapped its clock to
    // (recordings without it: the placement tick less the output's delay).
    const Json& at = r.value("shown", Json());
    const Tick shown = at.is_number_integer() ? at.get<Tick>() : t - delay;
    session.handle_line(r["line"].get<std::string>(), [t] { return t; }, [shown] { return shown; });
  }
  while (!ended && !session.idle()) {
    // A hand-written recording has no clause lines: its say's later clauses at the head.
    if (const Tick head = engine->next_emit_tick() + engine->lookahead_ticks(); session.clause_due())
      session.next_clause([head] { return head; });
    if (!advance(engine->next_emit_tick())) return kExitFailure;
  }
  if (options.end_tick != nullptr && *options.end_tick < 0) *options.end_tick = engine->next_emit_tick() - 1;
  if (!files.csv) outlet.send(0, event_line(Json{{"event", "frames"}, {"hash", hal::format_hash(hash.value())}}));
  return kExitOk;
}

}  // namespace mien::live
