// `mien serve`: one long-running engine that takes requests (say, markup,
// look, interrupt, state) as NDJSON and answers with events (docs/live.md).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>

namespace mien::cli {

// Options registered in main.cpp.
struct ServeCommand {
  std::string board = "sim";
  bool stdio = false;
  std::string listen;
  std::string token;
  bool headless = false;
  std::string record;
  std::string replay;
  std::string frames;
  std::uint64_t seed = 0;
  int tick_hz = 100;
  bool no_auto_signals = false;
  bool no_idle = false;
  std::string capture;           // a rig's output to FILE instead of the hardware
  bool require_hardware = false;
  bool no_audio = false;
  std::string realtime = "auto";  // auto, on, off (live::parse_realtime)
};

// Exit status: 0 after the input ends and everything queued has played;
// 2 bad options or an unreadable recording; 1 could not write (or the rig
// failed); 130 Ctrl-C on a rig (its failsafe sent).
int run_serve(const ServeCommand& command, std::ostream& err);

}  // namespace mien::cli
