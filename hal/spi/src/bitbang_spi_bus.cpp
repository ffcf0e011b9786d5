#include "mien/hal/bitbang_spi_bus.hpp"

namespace mien::hal {

bool BitbangSpiBus::set(std::size_t line, bool high) {
  if (known_ && level_[line] == high) return true;
  ++writes_;
  level_[line] = high;
  return lines_.set(line, high);
}

SpiError BitbangSpiBus::open(const char* /*path*/, const SpiConfig& config) {
  if (config.mode != 0 || config.bits_per_word != 8) return SpiError::unsupported;
  // The lines start low (request_outputs); force every level once.
  known_ = false;
  const bool ok = set(kMosi, false) && set(kSclk, false) && set(kCs, true);
  known_ = true;
  open_ = ok;
  return ok ? SpiError::none : SpiError::transient;
}

SpiError BitbangSpiBus::transfer(const SpiSegment* segments, std::size_t count) {
  if (!open_) return SpiError::absent;
  if (!set(kCs, false)) return SpiError::transient;
  for (std::size_t i = 0; i < count; ++i) {
    const SpiSegment& s = segments[i];
    for (std::uint32_t k = 0; k < s.size; ++k) {
      const std::uint8_t byte = s.tx != nullptr ? s.tx[k] : 0;
      for (int bit = 7; bit >= 0; --bit)
        if (!set(kMosi, ((byte >> bit) & 1u) != 0) || !set(kSclk, true) || !set(kSclk, false)) return SpiError::transient;
      if (s.rx != nullptr) s.rx[k] = 0;
    }
  }
  return set(kCs, true) ? SpiError::none : SpiError::transient;
}

}  // namespace mien::hal
