#include "mien/rig/hid_link.hpp"

#include "mien/text.hpp"

namespace mien::rig {
namespace {

std::string hex4(std::uint16_t v) { return hex_text(v, 4, /*bare=*/true); }  // as udev writes USB ids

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
  if (!check_info(*chosen)) return false;
  arm_after_connect(*chosen);
  return connected_;
}

// The device info, read at every open: a replugged device may be another one.
bool HidLink::check_info(const hal::HidDeviceInfo& chosen) {
  std::uint8_t buf[hal::hidp::kReportSize] = {hal::hidp::kFeatureReportId};
  const hal::HidResult r = device_.get_feature(buf, sizeof buf);
  hal::hidp::DeviceInfo info;
  const hal::hidp::DecodeError de = r.ok() ? hal::hidp::decode_feature(buf, static_cast<std::size_t>(r.bytes), info)
                                           : hal::hidp::DecodeError::wrong_size;
  if (de == hal::hidp::DecodeError::unsupported_version) {
    log_.line("mien: error: " + chosen.path + " speaks mien HID protocol " + std::to_string(info.major) + "." +
              std::to_string(info.minor) + ", this mien speaks " + std::to_string(hal::hidp::kProtocolMajor) +
              ".x: refused (update the device firmware or mien)");
    device_.close();
    fatal_ = true;
    return false;
  }
  if (de != hal::hidp::DecodeError::none) {
    log_.line("mien: " + chosen.path + ": bad device-info report (" +
              (r.ok() ? std::string(hal::hidp::decode_error_name(de)) : std::string(hal::hid_error_name(r.error))) +
              "); retrying");
    device_.close();
    return false;
  }
  if (info.channels < options_.channels_needed) {
    log_.line("mien: error: " + chosen.path + " has " + std::to_string(info.channels) + " channels, the board uses " +
              std::to_string(options_.channels_needed) + ": refused");
    device_.close();
    fatal_ = true;
    return false;
  }
  info_ = info;
  return true;
}

// The device's status says where its servos are: still armed at a frame
// sent moments ago (a glitch: carry on, no failsafe snap), in failsafe
// (held servos kept their pulse), or freshly powered up (nothing known).
void HidLink::arm_after_connect(const hal::HidDeviceInfo& chosen) {
  const bool same_device = ever_connected_ && chosen.path == path_ && chosen.serial == serial_;
  path_ = chosen.path;
  serial_ = chosen.serial;
  connected_ = true;
  hal::hidp::InputStatus st;
  have_status_ = read_status(st);
  if (have_status_) status_ = st;  // errors from here on are news
  const SentFrame* last = have_status_ ? sent(st.last_sequence) : nullptr;
  RearmPlan plan;
  plan.resume = same_device && have_status_ && st.state == hal::hidp::DeviceState::armed && last != nullptr &&
                clock_.now_us() - last_sent_us_ <= options_.resume_window_us;
  plan.kept_power = have_status_ && st.state != hal::hidp::DeviceState::disarmed;
  if (last != nullptr) plan.channel_pulses = last->values;
  // The failsafe table first: from here on the device's watchdog knows what
  // to do. A resumed device has it already, and would snap to it.
  if (!plan.resume && !write_frame(failsafe_, hal::hidp::kFlagFailsafe, 0)) {
    if (connected_) device_.close();
    connected_ = false;
    return;
  }
  {
    std::lock_guard lock(plan_mutex_);
    plan_ = plan;
  }
  ++generation_;
  std::string how;
  if (plan.resume) how = "; still armed at frame " + std::to_string(st.last_sequence) + ": resumed without the failsafe";
  else if (ever_connected_) how = "; re-armed from the failsafe position through the rate limiter";
  log_.line(std::string("mien: HID device ") + path_ + (ever_connected_ ? " reconnected" : " connected") +
            " (protocol " + std::to_string(info_.major) + "." + std::to_string(info_.minor) + ", " +
            std::to_string(info_.channels) + " channels, watchdog " + std::to_string(info_.watchdog_ms) + " ms)" + how);
  if (ever_connected_) ++reconnects_;
  if (plan.resume) ++resumes_;
  ever_connected_ = true;
}

RearmPlan HidLink::rearm_plan() const {
  std::lock_guard lock(plan_mutex_);
  return plan_;
}

const HidLink::SentFrame* HidLink::sent(std::uint16_t sequence) const {
  for (const SentFrame& f : recent_)
    if (f.valid && f.sequence == sequence) return &f;
  return nullptr;
}

bool HidLink::read_status(hal::hidp::InputStatus& out) {
  std::uint8_t buf[hal::hidp::kReportSize] = {hal::hidp::kInputReportId};
  const hal::HidResult r = device_.get_input_report(buf, sizeof buf);
  return r.ok() && hal::hidp::decode_input(buf, static_cast<std::size_t>(r.bytes), out) == hal::hidp::DecodeError::none;
}

// The input reports the device queued (10/s and on state changes), read
// without waiting: one line when its CRC errors, sequence errors or
// watchdog trips grew since the last report.
void HidLink::poll_status() {
  for (int i = 0; i < 4; ++i) {
    std::uint8_t buf[hal::hidp::kReportSize] = {};
    const hal::HidResult r = device_.read(buf, sizeof buf, 0);
    if (!r.ok()) return;  // none queued (or gone: the next write says so)
    hal::hidp::InputStatus st;
    if (hal::hidp::decode_input(buf, static_cast<std::size_t>(r.bytes), st) != hal::hidp::DecodeError::none) continue;
    if (have_status_) {
      std::string news;
      const auto grew = [&](std::uint16_t now, std::uint16_t before, const char* one, const char* many) {
        if (now <= before) return;
        const unsigned d = static_cast<unsigned>(now - before);
        news += (news.empty() ? "" : ", ") + std::to_string(d) + " new " + (d == 1 ? one : many) + " (" +
                std::to_string(now) + " since power-up)";
      };
      grew(st.crc_errors, status_.crc_errors, "CRC error", "CRC errors");
      grew(st.sequence_errors, status_.sequence_errors, "sequence error", "sequence errors");
      grew(st.watchdog_trips, status_.watchdog_trips, "watchdog trip", "watchdog trips");
      if (!news.empty()) log_.line("mien: HID device " + path_ + " reports " + news);
    }
    status_ = st;
    have_status_ = true;
  }
}

bool HidLink::write_frame(const std::vector<std::uint16_t>& values, std::uint8_t flags, std::uint32_t tick) {
  hal::hidp::OutputFragment fragments[(hal::hidp::kMaxChannels + hal::hidp::kMaxValuesPerReport - 1) /
                                      hal::hidp::kMaxValuesPerReport];
  const std::size_t n =
      hal::hidp::fragment_frame(values.data(), values.size(), flags, sequence_, tick, fragments, std::size(fragments));
  // The sequence moves on even when a write fails: a frame that reached the
  // device after all is never repeated (the device would drop the repeat).
  const std::uint16_t sequence = sequence_++;
  for (std::size_t i = 0; i < n; ++i) {
    const hal::hidp::Report report = hal::hidp::encode_output(fragments[i]);
    const hal::HidResult r = device_.write(report.data(), report.size());
    if (r.ok()) continue;
    if (r.error == hal::HidError::io || r.error == hal::HidError::timeout) transient_failure(r.error);
    else lost(hal::hid_error_name(r.error));
    return false;
  }
  if (transient_streak_ > 0) {
    log_.line("mien: HID writes to " + path_ + " work again after " + std::to_string(transient_streak_) +
              " failed; the device stayed open");
    transient_streak_ = 0;
  }
  if ((flags & hal::hidp::kFlagArm) != 0) {
    SentFrame& f = recent_[recent_next_];
    recent_next_ = (recent_next_ + 1) % kRecentFrames;
    f.valid = true;
    f.sequence = sequence;
    f.values = values;
    last_sent_us_ = clock_.now_us();
  }
  return true;
}

// The device is still there (its node exists): drop this frame, keep it
// open; only a long streak counts as losing it.
void HidLink::transient_failure(hal::HidError e) {
  ++transient_errors_;
  ++transient_streak_;
  // The device still shows the last frame that got through: the servo
  // stage restarts from it, so the next frame is one tick's move, not a
  // catch-up of every frame dropped.
  const SentFrame& last = recent_[(recent_next_ + kRecentFrames - 1) % kRecentFrames];
  if (last.valid) {
    RearmPlan plan;
    plan.resume = true;
    plan.kept_power = true;
    plan.channel_pulses = last.values;
    {
      std::lock_guard lock(plan_mutex_);
      plan_ = plan;
    }
    ++generation_;
  }
  if (transient_streak_ == 1)
    log_.line("mien: HID write to " + path_ + " failed (" + hal::hid_error_name(e) +
              ") but the device is still there: frame dropped, retrying");
  if (transient_streak_ >= options_.transient_error_limit) {
    transient_streak_ = 0;
    lost((std::to_string(options_.transient_error_limit) + " writes failed in a row").c_str());
  }
}

void HidLink::lost(const char* why) {
  transient_streak_ = 0;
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
  poll_status();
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
