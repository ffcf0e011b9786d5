// `mien serve --replay`: a recorded session stepped as fast as the engine
// goes, each request handed over at its recorded tick (docs/live.md,
// "Record and replay").
#include <algorithm>
#include <fstream>
#include <functional>
#include <memory>
#include <string>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/live/serve.hpp"
#include "serve_detail.hpp"

namespace mien::live {

namespace {

using namespace detail;
using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;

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
  const Tick delay = with_engine(options.session, *engine).output_delay_ticks();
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
  // To where a line recorded at t is handed over: the head at t. Before
  // frame 0 there is nothing to step: the first step primes the whole
  // lookahead (frame 0 out, the head at L + 1), which would leave a line
  // recorded at 1..L (only a hand-written recording has one) behind it.
  const auto advance_before = [&](Tick t) { return t <= engine->lookahead_ticks() || advance(t - engine->lookahead_ticks() - 1); };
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
      if (!advance_before(t)) return kExitFailure;
      session.plan_idle(t);
      continue;
    }
    if (r.contains("clause") && r.value("tick", Json()).is_number_integer()) {  // a say's later clause (record_clause)
      const Tick t = r["tick"].get<Tick>();
      if (!advance_before(t)) return kExitFailure;
      session.next_clause([t] { return t; });
      continue;
    }
    if (!r["line"].is_string() || !r.value("tick", Json()).is_number_integer()) {
      err << path << ":" << line << ":1: error: a recorded request needs \"tick\" (a whole number) and \"line\" (a string)\n";
      return kExitBadInput;
    }
    const Tick t = r["tick"].get<Tick>();
    if (!advance_before(t)) return kExitFailure;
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
