#include "commands/hardware.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "mien/rig/board.hpp"
#include "mien/compose/session.hpp"
#include "mien/hal/capture.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/hal/gpiod_lines.hpp"
#include "mien/hal/hidapi_device.hpp"
#include "mien/hal/steady_clock.hpp"
#include "mien/rig/hid_link.hpp"
#include "mien/rig/hid_writer.hpp"
#include "mien/rig/led_output.hpp"
#include "mien/rig/servo_output.hpp"
#include "commands/stream_pacing.hpp"

#ifndef MIEN_BOARDS_DIR
#define MIEN_BOARDS_DIR "boards"
#endif

namespace mien::cli {

using compose::play;
namespace {

using firmware::kExitBadInput;
using firmware::kExitFailure;
using firmware::kExitOk;
using firmware::kExitInterrupted;

std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int) { g_stop.store(true); }

std::string boards_dir() {
  const char* env = std::getenv("MIEN_BOARDS_DIR");
  return env != nullptr && env[0] != '\0' ? env : MIEN_BOARDS_DIR;
}

}  // namespace

// A path to a board.toml, a folder holding one, or a board name: a build
// target under boards/ or an attached rig under boards/rigs/.
bool resolve_board(const std::string& b, std::string& path, std::ostream& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(b, ec)) {
    path = b;
    return true;
  }
  if (fs::is_regular_file(fs::path(b) / "board.toml", ec)) {
    path = (fs::path(b) / "board.toml").string();
    return true;
  }
  const fs::path homes[] = {fs::path(boards_dir()), fs::path(boards_dir()) / "rigs"};
  for (const fs::path& home : homes) {
    const fs::path named = home / b / "board.toml";
    if (fs::is_regular_file(named, ec)) {
      path = named.string();
      return true;
    }
  }
  std::string known;
  for (const fs::path& home : homes)
    for (const auto& e : fs::directory_iterator(home, ec))
      if (fs::is_regular_file(e.path() / "board.toml", ec))
        known += (known.empty() ? "" : ", ") + e.path().filename().string();
  err << "mien: error: no board '" << b << "' (not a board.toml, nor a folder of " << boards_dir() << " or "
      << (homes[1]).string() << "); boards: " << (known.empty() ? "none found" : known) << '\n';
  return false;
}

bool load_board(const std::string& path, rig::BoardConfig& config, std::ostream& err) {
  auto board = rig::read_board(path);
  if (!board) {
    for (const Diagnostic& d : board.error()) err << format_diagnostic(path, d) << '\n';
    return false;
  }
  config = std::move(board).value();
  return true;
}

namespace {

// OUT.partial, renamed to OUT when the run succeeded.
class CaptureFile {
 public:
  explicit CaptureFile(std::string out) : out_(std::move(out)), partial_(out_ + ".partial") {}
  ~CaptureFile() { discard(); }
  bool open(std::ostream& err) {
    file_ = std::fopen(partial_.c_str(), "wb");
    if (file_ == nullptr) err << "mien: cannot write " << out_ << '\n';
    return file_ != nullptr;
  }
  std::FILE* get() const { return file_; }
  bool commit(std::ostream& err) {
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    std::error_code ec;
    if (ok) std::filesystem::rename(partial_, out_, ec);
    if (!ok || ec) {
      err << "mien: cannot write " << out_ << '\n';
      discard();
      return false;
    }
    committed_ = true;
    return true;
  }
  void discard() {
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    if (!committed_) std::filesystem::remove(partial_, ec);
  }

