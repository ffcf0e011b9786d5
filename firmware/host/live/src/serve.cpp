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
#include "mien/firmware/compute_budget.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/hal/steady_clock.hpp"
#include "mien/live/board_output.hpp"
#include "mien/live/frame_stream.hpp"
#include "mien/live/line_reader.hpp"
#include "mien/live/net.hpp"
#include "mien/live/placement.hpp"
#include "mien/live/realtime.hpp"
#include "mien/live/speech_audio.hpp"
#include "serve_detail.hpp"

namespace mien::live {

namespace detail {

bool Files::open(const ServeOptions& o, std::ostream& err) {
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

void Files::record_line(Tick t, std::optional<Tick> shown, const std::string& line) {
  if (!record.is_open()) return;
  Json r = {{"tick", t}, {"line", line}};
  if (shown) r["shown"] = *shown;
  record << r.dump(-1, ' ', false, Json::error_handler_t::replace) << '\n';
}

void Files::record_idle(Tick t) {
  if (record.is_open()) record << Json{{"tick", t}, {"idle", true}}.dump() << '\n';
}

void Files::record_clause(Tick t) {
  if (record.is_open()) record << Json{{"tick", t}, {"clause", true}}.dump() << '\n';
}

std::int32_t lip_radius(const EngineCore& e) {
  return static_cast<std::int32_t>(e.lip_horizon() - static_cast<std::int64_t>(lip_time(e.next_head_tick())));
}

// The session's view of the engine's capacity (SessionOptions).
SessionOptions with_engine(SessionOptions o, const EngineCore& e) {
  o.slots_per_channel = e.slots_per_channel();
  o.lookahead_ticks = e.lookahead_ticks();
  o.conflicting_params = e.conflicting_params();
  return o;
}

}  // namespace detail

namespace {

using namespace detail;

using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;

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
  // Steady-clock (CLOCK_MONOTONIC) ns at which tick 0 was shown (0 before):
  // tick k is due k / hz s later.
  std::int64_t start_ns() const { return start_ns_.load(std::memory_order_acquire); }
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

void add_pace(Json& e, const firmware::PaceStats& p) {
  e["pace"] = {{"ticks", p.ticks},           {"deadline_misses", p.deadline_misses},
               {"repeated_frames", p.repeated_frames}, {"late_frames", p.late_frames},
               {"dropped_frames", p.dropped_frames},   {"worst_lateness_us", p.worst_lateness_us},
               {"worst_step_us", p.worst_step_us}};
}

// The tick side's waits at the placement fence (placement.hpp): a wait is
// a session thread held up past its margin; a timeout may have let items late.
void add_fence(Json& e, const FencedSource::Counters& c) {
  e["fence"] = {{"waits", c.waits}, {"timeouts", c.timeouts}, {"worst_wait_us", c.worst_wait_us}};
}

// The tick thread's compute budget: at least 1 ms (a step and a wake-up
// take ~0.1 ms on an idle machine), the ~p99 of recent steps + 0.5 ms, at
// most the frame ring's 2 periods (where run_paced's 2-frame ring was).
std::unique_ptr<firmware::ComputeBudget> live_budget(int hz) {
  const auto period_us = static_cast<std::uint32_t>(1000000 / hz);
  return std::make_unique<firmware::ComputeBudget>(1000, static_cast<std::uint32_t>(kLiveFrameRing) * period_us, 500);
}

// mien's own audio output, unless --no-audio; no device is a note, not an
// error. Its threads (SDL's) inherit the session thread's scheduling.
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

// What one live session runs on: the engine, its plan source behind the
// placement fence, the output stage, and the tick thread (run_just_in_time:
// each frame computed a budget before its deadline) until the output's stop
// tick.
struct LiveRig {
  std::unique_ptr<LiveEngine> engine = std::make_unique<LiveEngine>();
  std::unique_ptr<firmware::LivePlanSource> source;
  std::unique_ptr<FencedSource> fenced;
  std::unique_ptr<BoardOutput> board;
  std::unique_ptr<LiveSink> sink;
  hal::SteadyClock clock;
  firmware::PacedResult result;
  std::unique_ptr<firmware::ComputeBudget> budget;  // the tick thread's until it ends
  std::thread ticker;
  const RealtimeState* realtime = nullptr;
  std::string tick_refused;  // the tick thread's SCHED_FIFO refused (realtime.hpp), set before it runs a tick

