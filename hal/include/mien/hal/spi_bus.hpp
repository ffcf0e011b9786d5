// An SPI master with one chip select: a MAX7219 chain (write-only, mode 0,
// CS/LOAD rising latches the words) or any shift-register display. Linux
// spidev's SPI_IOC_MESSAGE: several segments under one chip select.
// Backends: spidev (hal/spi), a recording fake (hal/spi/fake). Hosted only.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::hal {

enum class SpiError : std::uint8_t {
  none,
  absent,             // no such device (/dev/spidev0.0 missing: SPI not enabled)
  permission_denied,  // EACCES: the user is not in the spi group
  unsupported,        // the controller refuses the mode, word size or speed
  transient,          // any other failure
};

inline const char* spi_error_name(SpiError e) {
  switch (e) {
    case SpiError::none: return "ok";
    case SpiError::absent: return "no such SPI device";
    case SpiError::permission_denied: return "permission denied";
    case SpiError::unsupported: return "SPI settings not supported";
    case SpiError::transient: return "SPI I/O error";
  }
  return "?";
}

struct SpiConfig {
  std::uint32_t speed_hz = 1000000;  // MAX7219: 10 MHz at most
  std::uint8_t mode = 0;             // CPOL | CPHA: MAX7219 samples on the rising edge, mode 0
  std::uint8_t bits_per_word = 8;
};

// One segment: tx bytes out (nullptr = zeros), rx bytes in (nullptr = dropped).
struct SpiSegment {
  const std::uint8_t* tx = nullptr;
  std::uint8_t* rx = nullptr;
  std::uint32_t size = 0;
};

class SpiBus {
 public:
  virtual SpiError open(const char* path, const SpiConfig& config) = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // Chip select low, every segment in order, chip select high.
  virtual SpiError transfer(const SpiSegment* segments, std::size_t count) = 0;

 protected:
  SpiBus() = default;
  SpiBus(const SpiBus&) = default;
  SpiBus& operator=(const SpiBus&) = default;
  ~SpiBus() = default;
};

}  // namespace mien::hal
