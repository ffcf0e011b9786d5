// An I²C bus master: combined transfers of write and read messages with
// repeated starts between them (Linux i2c-dev's I2C_RDWR), as a PCA9685
// register write or a register-pointer-then-read needs. Backends: i2c-dev
// (hal/i2c), a fake that routes each message to a device model
// (hal/i2c/fake). Hosted only.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::hal {

enum class I2cError : std::uint8_t {
  none,
  absent,             // no such bus (/dev/i2c-N missing: i2c-dev not loaded, I²C not enabled)
  permission_denied,  // EACCES: the user is not in the i2c group
  no_ack,             // nobody acknowledged the address (wrong address, unpowered board, loose wire)
  transient,          // bus error, arbitration lost, timeout: a retry may succeed
};

inline const char* i2c_error_name(I2cError e) {
  switch (e) {
    case I2cError::none: return "ok";
    case I2cError::absent: return "no such I2C bus";
    case I2cError::permission_denied: return "permission denied";
    case I2cError::no_ack: return "no acknowledge from the device";
    case I2cError::transient: return "I2C bus error";
  }
  return "?";
}

// One message of a transfer: 7-bit address, direction, bytes.
struct I2cMessage {
  std::uint8_t address = 0;  // 7-bit, 0x03..0x77
  bool read = false;         // true: data receives size bytes
  std::uint8_t* data = nullptr;
  std::uint16_t size = 0;
};

class I2cBus {
 public:
  // path: /dev/i2c-1 on a Raspberry Pi.
  virtual I2cError open(const char* path) = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // One combined transfer: START, each message (repeated START between), STOP.
  virtual I2cError transfer(I2cMessage* messages, std::size_t count) = 0;

  // A plain write of bytes (register pointer first) to one device.
  I2cError write(std::uint8_t address, const std::uint8_t* bytes, std::uint16_t size) {
    I2cMessage m;
    m.address = address;
    m.data = const_cast<std::uint8_t*>(bytes);  // a write message's data is only read
    m.size = size;
    return transfer(&m, 1);
  }

 protected:
  I2cBus() = default;
  I2cBus(const I2cBus&) = default;
  I2cBus& operator=(const I2cBus&) = default;
  ~I2cBus() = default;
};

}  // namespace mien::hal
