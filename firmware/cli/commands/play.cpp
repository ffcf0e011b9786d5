// `mien play FILE`: the face live in an SDL2 window, with its speech. The
// one paced loop (firmware::run_paced) runs on the window's clock (the
// speech audio's, the wall clock without audio) and presents through the
// sim backend at the sim board's frame rate.
#include "commands/sim.hpp"

#ifdef MIEN_HAVE_SDL2
#include "mien/sim/live_window.hpp"
#endif

namespace mien::cli {

#ifdef MIEN_HAVE_SDL2
namespace {

// Plays the script in the window until it closes; r restarts a run.
void play_in_window(const script::Script& script, unsigned fps, sim::LiveWindow& window) {
  for (;;) {
    window.start();
    hal::SimFrameSink sink(script.config.tick_hz, fps, window);
    compose::play_paced(script, sink, window.clock());  // a rehearsed plan: only the window stops it
    if (window.closing()) return;
    if (window.restart_requested()) continue;
    if (!window.hold()) return;
  }
}

}  // namespace
#endif

int run_play(const PlayOptions& o, std::ostream& out, std::ostream& err) {
  SimDefaults defaults;
  if (!sim_defaults(defaults, err)) return firmware::kExitBadInput;
  int width = defaults.width, height = defaults.height;
  if (o.size_given && !parse_size(o.size, width, height, err)) return firmware::kExitBadInput;
#ifndef MIEN_HAVE_SDL2
  (void)out;
  err << "mien: play: this build has no SDL2 window (install libsdl2-dev and rebuild)\n";
  return firmware::kExitFailure;
#else
  compose::LoadedScript loaded;
  compose::SpeechOptions options;
  options.audio = true;
  if (const int code = compose::load_for_run(o.file, options, loaded, err); code != firmware::kExitOk) return code;
  const script::Script& script = loaded.script;
  const unsigned fps = defaults.fps != 0 ? defaults.fps : script.config.tick_hz;
  sim::LiveWindowOptions window_options;
  window_options.width = width;
  window_options.height = height;
  window_options.quit_after_s = o.quit_after;
  window_options.exit_at_end = o.exit_at_end;
  sim::LiveAudio audio{std::move(loaded.speech.track.samples), loaded.speech.track.sample_rate};
  sim::LiveWindow window;
  std::string error;
  if (!window.open(window_options, std::move(audio), static_cast<double>(script.last_tick) / script.config.tick_hz,
                   fps, error)) {
    err << "mien: " << error << '\n';
    return firmware::kExitFailure;
  }
  play_in_window(script, fps, window);
  if (o.report) {
    const sim::LiveWindowReport& report = window.report();
    out << "mien play: window " << report.width << 'x' << report.height << ", " << report.frames_presented
        << " frames presented, clock: " << report.clock << '\n';
  }
  return firmware::kExitOk;
#endif
}

}  // namespace mien::cli
