#include "mien/hal/capture.hpp"

#include <algorithm>
#include <cstring>

namespace mien::hal {

std::vector<HidDeviceInfo> HidCaptureDevice::enumerate(std::uint16_t vendor_id, std::uint16_t product_id) {
  HidDeviceInfo d;
  d.path = kPath;
  d.vendor_id = vendor_id;
  d.product_id = product_id;
  d.manufacturer = "mien";
  d.product = "capture file";
  return {d};
}

HidError HidCaptureDevice::open(const std::string& path) {
  if (path != kPath) return HidError::not_found;
  open_ = true;
  return HidError::none;
}

HidResult HidCaptureDevice::write(const std::uint8_t* report, std::size_t size) {
  if (!open_ || std::fwrite(report, 1, size, out_) != size) {
    failed_ = true;
    return {-1, HidError::io};
  }
  return {static_cast<int>(size), HidError::none};
}

HidResult HidCaptureDevice::read(std::uint8_t* /*buffer*/, std::size_t /*size*/, int /*timeout_ms*/) {
  return {0, HidError::timeout};  // a file never answers
}

HidResult HidCaptureDevice::get_feature(std::uint8_t* buffer, std::size_t size) {
  if (!open_) return {-1, HidError::disconnected};
  const std::size_t n = std::min(size, feature_.size());
  std::memcpy(buffer, feature_.data(), n);
  return {static_cast<int>(n), HidError::none};
}

GpioError GpioCaptureLines::request_outputs(const char* /*chip*/, const char* const* names, std::size_t count,
                                            const char* /*consumer*/, std::size_t& failed_index) {
  failed_index = 0;
  if (count > 127) return GpioError::io;  // the index has 7 bits
  std::string header = "MIENGPIO1";
  for (std::size_t i = 0; i < count; ++i) {
    header += ' ';
    header += names[i];
  }
  header += '\n';
  if (std::fwrite(header.data(), 1, header.size(), out_) != header.size()) {
    failed_ = true;
    return GpioError::io;
  }
  count_ = count;
  return GpioError::none;
}

bool GpioCaptureLines::set(std::size_t line, bool high) {
  if (line >= count_) return false;
  ++writes_;
  const int byte = static_cast<int>((line << 1) | (high ? 1u : 0u));
  if (std::fputc(byte, out_) == EOF) {
    failed_ = true;
    return false;
  }
  return true;
}

SerialError SerialCapturePort::open(const char* /*path*/, std::uint32_t /*baud*/) {
  open_ = true;
  return SerialError::none;
}

SerialResult SerialCapturePort::write(const std::uint8_t* data, std::size_t size, unsigned /*timeout_ms*/) {
  if (!open_ || std::fwrite(data, 1, size, out_) != size) {
    failed_ = true;
    return {0, SerialError::transient};
  }
  return {size, SerialError::none};
}

SerialResult SerialCapturePort::read(std::uint8_t* buffer, std::size_t size, unsigned /*timeout_ms*/) {
  if (!open_) return {0, SerialError::absent};
  std::memset(buffer, 0, size);
  return {size, SerialError::none};
}

I2cError I2cCaptureBus::open(const char* /*path*/) {
  open_ = true;
  return I2cError::none;
}

I2cError I2cCaptureBus::transfer(I2cMessage* messages, std::size_t count) {
  if (!open_) return I2cError::absent;
  static constexpr char kHex[] = "0123456789abcdef";
  for (std::size_t i = 0; i < count; ++i) {
    I2cMessage& m = messages[i];
    if (m.read) {
      std::memset(m.data, 0, m.size);
      continue;
    }
    std::string line{kHex[m.address >> 4], kHex[m.address & 0x0Fu]};
    for (std::size_t k = 0; k < m.size; ++k) {
      line += ' ';
      line += kHex[m.data[k] >> 4];
      line += kHex[m.data[k] & 0x0Fu];
    }
    line += '\n';
    if (std::fwrite(line.data(), 1, line.size(), out_) != line.size()) {
      failed_ = true;
      return I2cError::transient;
    }
  }
  return I2cError::none;
}

}  // namespace mien::hal
