// The simulator's subcommands (render, plot, play): each registers its
// options on the CLI app and runs when chosen. Exit codes as in
// mien/compose/session.hpp.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "mien/compose/session.hpp"
#include "mien/hal/sim_sink.hpp"

// CLI11 only where the options are declared (render.cpp, plot.cpp, play.cpp):
// it costs seconds in every source that includes it (docs/performance.md).
namespace CLI {
class App;
class Option;
}  // namespace CLI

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

class RenderCommand {
 public:
  explicit RenderCommand(CLI::App& app);
  bool chosen() const;
  int run(std::ostream& out, std::ostream& err);

 private:
  CLI::App* sub_;
  std::string file_, dir_, size_;
  CLI::Option* size_option_ = nullptr;
  unsigned fps_ = 0;
  std::size_t contact_frames_ = 12;
  std::string board_;   // --board: a rig's preview (render_board.hpp)
  bool stills_ = false;  // --stills: one still per event (render_stills.hpp)
};

class PlotCommand {
 public:
  explicit PlotCommand(CLI::App& app);
  bool chosen() const;
  int run(std::ostream& err);

 private:
  CLI::App* sub_;
  std::string file_, params_, output_, size_ = "900x420", trace_;
};

class PlayCommand {
 public:
  explicit PlayCommand(CLI::App& app);
  bool chosen() const;
  int run(std::ostream& out, std::ostream& err);

 private:
  CLI::App* sub_;
  std::string file_, size_;
  CLI::Option* size_option_ = nullptr;
  double quit_after_ = -1;
  bool exit_at_end_ = false;
  bool report_ = false;
};

}  // namespace mien::cli
