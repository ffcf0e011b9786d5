#include "mien/hal/libserialport_port.hpp"

#include <libserialport.h>

#include "mien/hal/serial_errno.hpp"

namespace mien::hal {

SerialError LibserialportPort::open(const char* path, std::uint32_t baud) {
  close();
  // Asked first: sp_get_port_by_name reports a missing node as a bad argument.
  if (!serial_path_exists(path)) return SerialError::absent;
  sp_port* port = nullptr;
  // A node without a sysfs tty entry is not a serial port libserialport can drive.
  if (sp_get_port_by_name(path, &port) != SP_OK) return SerialError::absent;
  if (sp_open(port, SP_MODE_READ_WRITE) != SP_OK) {
    const SerialError e = serial_error_from_errno(sp_last_error_code(), serial_path_exists(path));
    sp_free_port(port);
    return e;
  }
  // sp_open leaves the line raw (no echo, no CR/LF translation, no
  // XON/XOFF); the frame format is set explicitly: 8N1, no flow control.
  const bool configured = sp_set_baudrate(port, static_cast<int>(baud)) == SP_OK && sp_set_bits(port, 8) == SP_OK &&
                          sp_set_parity(port, SP_PARITY_NONE) == SP_OK && sp_set_stopbits(port, 1) == SP_OK &&
                          sp_set_flowcontrol(port, SP_FLOWCONTROL_NONE) == SP_OK;
  if (!configured) {
    const SerialError e = serial_error_from_errno(sp_last_error_code(), serial_path_exists(path));
    sp_close(port);
    sp_free_port(port);
    return e == SerialError::none ? SerialError::transient : e;
  }
  port_ = port;
  path_ = path;
  return SerialError::none;
}

void LibserialportPort::close() {
  if (port_ == nullptr) return;
  sp_close(port_);
  sp_free_port(port_);
  port_ = nullptr;
}

SerialError LibserialportPort::last_failure() const {
  return serial_error_from_errno(sp_last_error_code(), serial_path_exists(path_.c_str()));
}

SerialResult LibserialportPort::write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) {
  if (port_ == nullptr) return {0, SerialError::absent};
  // libserialport's blocking calls take 0 as "wait forever": 0 here means do not wait.
  const sp_return n = timeout_ms == 0 ? sp_nonblocking_write(port_, data, size)
                                      : sp_blocking_write(port_, data, size, timeout_ms);
  if (n < 0) return {0, last_failure()};
  const auto written = static_cast<std::size_t>(n);
  if (written == size) return {written, SerialError::none};
  return {written, serial_path_exists(path_.c_str()) ? SerialError::timeout : SerialError::absent};
}

SerialResult LibserialportPort::read(std::uint8_t* buffer, std::size_t size, unsigned timeout_ms) {
  if (port_ == nullptr) return {0, SerialError::absent};
  const sp_return n = timeout_ms == 0 ? sp_nonblocking_read(port_, buffer, size)
                                      : sp_blocking_read(port_, buffer, size, timeout_ms);
  if (n < 0) return {0, last_failure()};
  const auto got = static_cast<std::size_t>(n);
  if (got == size) return {got, SerialError::none};
  // A removed CDC-ACM device can also look like silence: its node tells.
  return {got, serial_path_exists(path_.c_str()) ? SerialError::timeout : SerialError::absent};
}

std::vector<SerialPortListing> list_serial_ports() {
  std::vector<SerialPortListing> out;
  sp_port** ports = nullptr;
  if (sp_list_ports(&ports) != SP_OK) return out;
  for (sp_port** p = ports; *p != nullptr; ++p) {
    SerialPortListing l;
    const char* name = sp_get_port_name(*p);
    l.path = name != nullptr ? name : "";
    if (sp_get_port_transport(*p) == SP_TRANSPORT_USB) {
      int vid = 0, pid = 0;
      if (sp_get_port_usb_vid_pid(*p, &vid, &pid) == SP_OK) {
        l.vendor_id = static_cast<std::uint16_t>(vid);
        l.product_id = static_cast<std::uint16_t>(pid);
      }
      const char* product = sp_get_port_usb_product(*p);
      const char* serial = sp_get_port_usb_serial(*p);
      l.description = product != nullptr ? product : "";
      l.serial = serial != nullptr ? serial : "";
    }
    if (l.description.empty()) {
      const char* d = sp_get_port_description(*p);
      l.description = d != nullptr ? d : "";
    }
    out.push_back(std::move(l));
  }
  sp_free_port_list(ports);
  return out;
}

const char* maestro_model_name(std::uint16_t vendor_id, std::uint16_t product_id) {
  if (vendor_id != 0x1FFB) return "";
  switch (product_id) {
    case 0x0089: return "Micro Maestro 6";
    case 0x008A: return "Mini Maestro 12";
    case 0x008B: return "Mini Maestro 18";
    case 0x008C: return "Mini Maestro 24";
    default: return "";
  }
}

}  // namespace mien::hal
