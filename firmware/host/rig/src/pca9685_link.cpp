#include "mien/rig/pca9685_link.hpp"

#include "mien/hal/pca9685_protocol.hpp"
#include "mien/text.hpp"

namespace mien::rig {
namespace pp = hal::pca9685;

namespace {

std::string hex2(std::uint8_t v) { return hex_text(v, 2); }

}  // namespace

Pca9685Link::Pca9685Link(hal::I2cBus& bus, hal::GpioLines* oe, hal::Clock& clock, Pca9685LinkOptions options,
                         std::vector<ChannelSpec> channels, LinkLog& log)
    : ServoLink(clock, std::move(channels), options.require_hardware, log),
      bus_(bus),
      oe_(oe),
      options_(std::move(options)),
      prescale_(pp::prescale_for(options_.osc_hz, options_.rate_hz)) {
  if (channels_.size() > pp::kChannels) channels_.resize(pp::kChannels);  // the board check refuses more
}

std::string Pca9685Link::name() const { return "PCA9685 " + options_.bus + " " + hex2(options_.address); }

void Pca9685Link::waiting(const std::string& why) {
  if (first_try_failing())
    say_once("mien: error: no PCA9685 at " + options_.bus + " address " + hex2(options_.address) + " (" + why + ")");
  else
    say_once("mien: waiting for the PCA9685 at " + options_.bus + " address " + hex2(options_.address) + " (" + why +
             "); the engine keeps running");
}

bool Pca9685Link::try_connect() {
  if (!bus_.is_open()) {
    const hal::I2cError e = bus_.open(options_.bus.c_str());
    if (e != hal::I2cError::none) {
      waiting(e == hal::I2cError::permission_denied
                  ? "permission denied: 'sudo usermod -aG i2c $USER', then log in again"
                  : e == hal::I2cError::absent ? "no such I2C bus: enable I2C with raspi-config and load i2c-dev"
                                               : hal::i2c_error_name(e));
      return false;
    }
  }
  if (!initialise()) return false;
  if (oe_ != nullptr && !oe_requested_) {
    const char* names[1] = {options_.oe_line.c_str()};
    std::size_t failed = 0;
    const hal::GpioError g = oe_->request_outputs(options_.oe_chip.c_str(), names, 1, "mien", failed);
    if (g != hal::GpioError::none) {
      log_.line("mien: error: the PCA9685's OE line " + options_.oe_line + ": " + hal::gpio_error_name(g) +
                " (see `mien devices` for the line names)");
      make_fatal();  // a wrong line name does not fix itself
      return false;
    }
    oe_requested_ = true;
  }
  if (!set_oe(false)) return false;  // OE is active low: outputs on
  connected_now("mien: " + name() + " connected (prescale " + std::to_string(prescale_) + " for " +
                    std::to_string(options_.rate_hz) + " Hz at osc_hz " + std::to_string(options_.osc_hz) + ")",
                "mien: " + name() + " reconnected; re-initialised, re-armed from the failsafe position through the "
                                    "rate limiter");
  return true;
}

bool Pca9685Link::write_register(std::uint8_t reg, std::uint8_t value) {
  const std::uint8_t w[2] = {reg, value};
  return bus_.write(options_.address, w, 2) == hal::I2cError::none;
}

bool Pca9685Link::initialise() {
  constexpr auto kAwake = static_cast<std::uint8_t>(pp::kMode1AutoIncrement | pp::kMode1AllCall);
  const bool configured = write_register(pp::kMode1, pp::kMode1Sleep | kAwake) &&
                          write_register(pp::kPreScale, prescale_) && write_register(pp::kMode2, pp::kMode2OutDrv);
  if (!configured) {
    waiting("no acknowledge: check the address jumpers, the wiring and the board's power");
    return false;
  }
  // The failsafe positions before waking: the outputs start where the rate
  // limiter starts, never at whatever the registers held.
  counts_.assign(channels_.size(), kFullOff);
  mask_.assign(channels_.size(), false);
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    if (!channels_[ch].used) continue;
    mask_[ch] = true;
    if (channels_[ch].failsafe == Failsafe::neutral)
      counts_[ch] = pp::off_count_for(channels_[ch].neutral_qus, options_.osc_hz, prescale_);
  }
  if (!write_channels(counts_, mask_) || !write_register(pp::kMode1, kAwake)) {
    waiting("no acknowledge while initialising");
    return false;
  }
  clock_.wait_until_us(clock_.now_us() + 500);  // the oscillator needs 500 µs after SLEEP clears (datasheet 7.3.1.1)
  if (!write_register(pp::kMode1, pp::kMode1Restart | kAwake)) return false;
  last_counts_ = counts_;
  return verified();
}

