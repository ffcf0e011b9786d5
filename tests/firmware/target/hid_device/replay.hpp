// Replays a HID capture (64-byte output reports back to back, exactly as
// `mien stream --board hid-servo-head --capture` writes them) into a
// device, one report every period, as a host that dies halfway through:
// the second half (and the closing failsafe report) never comes, the line
// goes silent for longer than the watchdog, and the device applies its
// failsafe table itself, mid-movement. Prints every input report the device emits (decoded) with its
// channel table. The host runs it on the HID emulator, the Cortex-M4 image
// on the bare device core: both print through this one function, so equal
// output means equal device behaviour. Freestanding (the image has no heap).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mien/hal/hid_protocol.hpp"
#include "mien/hal/number_text.hpp"

namespace mien::test::hid_replay {

namespace hidp = mien::hal::hidp;

inline constexpr std::uint8_t kChannels = 16;
inline constexpr std::uint16_t kWatchdogMs = 250;
inline constexpr std::uint32_t kPeriodUs = 20000;  // the board's 50 Hz
// The device's own limit on the jaw (channel 0): 1600 µs, narrower than
// the board file's 1700 µs, so the table shows the device clamping.
inline constexpr std::uint16_t kJawMaxQus = 1600 * 4;

// Device: write(data, size, now_us); bool next_report(Report&, now_us);
//         std::uint16_t output(channel); std::size_t refused().
// Out: void(std::string_view).
template <class Device, class Out>
void print_report(const hidp::Report& r, std::uint32_t now_us, Device& dev, Out& out) {
  hidp::InputStatus s;
  if (hidp::decode_input(r.data(), r.size(), s) != hidp::DecodeError::none) {
    out("bad input report\n");
    return;
  }
  static constexpr std::string_view kStates[] = {"disarmed", "armed", "failsafe"};
  out("t ");
  out(hal::to_decimal(now_us / 1000).view());
  out(" ms ");
  out(kStates[static_cast<std::size_t>(s.state)]);
  out(" seq ");
  out(hal::to_decimal(s.last_sequence).view());
  out(" applied ");
  out(hal::to_decimal(s.frames_applied).view());
  out(" crc ");
  out(hal::to_decimal(s.crc_errors).view());
  out(" seq_err ");
  out(hal::to_decimal(s.sequence_errors).view());
  out(" wd ");
  out(hal::to_decimal(s.watchdog_trips).view());
  out(" |");
  for (std::size_t c = 0; c < kChannels; ++c) {
    out(" ");
    out(hal::to_decimal(dev.output(c)).view());
  }
  out("\n");
}

template <class Device, class Out>
void drain(std::uint32_t now_us, Device& dev, Out& out) {
  hidp::Report r;
  while (dev.next_report(r, now_us)) print_report(r, now_us, dev, out);
}

// The first half of the capture's reports: where the host dies.
inline std::size_t first_half(std::size_t size) { return size / hidp::kReportSize / 2 * hidp::kReportSize; }

template <class Device, class Out>
void replay(const std::uint8_t* capture, std::size_t size, Device& dev, Out& out) {
  std::uint32_t now_us = 0;
  std::size_t reports = 0;
  size = first_half(size);
  for (std::size_t at = 0; at + hidp::kReportSize <= size; at += hidp::kReportSize, now_us += kPeriodUs) {
    drain(now_us, dev, out);  // the periodic report due before this one arrives
    dev.write(capture + at, hidp::kReportSize, now_us);
    ++reports;
    drain(now_us, dev, out);  // a state change reports at once
  }
  // The host goes quiet: past the watchdog the failsafe table applies.
  const std::uint32_t silence_end = now_us + kWatchdogMs * 1000u + 3 * kPeriodUs;
  for (; now_us <= silence_end; now_us += kPeriodUs) drain(now_us, dev, out);
  out("reports ");
  out(hal::to_decimal(reports).view());
  out(" refused ");
  out(hal::to_decimal(dev.refused()).view());
  out("\n");
}

// Flips bit `bit` (0 = the lowest bit of byte 0) of the capture: a wire error.
inline void flip_bit(std::uint8_t* capture, std::size_t size, std::size_t bit) {
  if (bit / 8 < size) capture[bit / 8] = static_cast<std::uint8_t>(capture[bit / 8] ^ (1u << (bit % 8)));
}

// "NAME CAPTURE [FLIP_BIT]" → the capture path and the bit (or -1).
struct Arguments {
  const char* capture = nullptr;
  long flip = -1;
};
inline Arguments parse_arguments(char* line) {
  Arguments a;
  char* words[3] = {};
  std::size_t n = 0;
  for (char* p = line; *p != '\0' && n < 3;) {
    while (*p == ' ') *p++ = '\0';
    if (*p == '\0') break;
    words[n++] = p;
    while (*p != ' ' && *p != '\0') ++p;
  }
  if (n >= 2) a.capture = words[1];
  if (n >= 3) {
    a.flip = 0;
    for (const char* d = words[2]; *d >= '0' && *d <= '9'; ++d) a.flip = a.flip * 10 + (*d - '0');
  }
  return a;
}

}  // namespace mien::test::hid_replay
