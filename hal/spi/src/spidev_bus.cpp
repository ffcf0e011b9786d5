#include "mien/hal/spidev_bus.hpp"

#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mien::hal {

SpiError spi_error_from_errno(int e) {
  switch (e) {
    case ENOENT:
    case ENODEV:
    case ENXIO: return SpiError::absent;
    case EACCES:
    case EPERM: return SpiError::permission_denied;
    case EINVAL:
    case ENOSYS:  // qemu-user answers the ioctls it does not emulate so
    case ENOTTY: return SpiError::unsupported;  // ENOTTY: the node is not a spidev
    default: return SpiError::transient;
  }
}

SpiError SpidevBus::open(const char* path, const SpiConfig& config) {
  close();
  const int fd = ::open(path, O_RDWR | O_CLOEXEC);
  if (fd < 0) return spi_error_from_errno(errno);
  std::uint8_t mode = config.mode;
  std::uint8_t bits = config.bits_per_word;
  std::uint32_t speed = config.speed_hz;
  if (::ioctl(fd, SPI_IOC_WR_MODE, &mode) != 0 || ::ioctl(fd, SPI_IOC_WR_BITS_PER_WORD, &bits) != 0 ||
      ::ioctl(fd, SPI_IOC_WR_MAX_SPEED_HZ, &speed) != 0) {
    const SpiError e = spi_error_from_errno(errno);
    ::close(fd);
    return e;
  }
  fd_ = fd;
  config_ = config;
  return SpiError::none;
}

void SpidevBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

SpiError SpidevBus::transfer(const SpiSegment* segments, std::size_t count) {
  if (fd_ < 0) return SpiError::absent;
  if (count == 0 || count > kMaxSegments) return SpiError::unsupported;
  spi_ioc_transfer xfers[kMaxSegments];
  std::memset(xfers, 0, sizeof xfers);  // the struct has padding the kernel checks is zero
  for (std::size_t i = 0; i < count; ++i) {
    xfers[i].tx_buf = reinterpret_cast<std::uintptr_t>(segments[i].tx);
    xfers[i].rx_buf = reinterpret_cast<std::uintptr_t>(segments[i].rx);
    xfers[i].len = segments[i].size;
    xfers[i].speed_hz = config_.speed_hz;
    xfers[i].bits_per_word = config_.bits_per_word;
  }
  // SPI_IOC_MESSAGE(n) encodes the array's size in the request number.
  const unsigned long request = SPI_IOC_MESSAGE(1) + (count - 1) * (sizeof(spi_ioc_transfer) << _IOC_SIZESHIFT);
  if (::ioctl(fd_, request, xfers) < 0) return spi_error_from_errno(errno);
  return SpiError::none;
}

}  // namespace mien::hal
