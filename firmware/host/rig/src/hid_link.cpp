#include "mien/rig/hid_link.hpp"

#include <cstdio>

namespace mien::rig {
namespace {

std::string hex4(std::uint16_t v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04x", v);
  return b;
}

}  // namespace

void LinkLog::line(const std::string& text) {
  std::lock_guard lock(mutex_);
  out_ << text << '\n' << std::flush;
}

HidLink::HidLink(hal::HidDevice& device, hal::Clock& clock, HidLinkOptions options, std::vector<std::uint16_t> failsafe,
                 LinkLog& log)
    : device_(device), clock_(clock), options_(std::move(options)), failsafe_(std::move(failsafe)), log_(log) {}

std::string HidLink::udev_rule() const {
  return "KERNEL==\"hidraw*\", ATTRS{idVendor}==\"" + hex4(options_.vendor_id) + "\", ATTRS{idProduct}==\"" +
         hex4(options_.product_id) + "\", MODE=\"0660\", GROUP=\"plugdev\"";
}

std::string HidLink::seen_summary(const std::vector<hal::HidDeviceInfo>& all) const {
  if (all.empty()) return "none";
  std::string s;
  for (const auto& d : all) {
    if (!s.empty()) s += ", ";
    s += hex4(d.vendor_id) + ":" + hex4(d.product_id) + " " + d.path;
    if (!d.product.empty()) s += " (" + d.product + ")";
  }
  return s;
}

bool HidLink::ensure_connected() {
  if (connected_) return true;
  if (fatal_) return false;
  const std::uint32_t now = clock_.now_us();
  if (ever_tried_ && static_cast<std::int32_t>(now - last_scan_us_) < static_cast<std::int32_t>(options_.rescan_interval_us))
    return false;
  const bool first = !ever_tried_;
  ever_tried_ = true;
  last_scan_us_ = now;
  const bool ok = try_connect();
  if (!ok && first && options_.require_hardware) fatal_ = true;
  return ok;
}

bool HidLink::try_connect() {
  const std::string want = hex4(options_.vendor_id) + ":" + hex4(options_.product_id);
  const auto candidates = device_.enumerate(options_.vendor_id, options_.product_id);
  const hal::HidDeviceInfo* chosen = nullptr;
  for (const auto& d : candidates)
    if (options_.serial.empty() || d.serial == options_.serial) {
      chosen = &d;
      break;
    }
  if (chosen == nullptr) {
    const std::string seen = seen_summary(device_.enumerate(0, 0));
    if (options_.require_hardware && !ever_connected_) {
      log_.line("mien: error: no HID device " + want + " found (seen: " + seen + ")");
    } else if (seen != last_seen_) {
      log_.line("mien: waiting for HID device " + want + " (seen: " + seen + "); the engine keeps running");
    }
    last_seen_ = seen;
    return false;
  }
  last_seen_.clear();
  const hal::HidError e = device_.open(chosen->path);
  if (e != hal::HidError::none) {
    std::string msg;
    if (e == hal::HidError::permission_denied)
      msg = "mien: cannot open " + chosen->path + ": permission denied; add the udev rule '" + udev_rule() +
            "' to /etc/udev/rules.d/70-mien.rules, run 'udevadm control --reload && udevadm trigger' and replug";
    else
      msg = "mien: cannot open " + chosen->path + ": " + hal::hid_error_name(e) + "; retrying";
    if (msg != last_open_error_ || options_.require_hardware) log_.line(msg);
    last_open_error_ = msg;
    if (options_.require_hardware && !ever_connected_) fatal_ = true;
    return false;
  }
  last_open_error_.clear();
  // Device info, read at every open: a replugged device may be another one.
  std::uint8_t buf[hal::hidp::kReportSize] = {hal::hidp::kFeatureReportId};
  const hal::HidResult r = device_.get_feature(buf, sizeof buf);
  hal::hidp::DeviceInfo info;
  const hal::hidp::DecodeError de = r.ok() ? hal::hidp::decode_feature(buf, static_cast<std::size_t>(r.bytes), info)
                                           : hal::hidp::DecodeError::wrong_size;
  if (de == hal::hidp::DecodeError::unsupported_version) {
    log_.line("mien: error: " + chosen->path + " speaks mien HID protocol " + std::to_string(info.major) + "." +
              std::to_string(info.minor) + ", this mien speaks " + std::to_string(hal::hidp::kProtocolMajor) +
              ".x: refused (update the device firmware or mien)");
    device_.close();
    fatal_ = true;
    return false;
  }
  if (de != hal::hidp::DecodeError::none) {
    log_.line("mien: " + chosen->path + ": bad device-info report (" +
              (r.ok() ? std::string(hal::hidp::decode_error_name(de)) : std::string(hal::hid_error_name(r.error))) +
              "); retrying");
    device_.close();
    return false;
  }
  if (info.channels < options_.channels_needed) {
    log_.line("mien: error: " + chosen->path + " has " + std::to_string(info.channels) + " channels, the board uses " +
              std::to_string(options_.channels_needed) + ": refused");
    device_.close();
    fatal_ = true;
    return false;
  }
  info_ = info;
  path_ = chosen->path;
  connected_ = true;
  // The failsafe table first: from here on the device's watchdog knows what to do.
  if (!write_frame(failsafe_, hal::hidp::kFlagFailsafe, 0)) return false;
  ++generation_;
  log_.line(std::string("mien: HID device ") + path_ + (ever_connected_ ? " reconnected" : " connected") +
            " (protocol " + std::to_string(info.major) + "." + std::to_string(info.minor) + ", " +
            std::to_string(info.channels) + " channels, watchdog " + std::to_string(info.watchdog_ms) + " ms)" +
            (ever_connected_ ? "; re-armed from the failsafe position through the rate limiter" : ""));
  if (ever_connected_) ++reconnects_;
  ever_connected_ = true;
  return true;
}

bool HidLink::write_frame(const std::vector<std::uint16_t>& values, std::uint8_t flags, std::uint32_t tick) {
  hal::hidp::OutputFragment fragments[(hal::hidp::kMaxChannels + hal::hidp::kMaxValuesPerReport - 1) /
                                      hal::hidp::kMaxValuesPerReport];
  const std::size_t n =
      hal::hidp::fragment_frame(values.data(), values.size(), flags, sequence_, tick, fragments, std::size(fragments));
  for (std::size_t i = 0; i < n; ++i) {
    const hal::hidp::Report report = hal::hidp::encode_output(fragments[i]);
    const hal::HidResult r = device_.write(report.data(), report.size());
    if (!r.ok()) {
      lost(hal::hid_error_name(r.error));
      return false;
    }
  }
  ++sequence_;
  return true;
}

void HidLink::lost(const char* why) {
  log_.line("mien: HID device " + path_ + " lost (" + why + ") after " + std::to_string(frames_sent_) +
            " frames; reconnecting, the engine keeps running");
  device_.close();
  connected_ = false;
  ever_tried_ = false;  // look again at once
}

HidLink::Outcome HidLink::send_frame(const std::vector<std::uint16_t>& channel_values, std::uint32_t tick,
                                     std::uint32_t generation) {
  if (!ensure_connected()) {
    ++dropped_disconnected_;
    return fatal_ ? Outcome::fatal : Outcome::dropped;
  }
  if (generation != generation_) {  // computed before this (re)connect: would jump
    ++dropped_disconnected_;
    return Outcome::dropped;
  }
  std::vector<std::uint16_t> v = channel_values;
  if (!write_frame(v, hal::hidp::kFlagArm, tick)) {
    ++dropped_disconnected_;
    return Outcome::dropped;
  }
  ++frames_sent_;
  return Outcome::sent;
}

bool HidLink::send_failsafe(std::uint32_t tick) {
  if (!connected_) return false;
  return write_frame(failsafe_, hal::hidp::kFlagFailsafe, tick);
}

void HidLink::close() {
  if (connected_) device_.close();
  connected_ = false;
}

}  // namespace mien::rig
