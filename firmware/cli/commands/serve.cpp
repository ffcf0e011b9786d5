#include "commands/serve.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "commands/sim.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/hal/sim_sink.hpp"
#include "mien/live/serve.hpp"
#include "mien/rig/rig.hpp"

#ifdef MIEN_HAVE_SDL2
#include "mien/sim/live_window.hpp"
#endif

namespace mien::cli {
namespace {

// The token: the file's first line, without its line end; at least 16 characters.
bool read_token(const std::string& path, std::string& token, std::ostream& err) {
  std::ifstream in(path);
  if (!in || !std::getline(in, token)) {
    err << path << ":1:1: error: cannot read the token\n";
    return false;
  }
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ' || token.back() == '\t')) token.pop_back();
  if (token.size() < 16) {
    err << path << ":1:1: error: a token needs at least 16 characters (e.g. head -c 24 /dev/urandom | base64)\n";
    return false;
  }
  return true;
}

#ifdef MIEN_HAVE_SDL2
// The sim window as a serve's board sink: its clock starts with the first
// frame (tick 0, shown now), so a frame the output thread hands it late is
// skipped rather than drawn behind the clock (LiveWindow::show).
class WindowSink final : public hal::FrameSink {
 public:
  WindowSink(sim::LiveWindow& window, unsigned hz, unsigned fps) : window_(window), frames_(hz, fps, window) {}
  bool write(const Frame& f) override {
    if (!started_) window_.start();
    started_ = true;
    return frames_.write(f);
  }

