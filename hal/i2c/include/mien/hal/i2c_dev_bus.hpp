// I2cBus over Linux i2c-dev (/dev/i2c-N): one I2C_RDWR ioctl per transfer,
// so a register pointer and its data go out under one START/STOP.
#pragma once
#include "mien/hal/i2c_bus.hpp"

namespace mien::hal {

class I2cDevBus final : public I2cBus {
 public:
  I2cDevBus() = default;
  ~I2cDevBus() { close(); }
  I2cDevBus(const I2cDevBus&) = delete;
  I2cDevBus& operator=(const I2cDevBus&) = delete;

  I2cError open(const char* path) override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  I2cError transfer(I2cMessage* messages, std::size_t count) override;

 private:
  int fd_ = -1;
};

// errno of a failed open or I2C_RDWR → I2cError. Adapters report a missing
// acknowledge as ENXIO or EREMOTEIO (i2c-bcm2835, the Raspberry Pi's).
I2cError i2c_error_from_errno(int e);

}  // namespace mien::hal
