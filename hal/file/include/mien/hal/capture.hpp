// Capture backends: a HID device and GPIO lines that write what would go to
// the hardware into a file instead. Formats (docs/boards.md, "Capture"):
//   HID:  the output reports exactly as passed to hid_write, 64 bytes each,
//         back to back, nothing else.
//   GPIO: a text header line "MIENGPIO1 <name0> <name1> ...\n", then one byte
//         per line change: (line index << 1) | level.
//   Serial (Maestro): the bytes exactly as written to the port, nothing else.
//   I²C (PCA9685): one text line per write message, the 7-bit address and
//         the bytes (register pointer first) in two-digit lowercase hex,
//         space-separated: "40 fe 79\n".
// The file is opened by the caller (OUT.partial, renamed when the run ends).
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "mien/hal/gpio_lines.hpp"
#include "mien/hal/hid_device.hpp"
#include "mien/hal/i2c_bus.hpp"
#include "mien/hal/serial_port.hpp"

namespace mien::hal {

class HidCaptureDevice final : public HidDevice {
 public:
  // feature: the feature report 0x10 this "device" answers (64 bytes).
  HidCaptureDevice(std::FILE* out, const std::vector<std::uint8_t>& feature) : out_(out), feature_(feature) {}
  std::vector<HidDeviceInfo> enumerate(std::uint16_t vendor_id, std::uint16_t product_id) override;
  HidError open(const std::string& path) override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  HidResult write(const std::uint8_t* report, std::size_t size) override;
  HidResult read(std::uint8_t* buffer, std::size_t size, int timeout_ms) override;
  HidResult get_feature(std::uint8_t* buffer, std::size_t size) override;
  // A file has no state to report: the host takes the fresh-device path.
  HidResult get_input_report(std::uint8_t* /*buffer*/, std::size_t /*size*/) override { return {-1, HidError::io}; }
  bool failed() const { return failed_; }

  static constexpr const char* kPath = "capture";

 private:
  std::FILE* out_;
  std::vector<std::uint8_t> feature_;
  bool open_ = false;
  bool failed_ = false;
};

class GpioCaptureLines final : public GpioLines {
 public:
  explicit GpioCaptureLines(std::FILE* out) : out_(out) {}
  GpioError request_outputs(const char* chip, const char* const* names, std::size_t count, const char* consumer,
                            std::size_t& failed_index) override;
  bool set(std::size_t line, bool high) override;
  void release() override { count_ = 0; }
  bool failed() const { return failed_; }
  std::size_t writes() const { return writes_; }

 private:
  std::FILE* out_;
  std::size_t count_ = 0;
  std::size_t writes_ = 0;
  bool failed_ = false;
};

// Reads are answered with zero bytes of value 0, in full: a device with
// nothing to report (a Maestro's Get Errors: no errors), so a capture run
// goes the same way as a run on a healthy device.
class SerialCapturePort final : public SerialPort {
 public:
  explicit SerialCapturePort(std::FILE* out) : out_(out) {}
  SerialError open(const char* path, std::uint32_t baud) override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  SerialResult write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) override;
  SerialResult read(std::uint8_t* buffer, std::size_t size, unsigned timeout_ms) override;
  bool failed() const { return failed_; }

 private:
  std::FILE* out_;
  bool open_ = false;
  bool failed_ = false;
};

// Read messages get zeros (and are not written: the file holds what mien sends).
class I2cCaptureBus final : public I2cBus {
 public:
  explicit I2cCaptureBus(std::FILE* out) : out_(out) {}
  I2cError open(const char* path) override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  I2cError transfer(I2cMessage* messages, std::size_t count) override;
  bool failed() const { return failed_; }

 private:
  std::FILE* out_;
  bool open_ = false;
  bool failed_ = false;
};

}  // namespace mien::hal
