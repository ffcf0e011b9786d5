// A USB HID device as the mien HID protocol uses it (docs/hid-protocol.md):
// enumerate, open one by path, write 64-byte output reports, read input
// reports, get the device-info feature report. Backends: hidapi (hal/hid),
// the emulator (hal/hid/fake), capture to a file (hal/file). Hosted only.
// One thread at a time per device (hidapi's rule).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mien::hal {

enum class HidError : std::uint8_t {
  none,
  not_found,          // no such device (absent, or unplugged: ENODEV)
  permission_denied,  // EACCES opening /dev/hidraw*
  disconnected,       // a write/read failed because the device went away
  timeout,            // nothing to read in time
  io,                 // any other failure
};
const char* hid_error_name(HidError e);

struct HidDeviceInfo {
  std::string path;  // /dev/hidrawN with the hidraw backend
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string manufacturer;
  std::string product;
  std::string serial;
};

// bytes > 0 on success; otherwise error says why.
struct HidResult {
  int bytes = 0;
  HidError error = HidError::none;
  bool ok() const { return error == HidError::none; }
};

class HidDevice {
 public:
  // Every HID device the backend sees (vendor_id/product_id 0 = any).
  virtual std::vector<HidDeviceInfo> enumerate(std::uint16_t vendor_id, std::uint16_t product_id) = 0;
  virtual HidError open(const std::string& path) = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // report[0] is the report ID (hidapi's convention). Blocks until written.
  virtual HidResult write(const std::uint8_t* report, std::size_t size) = 0;
  // An input report into buffer (report ID first); timeout in ms, -1 = wait.
  virtual HidResult read(std::uint8_t* buffer, std::size_t size, int timeout_ms) = 0;
  // buffer[0] = the feature report ID to get; the report comes back there.
  virtual HidResult get_feature(std::uint8_t* buffer, std::size_t size) = 0;
  // buffer[0] = the input report ID to get: GET_REPORT(Input) on the
  // control pipe, the device's state now (not a queued interrupt report).
  virtual HidResult get_input_report(std::uint8_t* buffer, std::size_t size) = 0;

 protected:
  // Owned by value by whoever runs the output: never deleted through here.
  HidDevice() = default;
  HidDevice(const HidDevice&) = default;
  HidDevice& operator=(const HidDevice&) = default;
  ~HidDevice() = default;
};

inline const char* hid_error_name(HidError e) {
  switch (e) {
    case HidError::none: return "ok";
    case HidError::not_found: return "no such device";
    case HidError::permission_denied: return "permission denied";
    case HidError::disconnected: return "device disconnected";
    case HidError::timeout: return "timed out";
    case HidError::io: return "I/O error";
  }
  return "?";
}

}  // namespace mien::hal
