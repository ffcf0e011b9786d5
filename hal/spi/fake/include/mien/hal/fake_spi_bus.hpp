// An SpiBus for tests: records each transfer (chip select low to high) as
// the bytes clocked out, and hands them to a listener, e.g. a shift into a
// MAX7219 chain model.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mien/hal/spi_bus.hpp"

namespace mien::hal {

struct FakeSpiFaults {
  bool absent = false;
  bool permission_denied = false;
  std::uint32_t max_speed_hz = 0;  // > 0: open refuses a faster clock (unsupported)
  int transient_transfers = 0;
};

class FakeSpiBus final : public SpiBus {
 public:
  explicit FakeSpiBus(std::string path = "/dev/spidev0.0") : path_(std::move(path)) {}

  SpiError open(const char* path, const SpiConfig& config) override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  SpiError transfer(const SpiSegment* segments, std::size_t count) override;

  void set_faults(const FakeSpiFaults& f) { faults_ = f; }
  // Called once per transfer with every byte clocked out under that chip select.
  void on_transfer(std::function<void(const std::vector<std::uint8_t>&)> listener) { listener_ = std::move(listener); }
  const std::vector<std::vector<std::uint8_t>>& transfers() const { return transfers_; }
  const SpiConfig& config() const { return config_; }

 private:
  std::string path_;
  FakeSpiFaults faults_;
  SpiConfig config_;
  bool open_ = false;
  std::function<void(const std::vector<std::uint8_t>&)> listener_;
  std::vector<std::vector<std::uint8_t>> transfers_;
};

}  // namespace mien::hal
