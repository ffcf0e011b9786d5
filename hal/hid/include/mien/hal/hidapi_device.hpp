// HidDevice over hidapi's hidraw backend (Debian libhidapi-dev, 0.13).
#pragma once
#include "mien/hal/hid_device.hpp"

struct hid_device_;

namespace mien::hal {

class HidapiDevice final : public HidDevice {
 public:
  HidapiDevice();
  ~HidapiDevice();
  HidapiDevice(const HidapiDevice&) = delete;
  HidapiDevice& operator=(const HidapiDevice&) = delete;

  std::vector<HidDeviceInfo> enumerate(std::uint16_t vendor_id, std::uint16_t product_id) override;
  HidError open(const std::string& path) override;
  void close() override;
  bool is_open() const override { return handle_ != nullptr; }
  HidResult write(const std::uint8_t* report, std::size_t size) override;
  HidResult read(std::uint8_t* buffer, std::size_t size, int timeout_ms) override;
  HidResult get_feature(std::uint8_t* buffer, std::size_t size) override;
  HidResult get_input_report(std::uint8_t* buffer, std::size_t size) override;

 private:
  HidResult failure() const;
  hid_device_* handle_ = nullptr;
  std::string path_;  // of the open device: is its node still there after a failure?
  bool initialised_ = false;
};

// What a failed hidapi call means, from the errno hidraw left and whether
// the device's node still exists: ENODEV, EPIPE, ESHUTDOWN or a vanished
// node are a disconnect (the device is gone: close and re-enumerate); EIO,
// EAGAIN, ETIMEDOUT, EINTR and the like with the node still present are a
// transient I/O error (drop the report, keep the device open).
HidError classify_hid_failure(int error_number, bool node_present);

}  // namespace mien::hal
