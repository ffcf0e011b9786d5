#include "mien/hal/fake_serial_ports.hpp"

namespace mien::hal {

MemorySerialPort::MemorySerialPort(SerialDeviceModel& device, std::string path)
    : device_(device), path_(std::move(path)) {}

SerialError MemorySerialPort::open(const char* path, std::uint32_t baud) {
  if (path_ != path || !present_ || faults_.absent) return SerialError::absent;
  if (faults_.permission_denied) return SerialError::permission_denied;
  open_ = true;
  baud_ = baud;
  ++opens_;
  return SerialError::none;
}

SerialResult MemorySerialPort::write(const std::uint8_t* data, std::size_t size, unsigned /*timeout_ms*/) {
  if (!open_ || !present_) return {0, SerialError::absent};
  if (faults_.transient_writes > 0) {
    --faults_.transient_writes;
    return {0, SerialError::transient};
  }
  std::size_t n = size;
  bool removed = false;
  if (faults_.remove_after_bytes >= 0 && n > static_cast<std::size_t>(faults_.remove_after_bytes)) {
    n = static_cast<std::size_t>(faults_.remove_after_bytes);
    removed = true;
  }
  if (faults_.remove_after_bytes >= 0) faults_.remove_after_bytes -= static_cast<long>(n);
  device_.receive(data, n);
  written_.insert(written_.end(), data, data + n);
  if (removed || faults_.remove_after_bytes == 0) {
    faults_.remove_after_bytes = -1;
    remove();
  }
  if (removed) return {n, SerialError::absent};
  return {n, SerialError::none};
}

SerialResult MemorySerialPort::read(std::uint8_t* buffer, std::size_t size, unsigned /*timeout_ms*/) {
  if (!open_ || !present_) return {0, SerialError::absent};
  // Nothing else can produce bytes while the caller waits: what the model
  // has queued is all there will be, so a short read is a timeout at once.
  const std::size_t n = device_.transmit(buffer, size);
  return {n, n == size ? SerialError::none : SerialError::timeout};
}

void MemorySerialPort::remove() {
  present_ = false;
  open_ = false;
}

void MemorySerialPort::reinsert() { present_ = true; }

}  // namespace mien::hal
