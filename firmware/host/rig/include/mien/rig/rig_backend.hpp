// What a transport adds to open_rig (docs/boards.md, "Adding a transport"):
// a backend, not a pipeline. The rig (rig.hpp) does everything the
// transports share: finding and reading the board file, the clock
// (simulated time for a capture), the capture file, Ctrl-C, the rate
// conversion from the engine's rate to the board's, the exit status and the
// order of the closing lines. A backend only opens its device (or the
// capture in its place), turns frames at the board's rate into output, makes
// the hardware safe at the end and names what it did.
#pragma once
#include <cstdint>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include "mien/engine/fixed.hpp"
#include "mien/hal/clock.hpp"
#include "mien/hal/frame_sink.hpp"
#include "mien/rig/board.hpp"

namespace mien::rig {

// What a backend's opener gets.
struct BackendContext {
  const BoardConfig& board;
  hal::Clock& clock;                // the run's clock: for timeouts and rescans, never to pace
  unsigned engine_hz = 100;         // the script's tick rate (Frame::tick counts in it)
  std::FILE* capture = nullptr;     // nullptr: the hardware; else write what would go to it here
  bool require_hardware = false;    // the device absent at the first try: fail instead of waiting
  std::ostream& err;                // one line per problem
};

class RigBackend {
 public:
  virtual ~RigBackend() = default;
  // Frames at the board's tick_hz (the rig converts from the engine's rate).
  // A false write stops the run: the backend failed (stop() says how badly).
  virtual hal::FrameSink& sink() = 0;
  // The run is over, finished or interrupted: make the hardware safe
  // (failsafe report, LEDs blanked, lines released, output flushed).
  // last_tick: the script's last tick. false: a fatal fault, already said on
  // the log; the exit status is 1 and nothing else is printed.
  virtual bool stop(Tick last_tick) = 0;
  // The output is intact: every write and the final flush succeeded.
  virtual bool output_ok() const = 0;
  // What "mien: ..." says when it is not.
  virtual const char* write_failure() const = 0;
  // The closing line without "mien: ", or "" for none. frames: the frames
  // handed to sink().
  virtual std::string summary(bool stopped, std::uint32_t frames) const = 0;
  // A write still blocked in the kernel: the process must leave without
  // destroying the device.
  virtual bool stuck() const { return false; }
  // The capture stand-in could not write (the capture is then not kept).
  virtual bool capture_failed() const { return false; }
};

// One opener per transport. nullptr: could not open; exit_code says why
// (kExitFailure with a line on context.err).
using BackendOpener = std::unique_ptr<RigBackend> (*)(const BackendContext& context, int& exit_code);

std::unique_ptr<RigBackend> open_hid_backend(const BackendContext& context, int& exit_code);
std::unique_ptr<RigBackend> open_led_backend(const BackendContext& context, int& exit_code);
std::unique_ptr<RigBackend> open_maestro_backend(const BackendContext& context, int& exit_code);
std::unique_ptr<RigBackend> open_pca9685_backend(const BackendContext& context, int& exit_code);
// sim and file boards: CSV frames (stdout, or the capture).
std::unique_ptr<RigBackend> open_csv_backend(const BackendContext& context, int& exit_code);

}  // namespace mien::rig
