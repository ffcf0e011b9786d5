// `mien play FILE`: the face live in an SDL2 window, the speech audio's
// clock choosing the frame (the wall clock without audio).
#include "commands/sim.hpp"

#ifdef MIEN_HAVE_SDL2
#include "mien/sim/live_window.hpp"
#endif

namespace mien::cli {

using compose::play;

PlayCommand::PlayCommand(CLI::App& app) {
  sub_ = app.add_subcommand("play", "show the script's face live in a window, with its speech");
  sub_->add_option("FILE", file_, "script in the paper's markup")->required();
  sub_->add_option("--size", size_, "window size WIDTHxHEIGHT (default 640x480)");
  sub_->add_option("--quit-after", quit_after_, "close the window after this many seconds")
      ->check(CLI::PositiveNumber);
  sub_->add_flag("--exit-at-end", exit_at_end_, "close the window when the script ends");
  sub_->add_flag("--report", report_, "print the window size, frames presented and clock on exit");
}

int PlayCommand::run(std::ostream& out, std::ostream& err) {
  int width = 0, height = 0;
  if (!parse_size(size_, width, height, err)) return firmware::kExitBadInput;
#ifndef MIEN_HAVE_SDL2
  (void)out;
  err << "mien: play: this build has no SDL2 window (install libsdl2-dev and rebuild)\n";
  return firmware::kExitFailure;
#else
  compose::LoadedScript loaded;
  compose::SpeechOptions options;
  options.audio = true;
  if (const int code = compose::load_for_run(file_, options, loaded, err); code != firmware::kExitOk) return code;
  std::vector<hal::SimFrame> frames;
  if (!collect_frames(loaded.script, loaded.script.config.tick_hz, frames, err)) return firmware::kExitFailure;
  sim::LiveScript live;
  live.tick_hz = loaded.script.config.tick_hz;
  for (const auto& f : frames) {
    sim::Params p;
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = f.value[i];
    live.frames.push_back(p);
  }
  live.samples = std::move(loaded.speech.track.samples);
  live.sample_rate = loaded.speech.track.sample_rate;
  sim::LiveWindowOptions window;
  window.width = width;
  window.height = height;
  window.quit_after_s = quit_after_;
  window.exit_at_end = exit_at_end_;
  sim::LiveWindowReport report;
  std::string error;
  if (!sim::run_live_window(live, window, report, error)) {
    err << "mien: " << error << '\n';
    return firmware::kExitFailure;
  }
  if (report_) {
    out << "mien play: window " << report.width << 'x' << report.height << ", " << report.frames_presented
        << " frames presented, clock: " << report.clock << '\n';
  }
  return firmware::kExitOk;
#endif
}

}  // namespace mien::cli
