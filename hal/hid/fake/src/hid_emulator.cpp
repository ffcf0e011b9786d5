#include "mien/hal/hid_emulator.hpp"

#include <algorithm>
#include <cstring>

namespace mien::hal {
namespace {

hid_device::DeviceSettings settings_from(const hidp::DeviceInfo& info) {
  hid_device::DeviceSettings s;
  s.watchdog_ms = info.watchdog_ms;
  s.protocol_minor = info.minor;
  return s;
}

HidResult copy_report(const hidp::Report& r, std::uint8_t* buffer, std::size_t size) {
  const std::size_t n = std::min(size, r.size());
  std::memcpy(buffer, r.data(), n);
  return {static_cast<int>(n), HidError::none};
}

}  // namespace

HidEmulator::HidEmulator(Clock& clock, hidp::DeviceInfo info, std::string path, std::uint16_t vendor_id,
                         std::uint16_t product_id)
    : clock_(clock),
      core_(settings_from(info), info.channels),
      path_(std::move(path)),
      vendor_id_(vendor_id),
      product_id_(product_id) {}

std::vector<HidDeviceInfo> HidEmulator::enumerate(std::uint16_t vendor_id, std::uint16_t product_id) {
  std::lock_guard lock(mutex_);
  if (!plugged_ && faults_.replug_after_enumerations > 0 &&
      ++enumerations_while_unplugged_ >= faults_.replug_after_enumerations) {
    come_back_locked();
  }
  std::vector<HidDeviceInfo> out;
  if (!plugged_ || faults_.absent) return out;
  if ((vendor_id != 0 && vendor_id != vendor_id_) || (product_id != 0 && product_id != product_id_)) return out;
  HidDeviceInfo d;
  d.path = path_;
  d.vendor_id = vendor_id_;
  d.product_id = product_id_;
  d.manufacturer = "mien";
  d.product = "HID servo controller (emulated)";
  d.serial = "EMU0001";
  out.push_back(d);
  return out;
}

HidError HidEmulator::open(const std::string& path) {
  std::lock_guard lock(mutex_);
  if (path != path_ || !plugged_ || faults_.absent) return HidError::not_found;
  if (faults_.open_permission_denied) return HidError::permission_denied;
  open_ = true;
  ++opens_;
  core_.on_bus_reset();  // a new host session, as after USB enumeration
  frames_since_open_ = 0;
  return HidError::none;
}

void HidEmulator::close() {
  std::lock_guard lock(mutex_);
  open_ = false;
}

bool HidEmulator::is_open() const {
  std::lock_guard lock(mutex_);
  return open_;
}

HidResult HidEmulator::write(const std::uint8_t* report, std::size_t size) {
  std::unique_lock lock(mutex_);
  if (faults_.block_writes) {
    ++blocked_;
    unblocked_.notify_all();
    unblocked_.wait(lock, [this] { return !faults_.block_writes; });
    --blocked_;
  }
  if (!open_ || !plugged_) return {-1, HidError::disconnected};
  if (faults_.transient_write_errors > 0) {
    --faults_.transient_write_errors;
    return {-1, HidError::io};  // the report did not reach the device
  }
  ++reports_;
  const hid_device::Outcome o = core_.on_output_report(report, size, clock_.now_us());
  if (o.verdict == hid_device::Verdict::frame_applied) record_frame_locked(o);
  // Accepted or not, the host cannot tell: interrupt OUT has no answer.
  return {static_cast<int>(size), HidError::none};
}

void HidEmulator::record_frame_locked(const hid_device::Outcome& o) {
  EmulatedFrame ef;
  ef.sequence = o.sequence;
  ef.tick = o.tick;
  ef.flags = o.flags;
  ef.time_us = clock_.now_us();
  ef.values.resize(core_.channel_count());
  for (std::size_t c = 0; c < ef.values.size(); ++c) ef.values[c] = core_.output(c);
  frames_.push_back(std::move(ef));
  ++frames_since_open_;
  if (faults_.unplug_after_frames >= 0 && frames_since_open_ >= faults_.unplug_after_frames &&
      (o.flags & hidp::kFlagFailsafe) == 0) {
    faults_.unplug_after_frames = -1;  // once
    plugged_ = false;
    open_ = false;
    enumerations_while_unplugged_ = 0;
  }
}

void HidEmulator::poll_watchdog() {
  std::lock_guard lock(mutex_);
  core_.poll(clock_.now_us());
}

void HidEmulator::set_limits(std::size_t channel, hid_device::ChannelLimits limits) {
  std::lock_guard lock(mutex_);
  core_.set_limits(channel, limits);
}

HidResult HidEmulator::read(std::uint8_t* buffer, std::size_t size, int /*timeout_ms*/) {
  std::lock_guard lock(mutex_);
  if (!open_ || !plugged_) return {-1, HidError::disconnected};
  // The IN endpoint holds one report, the newest the device queued (at its
  // 10/s rate or on a state change). None queued: the read times out, as
  // hid_read_timeout does, whatever the timeout (the fake clock does not
  // move during a read, so nothing more can become due).
  hidp::Report r;
  if (!core_.next_input_report(r, clock_.now_us())) return {0, HidError::timeout};
  return copy_report(r, buffer, size);
}

HidResult HidEmulator::get_feature(std::uint8_t* buffer, std::size_t size) {
  std::lock_guard lock(mutex_);
  if (!open_ || !plugged_) return {-1, HidError::disconnected};
  if (size < 1 || buffer[0] != hidp::kFeatureReportId) return {-1, HidError::io};
  ++feature_reads_;
  hidp::DeviceInfo info = core_.device_info();
  info.major = faults_.feature_major;
  return copy_report(hidp::encode_feature(info), buffer, size);
}

HidResult HidEmulator::get_input_report(std::uint8_t* buffer, std::size_t size) {
  std::lock_guard lock(mutex_);
  if (!open_ || !plugged_) return {-1, HidError::disconnected};
  if (size < 1 || buffer[0] != hidp::kInputReportId) return {-1, HidError::io};
  core_.poll(clock_.now_us());
  return copy_report(core_.status_report(), buffer, size);
}

void HidEmulator::set_faults(const HidEmulatorFaults& f) {
  std::lock_guard lock(mutex_);
  faults_ = f;
  unblocked_.notify_all();
}

void HidEmulator::release_writes() {
  std::lock_guard lock(mutex_);
  faults_.block_writes = false;
  unblocked_.notify_all();
}

void HidEmulator::unplug() {
  std::lock_guard lock(mutex_);
  plugged_ = false;
  open_ = false;
  enumerations_while_unplugged_ = 0;
}

void HidEmulator::power_loss() {
  std::lock_guard lock(mutex_);
  plugged_ = false;
  open_ = false;
  enumerations_while_unplugged_ = 0;
  core_.power_up(clock_.now_us());
}

void HidEmulator::replug() {
  std::lock_guard lock(mutex_);
  come_back_locked();
}

void HidEmulator::come_back_locked() {
  // Powered from its own supply, the controller kept its clock running
  // while the USB link was down: if the host was silent for longer than
  // the watchdog, the servos are at their failsafe positions by now.
  core_.poll(clock_.now_us());
  plugged_ = true;
}

int HidEmulator::blocked_writers() const {
  std::lock_guard lock(mutex_);
  return blocked_;
}

std::vector<EmulatedFrame> HidEmulator::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}
std::vector<std::uint16_t> HidEmulator::channels() const {
  std::lock_guard lock(mutex_);
  std::vector<std::uint16_t> out(core_.channel_count());
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = core_.output(c);
  return out;
}
hidp::InputStatus HidEmulator::status() const {
  std::lock_guard lock(mutex_);
  return core_.status();
}
std::size_t HidEmulator::reports_received() const {
  std::lock_guard lock(mutex_);
  return reports_;
}
std::size_t HidEmulator::decode_errors() const {
  std::lock_guard lock(mutex_);
  return core_.refused_reports();
}
int HidEmulator::feature_reads() const {
  std::lock_guard lock(mutex_);
  return feature_reads_;
}
int HidEmulator::opens() const {
  std::lock_guard lock(mutex_);
  return opens_;
}

}  // namespace mien::hal
