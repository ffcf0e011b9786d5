// Two SerialPorts for tests, both ending in a SerialDeviceModel (e.g. the
// Maestro model):
//  * MemorySerialPort: bytes go straight to the model; faults are scripted
//    (absent, permission denied, removed after N bytes, transient errors).
//  * PtySerialPort: a real pseudo-terminal pair (openpty). The port side
//    opens the slave node /dev/pts/N with termios exactly as a serial port
//    is configured (raw, 8N1, no flow control) and does poll()-bounded I/O;
//    the model sits on the master side. Closing the master (hang_up) is what
//    an unplugged USB serial device looks like to the kernel: I/O fails with
//    EIO and the node disappears, judged by the same errno verdicts as the
//    libserialport backend (serial_errno.hpp).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mien/hal/serial_device_model.hpp"
#include "mien/hal/serial_port.hpp"

namespace mien::hal {

struct MemorySerialFaults {
  bool absent = false;             // open fails: no such port
  bool permission_denied = false;  // open fails: EACCES
  long remove_after_bytes = -1;    // >= 0: the port disappears once this many more bytes were written
  int transient_writes = 0;        // the next N writes fail with a transient error (nothing written)
};

class MemorySerialPort final : public SerialPort {
 public:
  explicit MemorySerialPort(SerialDeviceModel& device, std::string path = "/dev/ttyACM0");

  SerialError open(const char* path, std::uint32_t baud) override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  SerialResult write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) override;
  SerialResult read(std::uint8_t* buffer, std::size_t size, unsigned timeout_ms) override;

  void set_faults(const MemorySerialFaults& f) { faults_ = f; }
  void remove();    // as if unplugged now
  void reinsert();  // plugged back in
  const std::vector<std::uint8_t>& written() const { return written_; }  // every byte the device got
  int opens() const { return opens_; }
  std::uint32_t baud() const { return baud_; }

 private:
  SerialDeviceModel& device_;
  std::string path_;
  MemorySerialFaults faults_;
  bool present_ = true;
  bool open_ = false;
  int opens_ = 0;
  std::uint32_t baud_ = 0;
  std::vector<std::uint8_t> written_;
};

class PtySerialPort final : public SerialPort {
 public:
  // Creates the pty pair; device_path() is the node to open.
  explicit PtySerialPort(SerialDeviceModel& device);
  ~PtySerialPort();
  PtySerialPort(const PtySerialPort&) = delete;
  PtySerialPort& operator=(const PtySerialPort&) = delete;

  const std::string& device_path() const { return slave_path_; }
  bool created() const { return master_ >= 0; }

  SerialError open(const char* path, std::uint32_t baud) override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  SerialResult write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) override;
  SerialResult read(std::uint8_t* buffer, std::size_t size, unsigned timeout_ms) override;

  // Closes the master side: the kernel hangs the slave up and removes its node.
  void hang_up();
  // The termios the port side set, for checking the line settings.
  bool line_is_raw_8n1() const;

 private:
  // Moves bytes from the master side into the model (waiting up to
  // timeout_ms for `expect` of them: the pty's flip buffer is pushed
  // asynchronously) and the model's answer back into the master.
  void pump(std::size_t expect, unsigned timeout_ms);
  SerialError failure() const;

  SerialDeviceModel& device_;
  int master_ = -1;
  int slave_keepalive_ = -1;  // keeps the node until the port opens it
  int fd_ = -1;
  std::string slave_path_;
};

}  // namespace mien::hal
