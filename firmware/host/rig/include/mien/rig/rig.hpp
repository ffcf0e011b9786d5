// The one seam between a script's frames and whatever a board has attached:
// open_rig(board, options) is a FrameSink for firmware::run_paced, the same
// for every transport (HID servos, the LED face, CSV for sim and file
// boards; each a backend, rig_backend.hpp). It owns what the transports
// share: the run's clock (the steady clock, or simulated time for a capture
// unless realtime), the capture file (OUT.partial, renamed when the run
// succeeds), Ctrl-C and SIGTERM (the next write returns false), the
// conversion from the engine's rate to the board's (RateConverter), and the
// end: the hardware made safe, the summary line, the exit status.
#pragma once
#include <atomic>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include "mien/firmware/exit_codes.hpp"
#include "mien/firmware/rate_converter.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/hal/frame_sink.hpp"
#include "mien/hal/simulated_clock.hpp"
#include "mien/hal/steady_clock.hpp"
#include "mien/rig/board.hpp"
#include "mien/rig/rig_backend.hpp"

namespace mien::rig {

// NAME: a path to a board.toml, a folder holding one, or a board name: a
// build target under the boards folder or an attached rig under its rigs/
// ($MIEN_BOARDS_DIR, else the source tree's boards/). false: one line on err
// listing the boards there are.
bool find_board(const std::string& name, std::string& path, std::ostream& err);
// Reads and checks the board file; false: one FILE:LINE:COL: error line per problem on err.
bool load_board(const std::string& path, BoardConfig& board, std::ostream& err);

struct RigOptions {
  unsigned engine_hz = 100;     // the script's tick rate
  std::string capture;          // "": the hardware; else write what would go to it to this file
  bool realtime = false;        // pace a capture on the steady clock (default: simulated time)
  bool require_hardware = false;
};

class CaptureFile;

class Rig final : public hal::FrameSink {
 public:
  // Opens it; open_status() says whether that worked (use open_rig).
  Rig(const BoardConfig& board, const RigOptions& options, std::ostream& err);
  ~Rig();
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  // false once interrupted, or when the backend failed: the run stops.
  bool write(const Frame& frame) override;
  // The clock to run on.
  hal::Clock& clock() { return *clock_; }
  // Ctrl-C or SIGTERM arrived.
  bool stopped() const;
  // After the run: the hardware made safe, the closing lines, the capture
  // committed; the exit status (kExitInterrupted when stopped).
  int finish(const firmware::RunResult& run, Tick last_tick);
  int open_status() const { return open_status_; }

 private:
  int open(const BoardConfig& board, const RigOptions& options);

  std::ostream& err_;
  int open_status_ = firmware::kExitOk;
  std::unique_ptr<CaptureFile> capture_;
  hal::SimulatedClock simulated_;
  hal::SteadyClock steady_;
  hal::Clock* clock_ = nullptr;
  std::unique_ptr<RigBackend> backend_;
  std::unique_ptr<firmware::RateConverter> converter_;
  void (*previous_int_)(int) = nullptr;
  void (*previous_term_)(int) = nullptr;
};

struct OpenedRig {
  std::unique_ptr<Rig> rig;  // nullptr: not opened, exit_code says why (the lines are on err)
  int exit_code = firmware::kExitOk;
};

// Opens the board's output (or its capture). A bare-metal board has nothing
// to stream to: kExitBadInput.
OpenedRig open_rig(const BoardConfig& board, const RigOptions& options, std::ostream& err);

}  // namespace mien::rig
