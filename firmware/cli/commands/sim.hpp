// The simulator's subcommands (render, plot, play): each registers its
// options on the CLI app and runs when chosen. Exit codes as in
// mien/compose/session.hpp.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "mien/compose/session.hpp"
#include "mien/hal/sim_sink.hpp"

namespace mien::cli {

// "WxH" → width, height in [16, 8192]; false (with a message) otherwise.
bool parse_size(const std::string& text, int& width, int& height, std::ostream& err);

// The script's frames through the sim backend at fps (every tick when fps is
// the tick rate). false: an internal error, reported on err.
bool collect_frames(const script::Script& script, unsigned fps, std::vector<hal::SimFrame>& out, std::ostream& err);

// What the simulator's commands take when no flag says otherwise: the sim
// board's [sim] table (boards/sim/board.toml). fps 0: one frame per tick.
struct SimDefaults {
  int width = 640, height = 480;
  unsigned fps = 0;
};
// false: the sim board file is broken (its errors are on err). Without a
// sim board at all the defaults above stand.
bool sim_defaults(SimDefaults& out, std::ostream& err);

// The commands' options, registered in main.cpp (the only source that
// compiles CLI11: it costs seconds in every source that includes it,
// docs/performance.md). size_given: --size was on the command line.
struct RenderOptions {
  std::string file, dir, size;
  bool size_given = false;
  unsigned fps = 0;
  std::size_t contact_frames = 12;
  std::string board;    // --board: a rig's preview (render_board.hpp)
  bool stills = false;  // --stills: one still per event (render_stills.hpp)
};
int run_render(const RenderOptions& o, std::ostream& out, std::ostream& err);

struct PlotOptions {
  std::string file, params, output, size = "900x420", trace;
};
int run_plot(const PlotOptions& o, std::ostream& err);

struct PlayOptions {
  std::string file, size;
  bool size_given = false;
  double quit_after = -1;
  bool exit_at_end = false;
  bool report = false;
};
int run_play(const PlayOptions& o, std::ostream& out, std::ostream& err);

}  // namespace mien::cli
