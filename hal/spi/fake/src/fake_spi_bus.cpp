#include "mien/hal/fake_spi_bus.hpp"

namespace mien::hal {

SpiError FakeSpiBus::open(const char* path, const SpiConfig& config) {
  if (path_ != path || faults_.absent) return SpiError::absent;
  if (faults_.permission_denied) return SpiError::permission_denied;
  if (config.mode > 3 || config.bits_per_word == 0 ||
      (faults_.max_speed_hz > 0 && config.speed_hz > faults_.max_speed_hz))
    return SpiError::unsupported;
  config_ = config;
  open_ = true;
  return SpiError::none;
}

SpiError FakeSpiBus::transfer(const SpiSegment* segments, std::size_t count) {
  if (!open_) return SpiError::absent;
  if (faults_.transient_transfers > 0) {
    --faults_.transient_transfers;
    return SpiError::transient;
  }
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < count; ++i) {
    const SpiSegment& s = segments[i];
    for (std::uint32_t k = 0; k < s.size; ++k) bytes.push_back(s.tx != nullptr ? s.tx[k] : 0);
    if (s.rx != nullptr)
      for (std::uint32_t k = 0; k < s.size; ++k) s.rx[k] = 0;  // MISO idles low: nothing answers
  }
  transfers_.push_back(bytes);
  if (listener_) listener_(transfers_.back());
  return SpiError::none;
}

}  // namespace mien::hal
