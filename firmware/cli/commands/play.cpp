// `mien play FILE`: the face live in an SDL2 window, with its speech. The
// one paced loop (firmware::run_paced) runs on the window's clock (the
// speech audio's, the wall clock without audio) and presents through the
// sim backend at the sim board's frame rate.
#include <CLI/CLI.hpp>

#include "commands/sim.hpp"

#ifdef MIEN_HAVE_SDL2
#include "mien/sim/live_window.hpp"
#endif

namespace mien::cli {

bool PlayCommand::chosen() const { return static_cast<bool>(*sub_); }

PlayCommand::PlayCommand(CLI::App& app) {
  sub_ = app.add_subcommand("play", "show the script's face live in a window, with its speech");
  sub_->add_option("FILE", file_, "script in the paper's markup")->required();
  size_option_ = sub_->add_option("--size", size_, "window size WIDTHxHEIGHT (default 640x480)");
  sub_->add_option("--quit-after", quit_after_, "close the window after this many seconds")
      ->check(CLI::PositiveNumber);
  sub_->add_flag("--exit-at-end", exit_at_end_, "close the window when the script ends");
  sub_->add_flag("--report", report_, "print the window size, frames presented and clock on exit");
}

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

int PlayCommand::run(std::ostream& out, std::ostream& err) {
  SimDefaults defaults;
  if (!sim_defaults(defaults, err)) return firmware::kExitBadInput;
  int width = defaults.width, height = defaults.height;
  if (*size_option_ && !parse_size(size_, width, height, err)) return firmware::kExitBadInput;
#ifndef MIEN_HAVE_SDL2
  (void)out;
  err << "mien: play: this build has no SDL2 window (install libsdl2-dev and rebuild)\n";
  return firmware::kExitFailure;
#else
  compose::LoadedScript loaded;
  compose::SpeechOptions options;
  options.audio = true;
  if (const int code = compose::load_for_run(file_, options, loaded, err); code != firmware::kExitOk) return code;
  const script::Script& script = loaded.script;
  const unsigned fps = defaults.fps != 0 ? defaults.fps : script.config.tick_hz;
  sim::LiveWindowOptions window_options;
  window_options.width = width;
  window_options.height = height;
  window_options.quit_after_s = quit_after_;
  window_options.exit_at_end = exit_at_end_;
  sim::LiveAudio audio{std::move(loaded.speech.track.samples), loaded.speech.track.sample_rate};
  sim::LiveWindow window;
  std::string error;
  if (!window.open(window_options, std::move(audio), static_cast<double>(script.last_tick) / script.config.tick_hz,
                   fps, error)) {
    err << "mien: " << error << '\n';
    return firmware::kExitFailure;
  }
  play_in_window(script, fps, window);
  if (report_) {
    const sim::LiveWindowReport& report = window.report();
    out << "mien play: window " << report.width << 'x' << report.height << ", " << report.frames_presented
        << " frames presented, clock: " << report.clock << '\n';
  }
  return firmware::kExitOk;
#endif
}

}  // namespace mien::cli