 private:
  sim::LiveWindow& window_;
  hal::SimFrameSink frames_;
  bool started_ = false;
};
#endif

// Where a serve plays: the sim window, a rig (open_rig, as `mien stream`),
// or nothing (--headless). Opened before the session; closed after it.
struct BoardSink {
  rig::BoardConfig config;  // the rig's backends keep a reference to it
  std::unique_ptr<rig::Rig> rig;
#ifdef MIEN_HAVE_SDL2
  std::unique_ptr<sim::LiveWindow> window;
  std::unique_ptr<WindowSink> window_sink;
#endif
  hal::FrameSink* sink() {
    if (rig) return rig.get();
#ifdef MIEN_HAVE_SDL2
    if (window_sink) return window_sink.get();
#endif
    return nullptr;
  }
};

int open_window(const ServeCommand& c, BoardSink& out, std::ostream& err) {
#ifndef MIEN_HAVE_SDL2
  (void)c;
  (void)out;
  err << "mien: error: this build has no SDL2 window (install libsdl2-dev and rebuild), serve --headless\n";
  return firmware::kExitBadInput;
#else
  SimDefaults defaults;
  if (!sim_defaults(defaults, err)) return firmware::kExitBadInput;
  sim::LiveWindowOptions o;
  o.width = defaults.width;
  o.height = defaults.height;
  const auto hz = static_cast<unsigned>(c.tick_hz);
  const unsigned fps = defaults.fps != 0 ? defaults.fps : hz;
  out.window = std::make_unique<sim::LiveWindow>();
  std::string error;
  if (!out.window->open(o, {}, 0, fps, error)) {
    err << "mien: " << error << " (serve --headless plays without one)\n";
    return firmware::kExitFailure;
  }
  out.window_sink = std::make_unique<WindowSink>(*out.window, hz, fps);
  return firmware::kExitOk;
#endif
}

int open_board(const ServeCommand& c, BoardSink& out, std::ostream& err) {
  std::string path;
  if (!rig::find_board(c.board, path, err)) return firmware::kExitBadInput;
  rig::BoardConfig& board = out.config;
  if (!rig::load_board(path, board, err)) return firmware::kExitBadInput;
  if (board.transport == rig::Transport::sim) {
    if (!c.capture.empty()) {
      err << "mien: error: --capture is a rig's (hid, maestro, pca9685, led-gpio); the sim board's frames go to --frames FILE\n";
      return firmware::kExitBadInput;
    }
    return c.headless ? firmware::kExitOk : open_window(c, out, err);
  }
  if (c.headless) {
    err << "mien: error: --headless is the sim board's (no window); board " << board.name << " plays to its rig\n";
    return firmware::kExitBadInput;
  }
  if (board.transport == rig::Transport::file && c.capture.empty()) {
    err << "mien: error: board " << board.name << " writes frames to stdout, where serve's events go: use --capture FILE\n";
    return firmware::kExitBadInput;
  }
  rig::RigOptions options;
  options.engine_hz = static_cast<unsigned>(c.tick_hz);
  options.capture = c.capture;
  options.require_hardware = c.require_hardware;
  rig::OpenedRig opened = rig::open_rig(board, options, err);
  out.rig = std::move(opened.rig);
  return opened.exit_code;
}

}  // namespace

int run_serve(const ServeCommand& c, std::ostream& err) {
  live::ListenOptions listen;
  if (!c.listen.empty()) {
    std::string error;
    if (c.stdio || !c.replay.empty()) {
      err << "mien: error: --listen serves network clients; it goes with neither --stdio nor --replay\n";
      return firmware::kExitBadInput;
    }
    if (!live::parse_listen(c.listen, listen, error)) {
      err << "mien: error: " << error << "\n";
      return firmware::kExitBadInput;
    }
    if (!c.token.empty() && !read_token(c.token, listen.token, err)) return firmware::kExitBadInput;
    if (listen.token.empty() && !live::is_loopback(listen.address)) {
      err << "mien: error: --listen " << c.listen << ": an address other than loopback needs --token FILE\n";
      return firmware::kExitBadInput;
    }
  } else if (!c.token.empty()) {
    err << "mien: error: --token goes with --listen\n";
    return firmware::kExitBadInput;
  }
  live::ServeOptions options;
  options.session.engine = EngineConfig::at_rate(static_cast<std::uint16_t>(c.tick_hz));
  options.session.engine.seed = c.seed;
  // The eyes' reflex (docs/live.md, "look"): eye angles, a look's and the
  // idle gaze's, are directions in the world; the engine turns the eyes
  // back by the head every tick, so idle drift and nods do not slide them.
  options.session.engine.vor = true;
  options.session.auto_signals = !c.no_auto_signals;
  options.session.idle_life = !c.no_idle;
  options.record = c.record;
  options.frames = c.frames;
  options.audio = !c.no_audio && c.replay.empty();
  if (c.replay.empty()) live::parse_realtime(c.realtime, options.realtime);  // a replay has no tick thread
  BoardSink board;
  // A replay plays to a rig's capture (the live run's, byte for byte), never to a window.
  if (c.replay.empty() || !c.capture.empty() || c.board != "sim")
    if (const int code = open_board(c, board, err); code != firmware::kExitOk) return code;
  options.board = board.sink();
  // A rig's Ctrl-C is the rig's (stops its output at once, failsafe, exit 130), as without --listen.
  listen.take_signals = board.rig == nullptr;
  Tick end = -1;
  options.end_tick = &end;
  int status = firmware::kExitOk;
  if (!c.replay.empty()) status = live::serve_replay(options, c.replay, stdout, err);
  else if (!c.listen.empty()) status = live::serve_listen(options, listen, err);
  else status = live::serve_live(options, STDIN_FILENO, stdout, err);
  if (board.rig) {
    const int finished = board.rig->finish(firmware::RunResult{}, std::max<Tick>(end, 0));
    if (status == firmware::kExitOk) status = finished;
  }
#ifdef MIEN_HAVE_SDL2
  if (board.window)
    err << "mien serve: window " << board.window->report().width << "x" << board.window->report().height << ", "
        << board.window->report().frames_presented << " frames presented\n";
#endif
  return status;
}

}  // namespace mien::cli
