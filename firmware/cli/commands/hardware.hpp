// The hardware subcommands of `mien` (options registered in main.cpp):
//   mien stream FILE [--board B] [--capture OUT] [--realtime] [--require-hardware]
//   mien devices
//   mien board check FILE
#pragma once
#include <string>

namespace mien::rig {
struct RigOptions;
}  // namespace mien::rig

namespace mien::cli {

// Where a rig's output goes, as `mien stream` and `mien servo` take it.
struct RigOutput {
  std::string board;    // a name under boards/ (or boards/rigs), or a board.toml path
  std::string capture;  // non-empty: write what would go to the device to this file
  bool realtime = false;
  bool require_hardware = false;
};

// The rig's options for output at engine_hz frames a second.
rig::RigOptions rig_options(const RigOutput& output, unsigned engine_hz);

struct HardwareCommands {
  enum class Which { none, stream, devices, board_check };
  Which which = Which::none;
  std::string file;
  RigOutput output{"sim", {}, false, false};
};

// The exit status of whichever hardware subcommand was given, or -1 if none.
int run_hardware_commands(const HardwareCommands& commands);

}  // namespace mien::cli
