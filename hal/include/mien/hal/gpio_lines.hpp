// Output GPIO lines found by name (libgpiod 1.6's gpiod_chip_find_line on a
// Raspberry Pi: "GPIO10", ...), driven one value at a time. Backends: libgpiod
// (hal/gpiod), the recording fake feeding a MAX7219 model (hal/gpiod/fake),
// capture to a file (hal/file).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace mien::hal {

enum class GpioError : std::uint8_t {
  none,
  chip_not_found,     // the named chip does not exist
  line_not_found,     // no line of that name on the chip(s)
  busy,               // the line is already requested by another consumer
  permission_denied,  // /dev/gpiochipN not accessible
  io,
};

inline const char* gpio_error_name(GpioError e) {
  switch (e) {
    case GpioError::none: return "ok";
    case GpioError::chip_not_found: return "GPIO chip not found";
    case GpioError::line_not_found: return "GPIO line not found";
    case GpioError::busy: return "GPIO line busy";
    case GpioError::permission_denied: return "permission denied";
    case GpioError::io: return "GPIO I/O error";
  }
  return "?";
}

// The other name a Raspberry Pi kernel may give a header line: Pi 3/4
// device trees name the SPI0, I²C1 and UART pins by function ("SPI_MOSI" on
// BCM GPIO 10), newer kernels and the Pi 5 by number ("GPIO10"). A board
// file may use either; the backends try the alias when the name is absent.
// nullptr: no alias.
inline const char* gpio_line_alias(const char* name) {
  static const char* const kPairs[][2] = {
      {"GPIO2", "SDA1"},       {"GPIO3", "SCL1"},      {"GPIO7", "SPI_CE1_N"}, {"GPIO8", "SPI_CE0_N"},
      {"GPIO9", "SPI_MISO"},   {"GPIO10", "SPI_MOSI"}, {"GPIO11", "SPI_SCLK"}, {"GPIO14", "TXD1"},
      {"GPIO15", "RXD1"},
  };
  for (const auto& pair : kPairs) {
    if (std::strcmp(name, pair[0]) == 0) return pair[1];
    if (std::strcmp(name, pair[1]) == 0) return pair[0];
  }
  return nullptr;
}

class GpioLines {
 public:
  // Requests lines names[0..count) as outputs, initially low. chip: a chip
  // name ("gpiochip0") or nullptr/"" to search every chip; a name that is
  // not there is looked for under its gpio_line_alias. On failure
  // failed_index names the line that could not be had.
  virtual GpioError request_outputs(const char* chip, const char* const* names, std::size_t count,
                                    const char* consumer, std::size_t& failed_index) = 0;
  // Line index (into the names requested) to 0 or 1: one ioctl on hardware.
  virtual bool set(std::size_t line, bool high) = 0;
  // Releases every requested line (they keep their last value on most chips).
  virtual void release() = 0;

 protected:
  GpioLines() = default;
  GpioLines(const GpioLines&) = default;
  GpioLines& operator=(const GpioLines&) = default;
  ~GpioLines() = default;
};

}  // namespace mien::hal
