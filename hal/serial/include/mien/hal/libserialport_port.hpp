// SerialPort over libserialport (Debian libserialport-dev 0.1.1): the real
// port, 8N1 raw, no flow control. libserialport finds a port through sysfs
// (/sys/class/tty/<name>), so it opens real serial devices only, not ptys:
// the tests drive the pty fake through the same errno verdicts instead.
#pragma once
#include <string>

#include "mien/hal/serial_port.hpp"

struct sp_port;

namespace mien::hal {

class LibserialportPort final : public SerialPort {
 public:
  LibserialportPort() = default;
  ~LibserialportPort() { close(); }
  LibserialportPort(const LibserialportPort&) = delete;
  LibserialportPort& operator=(const LibserialportPort&) = delete;

  SerialError open(const char* path, std::uint32_t baud) override;
  void close() override;
  bool is_open() const override { return port_ != nullptr; }
  SerialResult write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) override;
  SerialResult read(std::uint8_t* buffer, std::size_t size, unsigned timeout_ms) override;

 private:
  SerialError last_failure() const;
  sp_port* port_ = nullptr;
  std::string path_;
};

}  // namespace mien::hal
