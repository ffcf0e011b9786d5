// The runners of `mien serve`: one long-running engine fed by a Session.
//  * live: the paced tick loop (firmware::run_paced on the LivePlanSource)
//    on its own thread, the session on the caller's, requests from a file
//    descriptor (stdin), events to a FILE (stdout);
//  * replay: a recorded session (--record) stepped as fast as the engine
//    goes, each request handed over at its recorded tick, so the frames are
//    the live run's bit for bit (docs/live.md, "Record and replay").
#pragma once
#include <cstdio>
#include <ostream>
#include <string>

#include "mien/hal/frame_sink.hpp"
#include "mien/live/net.hpp"
#include "mien/live/realtime.hpp"
#include "mien/live/session.hpp"

namespace mien::live {

struct ServeOptions {
  SessionOptions session;
  std::string record;  // --record FILE: every request line with its tick
  std::string frames;  // --frames FILE: every frame shown, as `mien frames` CSV
  // The board's sink (a rig from open_rig, the sim window), not owned: live,
  // written on a thread of its own (board_output.hpp); a replay writes it in line.
  hal::FrameSink* board = nullptr;
  bool audio = true;         // live: say's samples to the sound device (speech_audio.hpp)
  Tick* end_tick = nullptr;  // set to the last tick shown (a rig's finish takes it)
  // live: --realtime (realtime.hpp); the OS's calls through realtime_os
  // (nullptr: the system's; a test's fake otherwise).
  RealtimeMode realtime = RealtimeMode::off;
  RealtimeOs* realtime_os = nullptr;
};

// Requests from in_fd until end of input, then until everything queued has
// played. Returns the process exit status.
int serve_live(const ServeOptions& options, int in_fd, std::FILE* out, std::ostream& err);

// TCP and WebSocket clients on listen's address until SIGINT or SIGTERM
// (listen.take_signals; else until the board stops, a rig's Ctrl-C),
// then until everything queued has played. The port chosen is printed on
// err ("mien serve: listening on ADDRESS:PORT") once requests may come.
int serve_listen(const ServeOptions& options, const ListenOptions& listen, std::ostream& err);

// A recorded session from path; events to out, frames to options.frames.
int serve_replay(const ServeOptions& options, const std::string& path, std::FILE* out, std::ostream& err);

}  // namespace mien::live
