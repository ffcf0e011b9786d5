// The far end of a fake serial port: a device model that consumes the bytes
// the host sends and queues the bytes it answers with. The in-memory port
// calls it directly; the pty fake calls it from the pty's master side.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::hal {

class SerialDeviceModel {
 public:
  virtual void receive(const std::uint8_t* data, std::size_t size) = 0;
  // Moves up to max queued answer bytes into out; returns how many.
  virtual std::size_t transmit(std::uint8_t* out, std::size_t max) = 0;

 protected:
  SerialDeviceModel() = default;
  SerialDeviceModel(const SerialDeviceModel&) = default;
  SerialDeviceModel& operator=(const SerialDeviceModel&) = default;
  ~SerialDeviceModel() = default;
};

}  // namespace mien::hal