bool Pca9685Link::verified() {
  if (!options_.verify) return true;
  std::uint8_t pointer = pp::kPreScale, value = 0;
  hal::I2cMessage m[2];
  m[0].address = m[1].address = options_.address;
  m[0].data = &pointer;
  m[0].size = 1;
  m[1].read = true;
  m[1].data = &value;
  m[1].size = 1;
  if (bus_.transfer(m, 2) == hal::I2cError::none && value == prescale_) return true;
  waiting("the device at this address answers PRE_SCALE " + hex2(value) + ", not " + hex2(prescale_) +
          ": not a PCA9685, or it garbles its answers");
  return false;
}

bool Pca9685Link::set_oe(bool high) { return oe_ == nullptr || !oe_requested_ || oe_->set(0, high); }

bool Pca9685Link::write_channels(const std::vector<std::uint16_t>& counts, const std::vector<bool>& write_mask) {
  bytes_.clear();
  messages_.clear();
  starts_.clear();
  std::size_t ch = 0;
  while (ch < counts.size()) {
    if (!write_mask[ch]) {
      ++ch;
      continue;
    }
    const std::size_t start = bytes_.size();
    bytes_.push_back(pp::led_register(ch));
    for (; ch < counts.size() && write_mask[ch]; ++ch) {
      const auto w = pp::channel_write(ch, counts[ch] == kFullOff ? 0 : counts[ch], counts[ch] == kFullOff);
      bytes_.insert(bytes_.end(), w.begin() + 1, w.end());
    }
    hal::I2cMessage m;
    m.address = options_.address;
    m.size = static_cast<std::uint16_t>(bytes_.size() - start);
    messages_.push_back(m);
    starts_.push_back(start);
  }
  if (messages_.empty()) return true;
  // The pointers once bytes_ is complete (it may have moved while growing).
  for (std::size_t i = 0; i < messages_.size(); ++i) messages_[i].data = bytes_.data() + starts_[i];
  ++transactions_;
  return bus_.transfer(messages_.data(), messages_.size()) == hal::I2cError::none;
}

bool Pca9685Link::write_frame(const std::vector<std::uint16_t>& clamped_qus) {
  counts_.assign(channels_.size(), kFullOff);
  mask_.assign(channels_.size(), false);
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    if (!channels_[ch].used) continue;
    counts_[ch] = pp::off_count_for(clamped_qus[ch], options_.osc_hz, prescale_);
    mask_[ch] = counts_[ch] != last_counts_[ch];
  }
  if (!write_channels(counts_, mask_)) {
    lost(name(), "no acknowledge");
    return false;
  }
  for (std::size_t ch = 0; ch < channels_.size(); ++ch)
    if (mask_[ch]) last_counts_[ch] = counts_[ch];
  return true;
}

bool Pca9685Link::send_failsafe() {
  if (!connected()) return false;
  counts_.assign(channels_.size(), kFullOff);
  mask_.assign(channels_.size(), false);
  bool all_limp = true;
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    const ChannelSpec& c = channels_[ch];
    if (!c.used || c.failsafe == Failsafe::hold) {
      all_limp = all_limp && !c.used;
      continue;  // hold: keep the last pulse
    }
    mask_[ch] = true;
    if (c.failsafe == Failsafe::neutral) {
      counts_[ch] = pp::off_count_for(c.neutral_qus, options_.osc_hz, prescale_);
      all_limp = false;
    }
  }
  const bool ok = write_channels(counts_, mask_);
  if (all_limp) return set_oe(true) && ok;  // every output off at once, at the pin
  return ok;
}

void Pca9685Link::close() {
  if (oe_ != nullptr && oe_requested_) oe_->release();
  oe_requested_ = false;
  bus_.close();
}

}  // namespace mien::rig
