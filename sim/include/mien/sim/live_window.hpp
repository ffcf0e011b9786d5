// `mien play`: the face in an SDL2 window in real time, with the speech
// audio. The window is a display for the sim backend (hal::SimFrameSink) and
// a hal::Clock for firmware::run_paced: script time is the audio device's
// play position (the samples it has played so far); without audio (no
// speech, or no device, e.g. under Xvfb in CI) the wall clock. The loop
// paces, the window shows; a frame whose successor is already due when it
// arrives is not drawn (a slow renderer falls back to fewer frames, never
// behind the clock). Keys: space pauses (the clock stands), r restarts, q/Esc quits.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mien/hal/clock.hpp"
#include "mien/hal/sim_sink.hpp"

namespace mien::sim {

struct LiveWindowOptions {
  int width = 640;
  int height = 480;
  double quit_after_s = -1;  // > 0: close after this long (wall clock; once a frame is shown), for tests and demos
  bool exit_at_end = false;  // close when the script ends instead of holding the last frame
};

struct LiveWindowReport {
  int width = 0, height = 0;
  long frames_presented = 0;
  std::string clock;  // "audio (DRIVER)" or "wall"
};

struct LiveAudio {
  std::vector<std::int16_t> samples;  // mono speech, may be empty
  int sample_rate = 22050;
};

class LiveWindow final : public hal::SimDisplay {
 public:
  LiveWindow();
  ~LiveWindow();
  LiveWindow(const LiveWindow&) = delete;
  LiveWindow& operator=(const LiveWindow&) = delete;

  // duration_s: the script's last tick in seconds; fps: display frames per
  // second (hal::SimFrameSink's). false on failure (no display ...), with error.
  bool open(const LiveWindowOptions& options, LiveAudio audio, double duration_s, unsigned fps, std::string& error);
  // Script time, µs from the start of the current run.
  hal::Clock& clock();
  // Script time to 0, the audio from its start: call before each run.
  void start();
  // Draws the frame unless the next one is already due. false: the run must
  // stop (quit or restart asked for).
  bool show(const hal::SimFrame& frame) override;
  // The run has ended: keeps the last frame up, handling keys, until the
  // window closes (false) or r restarts it (true).
  bool hold();
  bool restart_requested() const;
  bool closing() const;
  const LiveWindowReport& report() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mien::sim