  bool start(const ServeOptions& options, const RealtimeState& rt, RealtimeOs& os, Files& files, std::ostream& err) {
    realtime = &rt;
    if (!ok(engine->configure(options.session.engine))) {
      err << "mien: error: the engine refused the session's configuration\n";
      return false;
    }
    source = std::make_unique<firmware::LivePlanSource>(*engine);
    fenced = std::make_unique<FencedSource>(*source, *engine);
    if (options.board != nullptr) board = std::make_unique<BoardOutput>(*options.board);
    sink = std::make_unique<LiveSink>(files.csv.get(), board.get());
    budget = live_budget(options.session.engine.tick_hz);
    clock.set_spin_us(rt.fifo ? 0 : 1000);  // a real-time thread sleeps all the way (steady_clock.hpp)
    ticker = std::thread([this, &rt, &os] {
      tick_refused = enter_tick_thread(rt, os);
      result = firmware::run_just_in_time(*engine, *fenced, kMaxMovementEndTick - 1, *sink, clock, *budget);
    });
    while (sink->shown() < 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // primed: head() is live
    return true;
  }
  // The last tick shown: the output stops 2 ticks ahead of the one being written now.
  Tick stop() {
    const Tick end = sink->shown() + 2;
    sink->stop_after(end);
    ticker.join();
    if (board) board->finish();
    return end;
  }
  bool stopped() const { return board && board->stopped(); }
};

// The state event's and summary's "realtime" (docs/live.md, "Real time").
Json realtime_part(const LiveRig& run) {
  Json j = realtime_json(*run.realtime);
  if (!run.tick_refused.empty()) j["tick_thread"] = run.tick_refused;
  return j;
}

// The session's hooks into the live run: the record, the audio, the
// subscriptions and the state event's live part.
void wire(Session& session, LiveRig& run, Files& files, SpeechAudio* audio, Router& router, Subscribers& subscribers,
          const Transport& t) {
  session.set_record(
      [&files](Tick tick, std::optional<Tick> shown, const std::string& line) { files.record_line(tick, shown, line); });
  session.set_record_clause([&files](Tick tick) { files.record_clause(tick); });
  if (audio != nullptr)
    session.set_audio([audio](std::uint32_t request, Tick start, std::vector<std::int16_t> samples) {
      audio->schedule().add({request, start, std::move(samples)});
    }, [audio](std::uint32_t first) { audio->schedule().silence(first); });
  session.set_subscribe([&](const Json& id, int rate, bool arkit) {
    subscribers.set(router.current, id, rate, arkit);
    run.sink->tap(subscribers.any());
  });
  session.set_state([&run, audio, &router, &t](Json& e) {
    e["head"] = run.fenced->head();
    add_fence(e, run.fenced->counters());
    e["lookahead_ticks"] = run.engine->lookahead_ticks();
    e["tick0_ns"] = run.sink->start_ns();
    e["realtime"] = realtime_part(run);
    e["frames_dropped"] = run.sink->dropped_frames();
    e["events_dropped"] = t.out->dropped(router.current);
    if (run.board) e["board_frames_dropped"] = run.board->dropped();
    if (audio != nullptr) e["audio"] = audio_state(*audio);
    if (t.state) t.state(e);
  });
}

// One incoming of the transport's batch to the session.
void handle(Session& session, Incoming& in, Router& router, Subscribers& subscribers, Placement& placement,
            const Transport& t) {
  router.current = in.client;
  const std::size_t n = session.requests() + 1;
  if (in.what == Incoming::What::closed && !t.keep_subscribers) subscribers.drop(in.client);
  if (in.what != Incoming::What::closed) router.own(n);
  if (in.what == Incoming::What::too_long) session.refuse_line(in.text);
  if (in.what == Incoming::What::line) {
    session.handle_line(in.text, [&] { return placement.now(); }, [&] { return placement.shown(); });
    session.pump();
    placement.lift();
  }
  router.release(session, n);
}

RealtimeOs& realtime_os(const ServeOptions& o) { return o.realtime_os != nullptr ? *o.realtime_os : system_realtime(); }

// The summary on stderr at the end (docs/live.md).
void summarize(const Session& session, const LiveRig& run, const SpeechAudio* audio, Tick end, std::ostream& err) {
  Json summary = {{"requests", session.requests()}, {"ticks", end + 1}};
  add_pace(summary, run.result.pace);
  summary["pace"]["budget_us"] = run.budget->us();  // the tick thread has ended
  add_counters(summary, run.source->counters());
  add_fence(summary, run.fenced->counters());
  summary["realtime"] = realtime_part(run);
  summary["frames_dropped"] = run.sink->dropped_frames();
  if (run.board) summary["board_frames_dropped"] = run.board->dropped();
  if (audio != nullptr) summary["audio"] = audio_state(*audio);
  err << "mien serve: " << summary.dump() << "\n";
}

int run_session(const ServeOptions& options, const RealtimeState& rt, const Transport& t, std::ostream& err) {
  Files files;
  if (!files.open(options, err)) return kExitFailure;
  RealtimeOs& os = realtime_os(options);
  LiveRig run;
  if (!run.start(options, rt, os, files, err)) return kExitBadInput;
  if (!run.tick_refused.empty()) err << "mien serve: note: the tick thread is not real-time: " << run.tick_refused << "\n";
  LiveSink& sink = *run.sink;
  const int hz = options.session.engine.tick_hz;
  const std::unique_ptr<SpeechAudio> audio = open_audio(options, [&sink, hz] { return sink.tick_now(hz); }, err);
  Router router(*t.out);
  Subscribers subscribers;
  Session session(with_engine(options.session, *run.engine), lip_radius(*run.engine), *run.source, std::ref(router));
  wire(session, run, files, audio.get(), router, subscribers, t);
  Placement placement(*run.fenced, options.session.engine.tick_hz, run.engine->lookahead_ticks());
  if (t.ready) t.ready();
  std::vector<Incoming> batch;
  bool over = false;
  Tick deadline = kMaxMovementEndTick;  // a signal: what is queued gets 2 s more, not all it would take
  while ((!over || (!session.idle() && sink.shown() < deadline)) && !run.stopped()) {
    placement.round();
    if (const Tick at = placement.now(); session.idle_due(at)) {
      session.plan_idle(at);
      files.record_idle(at);
      session.pump();
    }
    placement.lift();
    batch.clear();
    t.inbox->take(batch, std::chrono::milliseconds(2));
    session.shown(sink.shown());
    for (Incoming& in : batch) {
      handle(session, in, router, subscribers, placement, t);
      over = over || t.over(in);
    }
    if (!over && t.over(Incoming{0, Incoming::What::line, {}})) {
      over = true;
      deadline = sink.shown() + 2 * hz;
    }
    if (session.clause_due()) {  // one clause a round: an interrupt waits for one at most
      session.next_clause([&] { return placement.now(); });
      session.pump();
      placement.lift();
    }
    sink.tap(subscribers.any());
    for (Frame f; sink.next_frame(f);) subscribers.forward(f, hz, *t.out);
    session.pump();
    session.shown(sink.shown());
  }
  placement.lift();
  const Tick end = run.stop();
  if (options.end_tick != nullptr) *options.end_tick = end;
  if (files.record.is_open()) files.record << Json{{"end", end}}.dump() << '\n';
  summarize(session, run, audio.get(), end, err);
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
  // Before any thread starts: the reader inherits the session's priority.
  RealtimeState rt;
  if (!start_realtime(options.realtime, realtime_os(options), rt, err)) return kExitBadInput;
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
  const int status = run_session(options, rt, t, err);
  if (read_all->load()) reader.join();
  else reader.detach();  // the process ends; the reader holds its own inbox
  return status;
}

int serve_listen(const ServeOptions& options, const ListenOptions& listen, std::ostream& err) {
  // Before any thread starts: the network thread inherits the session's priority.
  RealtimeState rt;
  if (!start_realtime(options.realtime, realtime_os(options), rt, err)) return kExitBadInput;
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
  return run_session(options, rt, t, err);
}

}  // namespace mien::live
