// A Pololu Maestro servo controller's command port, modelled from the
// Maestro user's guide (serial protocols, errors): the compact protocol
// (command byte with bit 7 set, then 7-bit data bytes) and the Pololu
// protocol (0xAA, device number, command & 0x7F, data). Understood:
//   0x84 Set Target ch lo hi        target in 0.25 µs, 0 = stop the pulses
//   0x87 Set Speed ch lo hi         0.25 µs per 10 ms, 0 = unlimited
//   0x89 Set Acceleration ch lo hi  0.25 µs per 10 ms per 80 ms, 0 = unlimited
//   0x9F Set Multiple Targets count first lo hi …   Mini Maestro only
//   0x90 Get Position ch → lo hi    0x93 Get Moving State → 0/1
//   0xA1 Get Errors → lo hi (the error register, cleared by reading it)
//   0xA2 Go Home
// A packet the Maestro would reject (a data byte without a command, a
// command cut short by another, an unknown command, a channel past the
// device's last) sets the serial protocol error bit and is counted. Targets
// are clamped to each channel's own min/max as the device does. Motion is
// not simulated: the position is the target.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "mien/hal/serial_device_model.hpp"

namespace mien::hal {

namespace maestro {
// The error register (Get Errors), bit by bit.
inline constexpr std::uint16_t kErrSerialSignal = 1u << 0;
inline constexpr std::uint16_t kErrSerialOverrun = 1u << 1;
inline constexpr std::uint16_t kErrSerialBufferFull = 1u << 2;
inline constexpr std::uint16_t kErrSerialCrc = 1u << 3;
inline constexpr std::uint16_t kErrSerialProtocol = 1u << 4;
inline constexpr std::uint16_t kErrSerialTimeout = 1u << 5;
inline constexpr std::uint16_t kErrScriptStack = 1u << 6;
inline constexpr std::uint16_t kErrScriptCallStack = 1u << 7;
inline constexpr std::uint16_t kErrScriptProgramCounter = 1u << 8;

inline constexpr std::uint8_t kSetTarget = 0x84;
inline constexpr std::uint8_t kSetSpeed = 0x87;
inline constexpr std::uint8_t kSetAcceleration = 0x89;
inline constexpr std::uint8_t kGetPosition = 0x90;
inline constexpr std::uint8_t kGetMovingState = 0x93;
inline constexpr std::uint8_t kSetMultipleTargets = 0x9F;
inline constexpr std::uint8_t kGetErrors = 0xA1;
inline constexpr std::uint8_t kGoHome = 0xA2;
inline constexpr std::uint8_t kPololuStart = 0xAA;
}  // namespace maestro

enum class MaestroHome : std::uint8_t { off, ignore, go_to };

struct MaestroChannel {
  std::uint16_t target = 0;        // 0.25 µs; 0 = no pulses
  std::uint16_t speed = 0;         // 0.25 µs per 10 ms; 0 = unlimited
  std::uint16_t acceleration = 0;  // 0.25 µs per 10 ms per 80 ms; 0 = unlimited
  std::uint16_t min = 3968;        // 992 µs, the Maestro Control Center's default
  std::uint16_t max = 8000;        // 2000 µs
  MaestroHome home = MaestroHome::off;
  std::uint16_t home_target = 6000;  // for go_to
};

// One accepted command, for tests that compare what arrived.
struct MaestroCommand {
  std::uint8_t command = 0;  // compact form (bit 7 set)
  std::uint8_t channel = 0;
  std::uint16_t value = 0;   // target, speed or acceleration as sent
};

class MaestroModel final : public SerialDeviceModel {
 public:
  // channels: 6 (Micro), 12, 18 or 24 (Mini; only these take 0x9F).
  explicit MaestroModel(std::size_t channels = 12, std::uint8_t device_number = 12);

  void receive(const std::uint8_t* data, std::size_t size) override;
  std::size_t transmit(std::uint8_t* out, std::size_t max) override;

  // The serial timeout (0 = off): this long without a valid packet sets the
  // timeout error and sends every channel home. advance_ms moves its time.
  void set_serial_timeout_ms(std::uint32_t ms) { timeout_ms_ = ms; }
  void advance_ms(std::uint32_t ms);

  MaestroChannel& channel(std::size_t i) { return channels_[i]; }
  const MaestroChannel& channel(std::size_t i) const { return channels_[i]; }
  std::size_t channel_count() const { return channels_.size(); }
  std::uint16_t errors() const { return errors_; }  // without clearing them
  std::size_t packets() const { return packets_; }  // accepted
  std::size_t invalid_packets() const { return invalid_; }
  const std::vector<MaestroCommand>& log() const { return log_; }

 private:
  void byte(std::uint8_t b);
  bool start(std::uint8_t command);  // false: not a command this device knows
  std::size_t data_needed() const;
  void execute();
  void reject();
  void set_target(std::size_t ch, std::uint16_t target);
  void go_home();
  void answer_u16(std::uint16_t v);

  std::vector<MaestroChannel> channels_;
  std::uint8_t device_number_;
  bool mini_;
  std::uint8_t command_ = 0;  // 0: none pending
  std::array<std::uint8_t, 2 + 2 * 24> data_{};
  std::size_t got_ = 0;
  int pololu_ = 0;            // 1: expecting the device number, 2: the command
  bool for_us_ = true;        // a Pololu-protocol packet for another device is parsed, not executed
  std::uint16_t errors_ = 0;
  std::uint32_t timeout_ms_ = 0, quiet_ms_ = 0;
  std::size_t packets_ = 0, invalid_ = 0;
  std::deque<std::uint8_t> answer_;
  std::vector<MaestroCommand> log_;
};

}  // namespace mien::hal
