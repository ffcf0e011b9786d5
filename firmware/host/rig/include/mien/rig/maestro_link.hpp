// A Pololu Maestro over its command port (hal::SerialPort: libserialport,
// 8N1 raw; the capture; the fakes) in the compact protocol, in the Maestro's
// own unit, 0.25 µs. Per tick: Set Target for each used channel, or one Set
// Multiple Targets per run of consecutive used channels on a Mini Maestro
// (12/18/24 channels). Speed and acceleration are limited on the host (the
// same limiter as every servo backend, in the board's µs/s and µs/s²), so
// at connect each used channel's device-side Set Speed and Set Acceleration
// are set to 0 (unlimited): a second limiter inside the Maestro, in coarser
// units (0.25 µs per 10 ms), would only make the head lag the engine.
// Every second a Get Errors (0xA1): a non-zero register is one line with its
// bits named; no answer, or an answer that cannot be the register, is one
// line too, and three in a row count as the device gone (reopened). A port
// that goes away mid-stream is reopened every 500 ms and the servos re-arm
// from their failsafe positions. On stop: neutral channels to neutral, limp
// ones to target 0 (no pulses), hold ones left.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mien/hal/serial_port.hpp"
#include "mien/rig/servo_link.hpp"

namespace mien::rig {

struct MaestroLinkOptions {
  std::string port = "/dev/ttyACM0";
  unsigned model_channels = 12;   // 6 (Micro), 12, 18, 24 (Mini: Set Multiple Targets)
  std::uint32_t baud = 115200;
  bool require_hardware = false;
  std::uint32_t errors_interval_us = 1000000;  // Get Errors once a second
  unsigned write_timeout_ms = 40;  // two 20 ms ticks: longer is a stalled port, the frame is dropped
  unsigned read_timeout_ms = 40;   // the Get Errors answer
  int stalls_before_lost = 3;      // consecutive stalled writes or unanswered Get Errors
  bool check_extra_bytes = true;   // bytes beyond the answer are garbage (the capture answers any read in full: off)
};

class MaestroLink final : public ServoLink {
 public:
  MaestroLink(hal::SerialPort& port, hal::Clock& clock, MaestroLinkOptions options, std::vector<ChannelSpec> channels,
              LinkLog& log);
  bool send_failsafe() override;
  void close() override { port_.close(); }

  std::uint64_t error_reports() const { return error_reports_; }  // non-zero Get Errors answers
  std::uint64_t bad_answers() const { return bad_answers_; }      // none, or garbage
  std::uint16_t errors_seen() const { return errors_seen_; }      // every bit any answer had

 protected:
  bool try_connect() override;
  bool write_frame(const std::vector<std::uint16_t>& clamped_qus) override;

 private:
  bool write(const std::vector<std::uint8_t>& bytes);
  void poll_errors();
  void bad_answer(const std::string& why);
  std::string name() const { return "Maestro " + options_.port; }

  hal::SerialPort& port_;
  MaestroLinkOptions options_;
  std::uint32_t last_errors_us_ = 0;
  int stalls_ = 0, unanswered_ = 0;
  std::uint64_t error_reports_ = 0, bad_answers_ = 0;
  std::uint16_t errors_seen_ = 0;
  std::vector<std::uint8_t> buffer_;
};

// The packets of one frame (exposed for the tests): per used channel, or
// runs of consecutive used channels as Set Multiple Targets when multiple.
void maestro_frame_bytes(const std::vector<ChannelSpec>& channels, const std::vector<std::uint16_t>& qus,
                         bool multiple, std::vector<std::uint8_t>& out);

}  // namespace mien::rig
