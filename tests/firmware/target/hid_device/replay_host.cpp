// The host half of the device-core comparison: replays a HID capture into
// the HID emulator (hal/hid/fake, built on firmware/target/hid_device) on a
// fake clock and prints what the device reports. Usage:
//   mien_hid_device_replay CAPTURE [FLIP_BIT] > expected.txt
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "fake_clock.hpp"
#include "mien/hal/hid_emulator.hpp"
#include "replay.hpp"

namespace {

namespace hr = mien::test::hid_replay;

struct EmulatorDevice {
  mien::test::FakeClock clock;
  mien::hal::HidEmulator emulator{clock, info()};

  static mien::hal::hidp::DeviceInfo info() {
    mien::hal::hidp::DeviceInfo i;
    i.channels = hr::kChannels;
    i.watchdog_ms = hr::kWatchdogMs;
    return i;
  }
  void set_time(std::uint32_t now_us) { clock.advance_us(now_us - clock.now_us()); }
  void write(const std::uint8_t* data, std::size_t size, std::uint32_t now_us) {
    set_time(now_us);
    (void)emulator.write(data, size);
  }
  bool next_report(mien::hal::hidp::Report& r, std::uint32_t now_us) {
    set_time(now_us);
    return emulator.read(r.data(), r.size(), 0).bytes == static_cast<int>(r.size());
  }
  std::uint16_t output(std::size_t c) { return emulator.channels().at(c); }
  std::size_t refused() const { return emulator.decode_errors(); }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: mien_hid_device_replay CAPTURE [FLIP_BIT]\n";
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<std::uint8_t> capture((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.is_open() || capture.empty()) {
    std::cerr << "mien_hid_device_replay: cannot read " << argv[1] << "\n";
    return 2;
  }
  if (argc >= 3) hr::flip_bit(capture.data(), capture.size(), std::stoul(argv[2]));
  EmulatorDevice dev;
  if (dev.emulator.open(dev.emulator.enumerate(0, 0).at(0).path) != mien::hal::HidError::none) return 1;
  dev.emulator.set_limits(0, {mien::hid_device::ChannelLimits{}.min_qus, hr::kJawMaxQus});
  std::string text;
  auto out = [&](std::string_view s) { text += s; };
  hr::replay(capture.data(), capture.size(), dev, out);
  std::cout << text;
  return 0;
}
