#include "mien/hid_device/device_core.hpp"

namespace mien::hid_device {
namespace {

void saturating_increment(std::uint16_t& counter) {
  if (counter < 0xFFFF) ++counter;
}

bool elapsed(std::uint32_t now_us, std::uint32_t since_us, std::uint32_t period_us) {
  return now_us - since_us >= period_us;  // unsigned difference: wrap-safe
}

}  // namespace

DeviceCoreBase::DeviceCoreBase(Storage storage, std::size_t channels, DeviceSettings settings)
    : outputs_(storage.outputs),
      failsafe_(storage.failsafe),
      pending_(storage.pending),
      limits_(storage.limits),
      channels_(channels),
      settings_(settings) {
  power_up(0);
}

void DeviceCoreBase::power_up(std::uint32_t now_us) {
  // No pulses, and limp is the failsafe until the host says otherwise.
  for (std::size_t c = 0; c < channels_; ++c) outputs_[c] = failsafe_[c] = pending_[c] = hidp::kFailsafeLimp;
  status_ = hidp::InputStatus{};
  have_sequence_ = false;
  pending_valid_ = false;
  pending_sequence_ = 0;
  last_valid_us_ = now_us;
  report_due_ = true;
  last_report_us_ = now_us;
  refused_ = 0;
}

void DeviceCoreBase::set_limits(std::size_t channel, ChannelLimits limits) {
  if (channel < channels_ && limits.min_qus <= limits.max_qus) limits_[channel] = limits;
}

hidp::DeviceInfo DeviceCoreBase::device_info() const {
  hidp::DeviceInfo info;
  info.minor = settings_.protocol_minor;
  info.channels = static_cast<std::uint8_t>(channels_);
  info.watchdog_ms = settings_.watchdog_ms;
  return info;
}

void DeviceCoreBase::on_bus_reset() {
  have_sequence_ = false;
  pending_valid_ = false;
}

Outcome DeviceCoreBase::refuse(hidp::DecodeError e) {
  if (e == hidp::DecodeError::bad_crc) saturating_increment(status_.crc_errors);
  ++refused_;
  Outcome o;
  o.error = e;
  return o;
}

Outcome DeviceCoreBase::on_output_report(const std::uint8_t* data, std::size_t size, std::uint32_t now_us) {
  poll(now_us);  // a frame arriving after the watchdog fired does not undo the trip
  hidp::OutputFragment f;
  const hidp::DecodeError e = hidp::decode_output(data, size, f);
  if (e != hidp::DecodeError::none) return refuse(e);
  if (f.first_channel + f.count > channels_) return refuse(hidp::DecodeError::channel_overflow);
  store_fragment(f);
  Outcome o;
  o.sequence = f.sequence;
  o.tick = f.tick;
  o.flags = f.flags;
  o.verdict = (f.flags & hidp::kFlagLast) != 0 ? apply(f, now_us) : Verdict::fragment_stored;
  return o;
}

void DeviceCoreBase::store_fragment(const hidp::OutputFragment& f) {
  if (!pending_valid_ || pending_sequence_ != f.sequence) {
    // A new frame: channels no fragment names get no pulse (limp).
    for (std::size_t c = 0; c < channels_; ++c) pending_[c] = hidp::kFailsafeLimp;
    pending_sequence_ = f.sequence;
    pending_valid_ = true;
  }
  for (std::size_t i = 0; i < f.count; ++i) pending_[f.first_channel + i] = f.values[i];
}

Verdict DeviceCoreBase::apply(const hidp::OutputFragment& last, std::uint32_t now_us) {
  pending_valid_ = false;
  if (have_sequence_) {
    if (last.sequence == status_.last_sequence) {
      saturating_increment(status_.sequence_errors);
      return Verdict::repeat_dropped;
    }
    if (last.sequence != static_cast<std::uint16_t>(status_.last_sequence + 1))
      saturating_increment(status_.sequence_errors);
  }
  have_sequence_ = true;
  status_.last_sequence = last.sequence;
  ++status_.frames_applied;  // wraps, as documented
  last_valid_us_ = now_us;
  if ((last.flags & hidp::kFlagFailsafe) != 0) {
    for (std::size_t c = 0; c < channels_; ++c) failsafe_[c] = pending_[c];
    enter_failsafe();
  } else if ((last.flags & hidp::kFlagArm) != 0) {
    for (std::size_t c = 0; c < channels_; ++c)
      if (pending_[c] != hidp::kNoChange) outputs_[c] = clamped(c, pending_[c]);
    set_state(hidp::DeviceState::armed);
  } else {
    for (std::size_t c = 0; c < channels_; ++c) outputs_[c] = hidp::kFailsafeLimp;
    set_state(hidp::DeviceState::disarmed);
  }
  return Verdict::frame_applied;
}

std::uint16_t DeviceCoreBase::clamped(std::size_t channel, std::uint16_t qus) const {
  if (qus == 0) return 0;  // no pulse stays no pulse
  const ChannelLimits& l = limits_[channel];
  return qus < l.min_qus ? l.min_qus : qus > l.max_qus ? l.max_qus : qus;
}

void DeviceCoreBase::enter_failsafe() {
  for (std::size_t c = 0; c < channels_; ++c) {
    const std::uint16_t fs = failsafe_[c];
    if (fs == hidp::kFailsafeHold) continue;  // keep the last pulse
    outputs_[c] = clamped(c, fs);             // limp (0) or the pulse to go to
  }
  set_state(hidp::DeviceState::failsafe);
}

void DeviceCoreBase::set_state(hidp::DeviceState s) {
  // Every applied frame changes last_sequence; only a state change forces
  // an extra input report (the 10/s ones carry the counters).
  if (s != status_.state) report_due_ = true;
  status_.state = s;
}

void DeviceCoreBase::poll(std::uint32_t now_us) {
  if (settings_.watchdog_ms == 0 || status_.state != hidp::DeviceState::armed) return;
  if (elapsed(now_us, last_valid_us_, std::uint32_t{settings_.watchdog_ms} * 1000u + 1u)) {
    saturating_increment(status_.watchdog_trips);
    enter_failsafe();
  }
}

bool DeviceCoreBase::next_input_report(hidp::Report& out, std::uint32_t now_us) {
  poll(now_us);
  const bool periodic = settings_.status_period_ms != 0 &&
                        elapsed(now_us, last_report_us_, std::uint32_t{settings_.status_period_ms} * 1000u);
  if (!report_due_ && !periodic) return false;
  report_due_ = false;
  last_report_us_ = now_us;
  out = hidp::encode_input(status_);
  return true;
}

}  // namespace mien::hid_device
