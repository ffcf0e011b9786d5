#include "mien/hal/maestro_model.hpp"

namespace mien::hal {

using namespace maestro;

MaestroModel::MaestroModel(std::size_t channels, std::uint8_t device_number)
    : channels_(channels), device_number_(device_number), mini_(channels >= 12) {}

void MaestroModel::receive(const std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) byte(data[i]);
}

std::size_t MaestroModel::transmit(std::uint8_t* out, std::size_t max) {
  std::size_t n = 0;
  while (n < max && !answer_.empty()) {
    out[n++] = answer_.front();
    answer_.pop_front();
  }
  return n;
}

void MaestroModel::advance_ms(std::uint32_t ms) {
  if (timeout_ms_ == 0) return;
  const bool was_quiet = quiet_ms_ >= timeout_ms_;
  quiet_ms_ = quiet_ms_ + ms < quiet_ms_ ? quiet_ms_ : quiet_ms_ + ms;  // saturating
  if (!was_quiet && quiet_ms_ >= timeout_ms_) {
    errors_ |= kErrSerialTimeout;
    go_home();
  }
}

void MaestroModel::byte(std::uint8_t b) {
  if (pololu_ == 1) {  // the device number: 7 bits
    if ((b & 0x80u) != 0) {
      pololu_ = 0;
      reject();
      byte(b);  // a command byte starts over
      return;
    }
    for_us_ = b == device_number_;
    pololu_ = 2;
    return;
  }
  if (pololu_ == 2) {  // the command with bit 7 cleared
    pololu_ = 0;
    if ((b & 0x80u) != 0 || !start(static_cast<std::uint8_t>(b | 0x80u))) {
      reject();
      return;
    }
  } else if ((b & 0x80u) != 0) {
    if (command_ != 0) reject();  // the previous packet was cut short
    if (b == kPololuStart) {
      pololu_ = 1;
      return;
    }
    for_us_ = true;
    if (!start(b)) {
      reject();
      return;
    }
  } else {
    if (command_ == 0) {  // a data byte nobody asked for
      reject();
      return;
    }
    data_[got_++] = b;
  }
  if (command_ != 0 && got_ >= data_needed()) execute();
}

bool MaestroModel::start(std::uint8_t command) {
  switch (command) {
    case kSetTarget:
    case kSetSpeed:
    case kSetAcceleration:
    case kGetPosition:
    case kGetMovingState:
    case kGetErrors:
    case kGoHome: break;
    case kSetMultipleTargets:
      if (!mini_) return false;
      break;
    default: return false;
  }
  command_ = command;
  got_ = 0;
  return true;
}

std::size_t MaestroModel::data_needed() const {
  switch (command_) {
    case kSetTarget:
    case kSetSpeed:
    case kSetAcceleration: return 3;
    case kGetPosition: return 1;
    case kSetMultipleTargets:
      // count, first channel, then two bytes per target; a count that does
      // not fit is caught in execute() once the header is in.
      if (got_ < 1) return 1;
      return data_[0] * 2u + 2u > data_.size() ? 2 : data_[0] * 2u + 2u;
    default: return 0;
  }
}

void MaestroModel::reject() {
  command_ = 0;
  got_ = 0;
  errors_ |= kErrSerialProtocol;
  ++invalid_;
}

void MaestroModel::execute() {
  const std::uint8_t command = command_;
  command_ = 0;
  const std::size_t ch = data_[0];
  const auto value = static_cast<std::uint16_t>(data_[1] | (data_[2] << 7));
  const bool per_channel = command == kSetTarget || command == kSetSpeed || command == kSetAcceleration ||
                           command == kGetPosition;
  if (per_channel && ch >= channels_.size()) {
    reject();
    return;
  }
  if (command == kSetMultipleTargets) {
    const std::size_t count = data_[0], first = data_[1];
    if (count == 0 || count * 2 + 2 > data_.size() || first + count > channels_.size()) {
      reject();
      return;
    }
  }
  ++packets_;
  quiet_ms_ = 0;
  if (!for_us_) return;
  switch (command) {
    case kSetTarget: set_target(ch, value); break;
    case kSetSpeed: channels_[ch].speed = value; break;
    case kSetAcceleration: channels_[ch].acceleration = value; break;
    case kGetPosition: answer_u16(channels_[ch].target); break;
    case kGetMovingState: answer_.push_back(0); break;  // motion is not modelled: never moving
    case kGetErrors:
      answer_u16(errors_);
      errors_ = 0;  // reading the register clears it
      break;
    case kGoHome: go_home(); break;
    case kSetMultipleTargets:
      for (std::size_t i = 0; i < data_[0]; ++i)
        set_target(data_[1] + i, static_cast<std::uint16_t>(data_[2 + 2 * i] | (data_[3 + 2 * i] << 7)));
      break;
    default: break;
  }
  if (command == kSetSpeed || command == kSetAcceleration)
    log_.push_back({command, static_cast<std::uint8_t>(ch), value});
}

void MaestroModel::set_target(std::size_t ch, std::uint16_t target) {
  MaestroChannel& c = channels_[ch];
  if (target != 0) target = target < c.min ? c.min : target > c.max ? c.max : target;
  c.target = target;
  log_.push_back({kSetTarget, static_cast<std::uint8_t>(ch), target});
}

void MaestroModel::go_home() {
  for (MaestroChannel& c : channels_) {
    if (c.home == MaestroHome::off) c.target = 0;
    else if (c.home == MaestroHome::go_to) c.target = c.home_target;
  }
}

void MaestroModel::answer_u16(std::uint16_t v) {
  answer_.push_back(static_cast<std::uint8_t>(v & 0xFFu));  // low byte first
  answer_.push_back(static_cast<std::uint8_t>(v >> 8));
}

}  // namespace mien::hal
