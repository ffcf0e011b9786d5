// The hardware subcommands of `mien`, registered from main.cpp:
//   mien stream FILE [--board B] [--capture OUT] [--realtime] [--require-hardware]
//   mien devices
//   mien board check FILE
#pragma once
#include <string>

#include <CLI/CLI.hpp>

namespace mien::cli {

struct HardwareCommands {
  CLI::App* stream = nullptr;
  CLI::App* devices = nullptr;
  CLI::App* board = nullptr;
  CLI::App* board_check = nullptr;
  std::string file;
  std::string board_name = "sim";
  std::string capture;
  bool realtime = false;
  bool require_hardware = false;
};

// Adds the subcommands; options land in commands (which must outlive parsing).
void register_hardware_commands(CLI::App& app, HardwareCommands& commands);
// The exit status of whichever hardware subcommand was given, or -1 if none.
int run_hardware_commands(const HardwareCommands& commands);

}  // namespace mien::cli
