#include "mien/hal/fake_i2c_bus.hpp"

namespace mien::hal {

I2cError FakeI2cBus::open(const char* path) {
  if (path_ != path || faults_.absent) return I2cError::absent;
  if (faults_.permission_denied) return I2cError::permission_denied;
  open_ = true;
  ++opens_;
  return I2cError::none;
}

I2cError FakeI2cBus::transfer(I2cMessage* messages, std::size_t count) {
  if (!open_ || faults_.absent) return I2cError::absent;
  if (faults_.transient_transfers > 0) {
    --faults_.transient_transfers;
    return I2cError::transient;
  }
  for (std::size_t i = 0; i < count; ++i) {
    I2cMessage& m = messages[i];
    const auto it = targets_.find(m.address);
    if (it == targets_.end()) return I2cError::no_ack;
    const bool acked = m.read ? it->second->on_read(m.data, m.size) : it->second->on_write(m.data, m.size);
    if (!acked) return I2cError::no_ack;
    log_.push_back({m.address, m.read, std::vector<std::uint8_t>(m.data, m.data + m.size)});
  }
  return I2cError::none;
}

}  // namespace mien::hal