 private:
  std::string out_, partial_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

struct InterruptGuard {
  InterruptGuard() {
    g_stop.store(false);
    previous_int = std::signal(SIGINT, on_interrupt);
    previous_term = std::signal(SIGTERM, on_interrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
  }
  void (*previous_int)(int);
  void (*previous_term)(int);
};

int stream_hid(const rig::BoardConfig& b, const compose::LoadedScript& loaded, const HardwareCommands& c,
               hal::Clock& clock, CaptureFile* capture, std::ostream& err) {
  rig::LinkLog log(err);
  rig::HidLinkOptions options;
  options.vendor_id = b.hid.vendor_id;
  options.product_id = b.hid.product_id;
  options.serial = b.hid.serial;
  options.require_hardware = c.require_hardware;
  const std::vector<std::uint16_t> failsafe = rig::failsafe_table(b.servos);
  options.channels_needed = failsafe.size();
  std::unique_ptr<hal::HidCaptureDevice> captured;
  std::unique_ptr<hal::HidapiDevice> hidapi;
  hal::HidDevice* device = nullptr;
  if (capture != nullptr) {
    hal::hidp::DeviceInfo info;
    info.channels = static_cast<std::uint8_t>(failsafe.size());
    const hal::hidp::Report feature = hal::hidp::encode_feature(info);
    captured = std::make_unique<hal::HidCaptureDevice>(capture->get(),
                                                       std::vector<std::uint8_t>(feature.begin(), feature.end()));
    options.vendor_id = options.product_id = 0;
    device = captured.get();
  } else {
    hidapi = std::make_unique<hal::HidapiDevice>();
    device = hidapi.get();
  }
  rig::HidLink link(*device, clock, options, failsafe, log);
  link.ensure_connected();  // before the writer thread: --require-hardware fails here, nothing sent
  if (link.fatal()) return kExitFailure;
  rig::HidWriter writer(link, log, capture == nullptr);
  rig::ServoOutput servos(b, link, writer);
  PacedSink paced(servos, clock, loaded.script.config.tick_hz, b.tick_hz, g_stop);
  const firmware::RunResult r = compose::play(loaded.script, paced);
  const bool failsafe_sent = writer.finish(static_cast<std::uint32_t>(loaded.script.last_tick), 1000);
  if (link.fatal()) return kExitFailure;
  if (!ok(r.status)) {
    err << "mien: internal error: " << status_name(r.status) << " after validation\n";
    return kExitFailure;
  }
  std::ostringstream summary;
  summary << "mien: " << (g_stop.load() ? "stopped" : "streamed") << ": " << link.frames_sent() << " frames sent, "
          << writer.dropped_stalled() << " dropped by write stalls, " << link.frames_dropped_disconnected()
          << " dropped while disconnected, " << link.reconnects() << " reconnects; failsafe "
          << (failsafe_sent ? "sent"
              : link.frames_sent() == 0 ? "not needed (never armed)"
                                        : "not sent (the device's watchdog takes over)");
  err << summary.str() << '\n';
  if (writer.stuck()) {
    // A write still blocked in the kernel (~5 s timeout) uses the link and
    // the device: leave without destroying them.
    err << std::flush;
    std::_Exit(g_stop.load() ? kExitInterrupted : kExitFailure);
  }
  if (capture != nullptr && (captured->failed() || !capture->commit(err))) return kExitFailure;
  return g_stop.load() ? kExitInterrupted : kExitOk;
}

int stream_led(const rig::BoardConfig& b, const compose::LoadedScript& loaded, hal::Clock& clock,
               CaptureFile* capture, std::ostream& err) {
  std::unique_ptr<hal::GpioCaptureLines> captured;
  std::unique_ptr<hal::GpiodLines> gpiod;
  hal::GpioLines* lines = nullptr;
  if (capture != nullptr) {
    captured = std::make_unique<hal::GpioCaptureLines>(capture->get());
    lines = captured.get();
  } else {
    gpiod = std::make_unique<hal::GpiodLines>();
    lines = gpiod.get();
  }
  rig::LedOutput led(b, *lines);
  if (!led.start(err)) {
    if (capture == nullptr) {
      std::string seen;
      for (const auto& chip : hal::list_gpio_chips()) seen += (seen.empty() ? "" : ", ") + chip.name + " [" + chip.label + "]";
      err << "mien: GPIO chips seen: " << (seen.empty() ? "none" : seen) << '\n';
    }
    return kExitFailure;
  }
  PacedSink paced(led, clock, loaded.script.config.tick_hz, b.tick_hz, g_stop);
  const firmware::RunResult r = compose::play(loaded.script, paced);
  const std::size_t writes = led.gpio_writes();
  led.stop();  // blank, shut down, release the lines: at the end and on Ctrl-C alike
  if (!ok(r.status)) {
    err << "mien: internal error: " << status_name(r.status) << " after validation\n";
    return kExitFailure;
  }
  if (r.sink_failed && !g_stop.load()) {
    err << "mien: GPIO write failed\n";
    return kExitFailure;
  }
  err << "mien: " << (g_stop.load() ? "stopped" : "streamed") << ": " << paced.presented() << " frames, " << writes
      << " GPIO writes; LEDs blanked, lines released\n";
  if (capture != nullptr && (captured->failed() || !capture->commit(err))) return kExitFailure;
  return g_stop.load() ? kExitInterrupted : kExitOk;
}

// sim and file boards: CSV frames at the board's rate (the sim renderer is
// wired to its board by the simulator's own commands).
int stream_csv(const rig::BoardConfig& b, const compose::LoadedScript& loaded, hal::Clock& clock,
               CaptureFile* capture, std::ostream& err) {
  std::FILE* out = capture != nullptr ? capture->get() : stdout;
  hal::CsvFrameSink csv(out, loaded.script.config.tick_hz);
  if (!csv.write_header()) {
    err << "mien: cannot write the frames\n";
    return kExitFailure;
  }
  PacedSink paced(csv, clock, loaded.script.config.tick_hz, b.tick_hz, g_stop);
  const firmware::RunResult r = compose::play(loaded.script, paced);
  if (!ok(r.status)) {
    err << "mien: internal error: " << status_name(r.status) << " after validation\n";
    return kExitFailure;
  }
  if ((r.sink_failed && !g_stop.load()) || std::fflush(out) != 0) {
    err << "mien: cannot write the frames\n";
    return kExitFailure;
  }
  if (capture != nullptr && !capture->commit(err)) return kExitFailure;
  return g_stop.load() ? kExitInterrupted : kExitOk;
}

int command_stream(const HardwareCommands& c) {
  std::ostream& err = std::cerr;
  std::string board_path;
  if (!resolve_board(c.board_name, board_path, err)) return kExitBadInput;
  rig::BoardConfig b;
  if (!load_board(board_path, b, err)) return kExitBadInput;
  compose::LoadedScript loaded;
  if (const int code = compose::load_for_run(c.file, {}, loaded, err); code != kExitOk) return code;

  std::unique_ptr<CaptureFile> capture;
  if (!c.capture.empty()) {
    capture = std::make_unique<CaptureFile>(c.capture);
    if (!capture->open(err)) return kExitFailure;
  }
  // Capturing runs on simulated time unless --realtime: the file is the same either way.
  SimulatedClock simulated;
  hal::SteadyClock steady;
  hal::Clock& clock = (capture != nullptr && !c.realtime) ? static_cast<hal::Clock&>(simulated) : steady;
  InterruptGuard guard;
  switch (b.transport) {
    case rig::Transport::hid: return stream_hid(b, loaded, c, clock, capture.get(), err);
    case rig::Transport::led_gpio: return stream_led(b, loaded, clock, capture.get(), err);
    case rig::Transport::sim:
    case rig::Transport::file: return stream_csv(b, loaded, clock, capture.get(), err);
    case rig::Transport::semihosting:
      err << "mien: board " << b.name << " runs bare metal and plays a cue from its flash; build its image with "
          << "the cortex-m4 preset (docs/cue-format.md), there is nothing to stream to\n";
      return kExitBadInput;
  }
  return kExitFailure;
}

std::string hex4(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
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
  std::fwrite(text.data(), 1, text.size(), stdout);
  return std::fflush(stdout) == 0 ? kExitOk : kExitFailure;
}

int command_board_check(const std::string& path) {
  rig::BoardConfig b;
  if (!load_board(path, b, std::cerr)) return kExitBadInput;
  std::string what;
  if (b.transport == rig::Transport::hid) what = ", " + std::to_string(b.servos.size()) + " servos";
  if (b.transport == rig::Transport::led_gpio) what = ", " + std::to_string(b.led.chain.size()) + " MAX7219 modules";
  std::printf("%s: ok: board '%s', transport %s, %u Hz%s\n", path.c_str(), b.name.c_str(),
              rig::transport_name(b.transport), b.tick_hz, what.c_str());
  return std::fflush(stdout) == 0 ? kExitOk : kExitFailure;
}

}  // namespace

void register_hardware_commands(CLI::App& app, HardwareCommands& c) {
  c.stream = app.add_subcommand("stream", "play a script in real time through a board's output (HID servos, LED face)");
  c.stream->add_option("FILE", c.file, "script in the paper's markup")->required();
  c.stream->add_option("--board", c.board_name, "board name (boards/NAME/board.toml) or a board.toml path (default sim)");
  c.stream->add_option("--capture", c.capture,
                       "write what would go to the hardware to this file instead (HID reports or GPIO changes)");
  c.stream->add_flag("--realtime", c.realtime, "pace a capture in real time (default: simulated time)");
  c.stream->add_flag("--require-hardware", c.require_hardware, "exit 1 if the device is absent instead of waiting");
  c.devices = app.add_subcommand("devices", "list HID devices and GPIO chips with their named lines");
  c.board = app.add_subcommand("board", "board files");
  c.board_check = c.board->add_subcommand("check", "validate a board.toml");
  c.board_check->add_option("FILE", c.file, "the board.toml")->required();
  c.board->require_subcommand(1);
}

int run_hardware_commands(const HardwareCommands& c) {
  if (*c.stream) return command_stream(c);
  if (*c.devices) return command_devices();
  if (*c.board_check) return command_board_check(c.file);
  return -1;
}

}  // namespace mien::cli
