// A script made ready to play, for every command that turns a script into
// frames (frames, render, plot, export, stream, compile): parsed, its speech
// resolved and the plan rehearsed through the engine, so a command writes
// nothing unless the run will succeed.
#pragma once
#include <ostream>
#include <string>

#include "mien/firmware/exit_codes.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/hal/clock.hpp"
#include "mien/hal/frame_sink.hpp"

namespace mien::compose {

// The exit statuses (mien/firmware/exit_codes.hpp), by their front-end names.

struct LoadedScript {
  script::Script script;
  SpeechResult speech;  // the utterances' segments (and audio with SpeechOptions::audio)
};

// Loads path. On bad input prints one `FILE:LINE:COL: error: ...` line per
// problem to err and returns firmware::kExitBadInput; warnings go to err as well.
int load_for_run(const std::string& path, const SpeechOptions& options, LoadedScript& out, std::ostream& err);

// Whether load_for_run also prints the script's notes (Script::notes: not
// problems, e.g. generated movements dropped) as `FILE: note: ...` lines on
// err. Off by default; the CLI's `--verbose` turns it on for the process.
void set_verbose(bool on);
// The notes as load_for_run prints them: one `FILE: note: ...` line each.
void print_notes(const std::string& path, const script::Script& script, std::ostream& err);

// Plays a loaded script from tick 0 to its last tick into sink, on an
// engine configured from the script. A failure here after load_for_run is an
// internal error (the rehearsal admitted the same plan). observer, when
// given, watches the engine's ticks (`mien trace`).
firmware::RunResult play(const script::Script& script, hal::FrameSink& sink, EngineObserver* observer = nullptr);

// The same in real time: one frame per output tick from clock
// (firmware::run_paced; its PaceStats say how well the deadlines were kept).
firmware::PacedResult play_paced(const script::Script& script, hal::FrameSink& sink, hal::Clock& clock);

}  // namespace mien::compose
