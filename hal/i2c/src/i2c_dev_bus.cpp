#include "mien/hal/i2c_dev_bus.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>

namespace mien::hal {

I2cError i2c_error_from_errno(int e) {
  switch (e) {
    case ENOENT:
    case ENODEV: return I2cError::absent;
    case EACCES:
    case EPERM: return I2cError::permission_denied;
    case ENXIO:
    case EREMOTEIO: return I2cError::no_ack;
    default: return I2cError::transient;
  }
}

I2cError I2cDevBus::open(const char* path) {
  close();
  const int fd = ::open(path, O_RDWR | O_CLOEXEC);
  if (fd < 0) return i2c_error_from_errno(errno);
  // A node that is not an I²C adapter with plain (non-SMBus-only) transfers
  // cannot take I2C_RDWR: treated as no such bus.
  unsigned long funcs = 0;
  if (::ioctl(fd, I2C_FUNCS, &funcs) != 0 || (funcs & I2C_FUNC_I2C) == 0) {
    ::close(fd);
    return I2cError::absent;
  }
  fd_ = fd;
  return I2cError::none;
}

void I2cDevBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

I2cError I2cDevBus::transfer(I2cMessage* messages, std::size_t count) {
  if (fd_ < 0) return I2cError::absent;
  // The kernel takes at most I2C_RDWR_IOCTL_MAX_MSGS (42) messages per call.
  constexpr std::size_t kMaxMessages = I2C_RDWR_IOCTL_MAX_MSGS;
  if (count == 0 || count > kMaxMessages) return I2cError::transient;
  i2c_msg msgs[kMaxMessages] = {};
  for (std::size_t i = 0; i < count; ++i) {
    msgs[i].addr = messages[i].address;
    msgs[i].flags = messages[i].read ? I2C_M_RD : 0;
    msgs[i].len = messages[i].size;
    msgs[i].buf = messages[i].data;
  }
  i2c_rdwr_ioctl_data data{msgs, static_cast<__u32>(count)};
  if (::ioctl(fd_, I2C_RDWR, &data) < 0) return i2c_error_from_errno(errno);
  return I2cError::none;
}

}  // namespace mien::hal
