// An I2cBus for tests: each message goes to the device model attached at
// its address (no model: no acknowledge), every message is logged, and the
// bus can be made absent, forbidden or flaky.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mien/hal/i2c_bus.hpp"

namespace mien::hal {

// A device on the bus. false from either call: the device did not
// acknowledge (the transfer ends with no_ack).
class I2cTargetModel {
 public:
  virtual bool on_write(const std::uint8_t* data, std::size_t size) = 0;
  virtual bool on_read(std::uint8_t* data, std::size_t size) = 0;

 protected:
  I2cTargetModel() = default;
  I2cTargetModel(const I2cTargetModel&) = default;
  I2cTargetModel& operator=(const I2cTargetModel&) = default;
  ~I2cTargetModel() = default;
};

struct I2cLogEntry {
  std::uint8_t address = 0;
  bool read = false;
  std::vector<std::uint8_t> bytes;  // written, or read back
};

struct FakeI2cFaults {
  bool absent = false;
  bool permission_denied = false;
  int transient_transfers = 0;  // the next N transfers fail with a bus error
};

class FakeI2cBus final : public I2cBus {
 public:
  explicit FakeI2cBus(std::string path = "/dev/i2c-1") : path_(std::move(path)) {}

  I2cError open(const char* path) override;
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  I2cError transfer(I2cMessage* messages, std::size_t count) override;

  void attach(std::uint8_t address, I2cTargetModel& model) { targets_[address] = &model; }
  void detach(std::uint8_t address) { targets_.erase(address); }
  void set_faults(const FakeI2cFaults& f) { faults_ = f; }
  const std::vector<I2cLogEntry>& log() const { return log_; }
  int opens() const { return opens_; }

 private:
  std::string path_;
  std::map<std::uint8_t, I2cTargetModel*> targets_;
  FakeI2cFaults faults_;
  bool open_ = false;
  int opens_ = 0;
  std::vector<I2cLogEntry> log_;
};

}  // namespace mien::hal
