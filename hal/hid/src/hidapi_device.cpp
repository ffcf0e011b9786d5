#include "mien/hal/hidapi_device.hpp"

#include <hidapi/hidapi.h>

#include <cerrno>
#include <cwchar>
#include <fcntl.h>
#include <unistd.h>

namespace mien::hal {
namespace {

std::string narrow(const wchar_t* w) {
  std::string s;
  if (w == nullptr) return s;
  for (; *w != 0; ++w) s += (*w >= 0x20 && *w < 0x7F) ? static_cast<char>(*w) : '?';
  return s;
}

// hidapi reports failures as -1 and a wide string; errno is what the
// hidraw backend left from open()/write(): the only way to tell EACCES and
// ENODEV apart.
HidError from_errno(int e) {
  switch (e) {
    case EACCES:
    case EPERM: return HidError::permission_denied;
    case ENOENT: return HidError::not_found;
    case ENODEV:
    case EPIPE:
    case ESHUTDOWN: return HidError::disconnected;
    default: return HidError::io;
  }
}

}  // namespace

HidError classify_hid_failure(int error_number, bool node_present) {
  const HidError e = from_errno(error_number);
  if (e != HidError::io) return e;
  return node_present ? HidError::io : HidError::disconnected;
}

HidapiDevice::HidapiDevice() { initialised_ = hid_init() == 0; }

HidapiDevice::~HidapiDevice() {
  close();
  if (initialised_) hid_exit();
}

std::vector<HidDeviceInfo> HidapiDevice::enumerate(std::uint16_t vendor_id, std::uint16_t product_id) {
  std::vector<HidDeviceInfo> out;
  if (!initialised_) return out;
  hid_device_info* list = hid_enumerate(vendor_id, product_id);
  for (hid_device_info* d = list; d != nullptr; d = d->next) {
    HidDeviceInfo info;
    info.path = d->path != nullptr ? d->path : "";
    info.vendor_id = d->vendor_id;
    info.product_id = d->product_id;
    info.manufacturer = narrow(d->manufacturer_string);
    info.product = narrow(d->product_string);
    info.serial = narrow(d->serial_number);
    out.push_back(info);
  }
  hid_free_enumeration(list);
  return out;
}

HidError HidapiDevice::open(const std::string& path) {
  close();
  if (!initialised_) return HidError::io;
  // Probe the node first: hid_open_path does not say why it failed.
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return from_errno(errno);
  ::close(fd);
  handle_ = hid_open_path(path.c_str());
  if (handle_ == nullptr) return from_errno(errno);
  path_ = path;
  return HidError::none;
}

void HidapiDevice::close() {
  if (handle_ != nullptr) hid_close(handle_);
  handle_ = nullptr;
}

HidResult HidapiDevice::failure() const {
  const int e = errno;
  // After an unplug hidapi returns -1 with errno often left at EIO or 0:
  // whether /dev/hidrawN is still there tells a pulled cable from a
  // transient error (udev removes the node with the device).
  const bool present = !path_.empty() && ::access(path_.c_str(), F_OK) == 0;
  HidResult r;
  r.bytes = -1;
  r.error = classify_hid_failure(e, present);
  return r;
}

HidResult HidapiDevice::write(const std::uint8_t* report, std::size_t size) {
  if (handle_ == nullptr) return {-1, HidError::disconnected};
  errno = 0;
  const int n = hid_write(handle_, report, size);
  if (n < 0) return failure();
  return {n, HidError::none};
}

HidResult HidapiDevice::read(std::uint8_t* buffer, std::size_t size, int timeout_ms) {
  if (handle_ == nullptr) return {-1, HidError::disconnected};
  errno = 0;
  const int n = hid_read_timeout(handle_, buffer, size, timeout_ms);
  if (n < 0) return failure();
  if (n == 0) return {0, HidError::timeout};
  return {n, HidError::none};
}

HidResult HidapiDevice::get_feature(std::uint8_t* buffer, std::size_t size) {
  if (handle_ == nullptr) return {-1, HidError::disconnected};
  errno = 0;
  const int n = hid_get_feature_report(handle_, buffer, size);
  if (n < 0) return failure();
  return {n, HidError::none};
}

HidResult HidapiDevice::get_input_report(std::uint8_t* buffer, std::size_t size) {
  if (handle_ == nullptr) return {-1, HidError::disconnected};
  errno = 0;
  const int n = hid_get_input_report(handle_, buffer, size);
  if (n < 0) return failure();
  return {n, HidError::none};
}

}  // namespace mien::hal
