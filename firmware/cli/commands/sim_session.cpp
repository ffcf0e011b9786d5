// What the simulator's commands share: sizes, and frames through the sim
// backend (the same tick loop and FrameSink seam as every board).
#include <cstdlib>
#include <regex>
#include <sstream>

#include "commands/sim.hpp"
#include "mien/rig/rig.hpp"

namespace mien::cli {
namespace {

class CollectingDisplay final : public hal::SimDisplay {
 public:
  explicit CollectingDisplay(std::vector<hal::SimFrame>& out) : out_(out) {}
  bool show(const hal::SimFrame& frame) override {
    out_.push_back(frame);
    return true;
  }

 private:
  std::vector<hal::SimFrame>& out_;
};

}  // namespace

bool parse_size(const std::string& text, int& width, int& height, std::ostream& err) {
  static const std::regex kSize("([0-9]{1,5})x([0-9]{1,5})");
  std::smatch m;
  if (std::regex_match(text, m, kSize)) {
    width = std::atoi(m[1].str().c_str());
    height = std::atoi(m[2].str().c_str());
    if (width >= 16 && height >= 16 && width <= 8192 && height <= 8192) return true;
  }
  err << "mien: error: --size must be WIDTHxHEIGHT, each 16 to 8192 (e.g. 640x480), not '" << text << "'\n";
  return false;
}

bool collect_frames(const script::Script& script, unsigned fps, std::vector<hal::SimFrame>& out, std::ostream& err) {
  CollectingDisplay display(out);
  hal::SimFrameSink sink(script.config.tick_hz, fps, display);
  const firmware::RunResult r = compose::play(script, sink);
  if (!ok(r.status)) {
    err << "mien: internal error: the engine rejected a rehearsed plan\n";
    return false;
  }
  return true;
}

bool sim_defaults(SimDefaults& out, std::ostream& err) {
  std::string path;
  std::ostringstream not_found;  // no sim board: the built-in defaults, which are its values
  if (!rig::find_board("sim", path, not_found)) return true;
  rig::BoardConfig board;
  if (!rig::load_board(path, board, err)) return false;
  out.width = static_cast<int>(board.sim.width);
  out.height = static_cast<int>(board.sim.height);
  out.fps = board.sim.fps;
  return true;
}

}  // namespace mien::cli
