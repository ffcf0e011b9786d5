// A byte stream to a serial device: a Pololu Maestro's command port
// (/dev/ttyACM0, CDC-ACM) or a UART. Always 8 data bits, no parity, 1 stop
// bit, no flow control, raw (no line discipline: 0x0A and 0x0D are data).
// Backends: libserialport (hal/serial), an in-memory port and a
// pseudo-terminal pair beside it (hal/serial/fake). Hosted only.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::hal {

enum class SerialError : std::uint8_t {
  none,
  absent,             // no such port: never there, or removed (unplugged) since it was opened
  permission_denied,  // EACCES: the user is not in the port's group (dialout)
  busy,               // another process holds the port exclusively
  timeout,            // nothing (or not everything) moved within the timeout
  transient,          // any other failure: the port is still there, a retry may succeed
};

inline const char* serial_error_name(SerialError e) {
  switch (e) {
    case SerialError::none: return "ok";
    case SerialError::absent: return "no such port";
    case SerialError::permission_denied: return "permission denied";
    case SerialError::busy: return "port busy";
    case SerialError::timeout: return "timed out";
    case SerialError::transient: return "I/O error";
  }
  return "?";
}

// bytes: how many moved (also on timeout: a short count); error says why
// not all of them did.
struct SerialResult {
  std::size_t bytes = 0;
  SerialError error = SerialError::none;
  bool ok() const { return error == SerialError::none; }
};

class SerialPort {
 public:
  // path: /dev/ttyACM0; baud: bits per second (a CDC-ACM device ignores it).
  virtual SerialError open(const char* path, std::uint32_t baud) = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // Writes all of data or stops at timeout_ms (0 = do not wait).
  virtual SerialResult write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) = 0;
  // Reads exactly size bytes or what arrived by timeout_ms (error timeout).
  virtual SerialResult read(std::uint8_t* buffer, std::size_t size, unsigned timeout_ms) = 0;

 protected:
  // Owned by value by whoever runs the output: never deleted through here.
  SerialPort() = default;
  SerialPort(const SerialPort&) = default;
  SerialPort& operator=(const SerialPort&) = default;
  ~SerialPort() = default;
};

}  // namespace mien::hal
