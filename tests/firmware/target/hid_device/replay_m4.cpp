// The Cortex-M4 half of the device-core comparison: reads a HID capture
// from the host through semihosting, replays it into the bare device core
// (firmware/target/hid_device, no emulator around it) and prints what the
// device reports; the test compares this with the host emulator's output
// byte for byte. Command line (qemu -semihosting-config ...,arg=...):
//   NAME CAPTURE [FLIP_BIT]
#include <cstdint>

#include "mien/hal/semihosting.hpp"
#include "mien/hid_device/device_core.hpp"
#include "replay.hpp"

namespace {

namespace sh = mien::hal::semihosting;
namespace hr = mien::test::hid_replay;

// A minute of 50 Hz reports; a longer capture is an error, not a truncation.
constexpr std::size_t kCaptureCapacity = 64 * 50 * 60;
std::uint8_t g_capture[kCaptureCapacity];
char g_command_line[256];

mien::hid_device::DeviceSettings settings() {
  mien::hid_device::DeviceSettings s;
  s.watchdog_ms = hr::kWatchdogMs;
  return s;
}
mien::hid_device::DeviceCore<hr::kChannels> g_core(settings());

struct CoreDevice {
  void write(const std::uint8_t* data, std::size_t size, std::uint32_t now_us) {
    (void)g_core.on_output_report(data, size, now_us);
  }
  bool next_report(mien::hal::hidp::Report& r, std::uint32_t now_us) { return g_core.next_input_report(r, now_us); }
  std::uint16_t output(std::size_t c) { return g_core.output(c); }
  std::size_t refused() const { return g_core.refused_reports(); }
};

}  // namespace

int main() {
  sh::command_line(g_command_line, sizeof g_command_line);
  const hr::Arguments args = hr::parse_arguments(g_command_line);
  if (args.capture == nullptr) {
    sh::write("usage: NAME CAPTURE [FLIP_BIT]\n", sh::Stream::err);
    return 2;
  }
  const std::int32_t handle = sh::open_for_reading(args.capture);
  if (handle < 0) {
    sh::write("cannot open the capture\n", sh::Stream::err);
    return 2;
  }
  std::size_t size = 0;
  for (std::size_t n = 1; n > 0 && size < kCaptureCapacity; size += n)
    n = sh::read(handle, g_capture + size, kCaptureCapacity - size);
  std::uint8_t probe = 0;
  const bool too_long = size == kCaptureCapacity && sh::read(handle, &probe, 1) == 1;
  sh::close(handle);
  if (too_long || size == 0) {
    sh::write("capture empty or longer than a minute\n", sh::Stream::err);
    return 2;
  }
  if (args.flip >= 0) hr::flip_bit(g_capture, size, static_cast<std::size_t>(args.flip));
  g_core.set_limits(0, {mien::hid_device::ChannelLimits{}.min_qus, hr::kJawMaxQus});
  CoreDevice dev;
  auto out = [](std::string_view s) { sh::write(s); };
  hr::replay(g_capture, size, dev, out);
  return 0;
}
