// SerialPort over libserialport (Debian libserialport-dev 0.1.1): the real
// port, 8N1 raw, no flow control. libserialport finds a port through sysfs
// (/sys/class/tty/<name>), so it opens real serial devices only, not ptys:
// the tests drive the pty fake through the same errno verdicts instead.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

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

// For `mien devices`: every serial port libserialport sees, with its USB ids
// (0 when not USB). A Pololu Maestro is 1ffb:0089 (Micro 6), 008a (Mini 12),
// 008b (Mini 18), 008c (Mini 24); it has two ports, the command port first.
struct SerialPortListing {
  std::string path;         // /dev/ttyACM0
  std::string description;  // the USB product string, when there is one
  std::uint16_t vendor_id = 0, product_id = 0;
  std::string serial;       // the USB serial number
};
std::vector<SerialPortListing> list_serial_ports();
// "Micro Maestro 6", "Mini Maestro 12", …, or "" when the ids are not a Maestro's.
const char* maestro_model_name(std::uint16_t vendor_id, std::uint16_t product_id);

}  // namespace mien::hal
