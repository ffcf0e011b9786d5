// SpiBus over Linux spidev (/dev/spidevB.C): mode, word size and clock set
// once at open, each transfer one SPI_IOC_MESSAGE ioctl (chip select held
// low across its segments). spidev moves at most 4096 bytes per message
// by default (module parameter bufsiz).
#pragma once
#include "mien/hal/spi_bus.hpp"

namespace mien::hal {

class SpidevBus final : public SpiBus {
 public:
  SpidevBus() = default;
  ~SpidevBus() { close(); }
  SpidevBus(const SpidevBus&) = delete;
  SpidevBus& operator=(const SpidevBus&) = delete;

  SpiError open(const char* path, const SpiConfig& config) override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  SpiError transfer(const SpiSegment* segments, std::size_t count) override;

  static constexpr std::size_t kMaxSegments = 16;

 private:
  int fd_ = -1;
  SpiConfig config_;
};

SpiError spi_error_from_errno(int e);

}  // namespace mien::hal
