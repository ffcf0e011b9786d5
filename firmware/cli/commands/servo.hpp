// `mien servo`: building and calibrating a servo rig, on every servo
// transport (hid, maestro, pca9685) and their captures:
//   mien servo set --board B CHANNEL PULSE_US [--hold S]   one servo to a pulse
//   mien servo sweep --board B CHANNEL [--speed US_PER_S]  min -> max -> back, slowly
//   mien servo center --board B [--hold S]                 every servo to neutral
// CHANNEL is a channel number or a servo's name. Every move goes through the
// rig (open_rig) as a script's frames do: the soft limits, the speed and
// acceleration limits, the re-arm, the failsafe at the end and on Ctrl-C.
// Options registered in main.cpp.
#pragma once
#include <string>

#include "commands/hardware.hpp"

namespace mien::cli {

struct ServoCommand {
  enum class Which { none, set, sweep, center };
  Which which = Which::none;
  RigOutput output;  // --board is required
  std::string channel;
  int pulse_us = 0;
  double hold_s = 1.0;
  unsigned speed_us_per_s = 200;
};

// The exit status, or -1 when `mien servo` was not given.
int run_servo_command(const ServoCommand& command);

}  // namespace mien::cli
