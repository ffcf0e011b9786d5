#include "commands/hardware.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "mien/compose/session.hpp"
#include "mien/hal/gpiod_lines.hpp"
#include "mien/hal/hidapi_device.hpp"
#include "mien/hal/libserialport_port.hpp"
#include "mien/rig/board.hpp"
#include "mien/rig/rig.hpp"

namespace mien::cli {

namespace {

using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;

// Real time through the board's rig (mien/rig/rig.hpp): the loop paces, the rig writes.
int command_stream(const HardwareCommands& c) {
  std::ostream& err = std::cerr;
  std::string board_path;
  if (!rig::find_board(c.output.board, board_path, err)) return kExitBadInput;
  rig::BoardConfig b;
  if (!rig::load_board(board_path, b, err)) return kExitBadInput;
  compose::LoadedScript loaded;
  if (const int code = compose::load_for_run(c.file, {}, loaded, err); code != kExitOk) return code;
  const rig::OpenedRig opened = rig::open_rig(b, rig_options(c.output, loaded.script.config.tick_hz), err);
  if (opened.rig == nullptr) return opened.exit_code;
  const firmware::PacedResult r = compose::play_paced(loaded.script, *opened.rig, opened.rig->clock());
  return opened.rig->finish(r.run, loaded.script.last_tick);
}

std::string hex4(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
}

// Serial ports: a Maestro by its USB ids (its command port is the first of its two).
std::string serial_listing() {
  const auto ports = hal::list_serial_ports();
  std::string text, others;
  for (const auto& p : ports) {
    const std::string model = hal::maestro_model_name(p.vendor_id, p.product_id);
    const bool usb = p.vendor_id != 0 || p.product_id != 0;
    const bool can_open = ::access(p.path.c_str(), R_OK | W_OK) == 0;
    const std::string line =
        "  " + p.path + "  " + (usb ? hex4(p.vendor_id) + ":" + hex4(p.product_id) : std::string("(not USB)")) + "  " +
        (model.empty() ? (p.description.empty() ? "?" : p.description) : "Pololu " + model) +
        (p.serial.empty() ? "" : "  serial " + p.serial) +
        "  can open: " + (can_open ? "yes" : "no (permission denied: 'sudo usermod -aG dialout $USER')") + "\n";
    (model.empty() ? others : text) += line;
  }
  std::string out = text.empty() ? "no Maestro serial ports found\n"
                                  : "Maestro serial ports (transport maestro; its command port is the first of its two):\n" +
                                        text;
  if (!others.empty()) out += "other serial ports:\n" + others;
  return out;
}

// /dev/<prefix>* nodes (I2C buses, SPI devices), sorted, with whether this user may open them.
std::string bus_listing(const std::string& prefix, const std::string& what, const std::string& hint) {
  std::vector<std::string> nodes;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0) nodes.push_back(e.path().string());
  }
  std::sort(nodes.begin(), nodes.end());
  if (nodes.empty()) return "no " + what + " found (" + hint + ")\n";
  std::string text = what + ":\n";
  for (const auto& n : nodes)
    text += "  " + n + "  can open: " + (::access(n.c_str(), R_OK | W_OK) == 0 ? "yes" : "no (permission denied)") + "\n";
  return text;
}

int command_devices() {
  hal::HidapiDevice hid;
  const auto devices = hid.enumerate(0, 0);
  std::string text;
  if (devices.empty()) {
    text += "no HID devices found\n";
  } else {
    text += "HID devices:\n";
    for (const auto& d : devices) {
      const hal::HidError e = hid.open(d.path);
      hid.close();
      text += "  " + hex4(d.vendor_id) + ":" + hex4(d.product_id) + "  " + d.path + "  " +
              (d.manufacturer.empty() ? "?" : d.manufacturer) + "  " + (d.product.empty() ? "?" : d.product) +
              "  can open: " + (e == hal::HidError::none ? "yes" : std::string("no (") + hal::hid_error_name(e) + ")") +
              "\n";
    }
  }
  const auto chips = hal::list_gpio_chips();
  if (chips.empty()) {
    text += "no GPIO chips found\n";
  } else {
    text += "GPIO chips:\n";
    for (const auto& chip : chips) {
      text += "  " + chip.name + " [" + chip.label + "] " + std::to_string(chip.line_names.size()) + " lines:";
      std::size_t named = 0;
      for (std::size_t i = 0; i < chip.line_names.size(); ++i) {
        if (chip.line_names[i].empty()) continue;
        text += " " + chip.line_names[i];
        ++named;
      }
      if (named == 0) text += " (none named)";
      text += "\n";
    }
  }
  text += serial_listing() + bus_listing("i2c-", "I2C buses", "i2c-dev not loaded, or I2C not enabled") +
          bus_listing("spidev", "SPI devices", "SPI not enabled");
  std::fwrite(text.data(), 1, text.size(), stdout);
  return std::fflush(stdout) == 0 ? kExitOk : kExitFailure;
}

int command_board_check(const std::string& path) {
  rig::BoardConfig b;
  if (!rig::load_board(path, b, std::cerr)) return kExitBadInput;
  std::string what;
  if (rig::drives_servos(b.transport)) what = ", " + std::to_string(b.servos.size()) + " servos";
  if (b.transport == rig::Transport::led_gpio) what = ", " + std::to_string(b.led.chain.size()) + " MAX7219 modules";
  std::printf("%s: ok: board '%s', transport %s, %u Hz%s\n", path.c_str(), b.name.c_str(),
              rig::transport_name(b.transport), b.tick_hz, what.c_str());
  return std::fflush(stdout) == 0 ? kExitOk : kExitFailure;
}

}  // namespace

rig::RigOptions rig_options(const RigOutput& output, unsigned engine_hz) {
  rig::RigOptions options;
  options.engine_hz = engine_hz;
  options.capture = output.capture;
  options.realtime = output.realtime;
  options.require_hardware = output.require_hardware;
  return options;
}

int run_hardware_commands(const HardwareCommands& c) {
  switch (c.which) {
    case HardwareCommands::Which::stream: return command_stream(c);
    case HardwareCommands::Which::devices: return command_devices();
    case HardwareCommands::Which::board_check: return command_board_check(c.file);
    case HardwareCommands::Which::none: break;
  }
  return -1;
}

}  // namespace mien::cli
