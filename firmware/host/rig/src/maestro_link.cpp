#include "mien/rig/maestro_link.hpp"

#include "mien/hal/maestro_protocol.hpp"
#include "mien/text.hpp"

namespace mien::rig {
namespace mp = hal::maestro_protocol;

namespace {

std::string hex4(std::uint16_t v) { return hex_text(v, 4); }

void append(std::vector<std::uint8_t>& out, const mp::Command4& c) { out.insert(out.end(), c.begin(), c.end()); }

// The Maestro's error register has 9 bits (maestro_protocol.hpp's names).
constexpr std::uint16_t kKnownErrorBits = 0x01FF;

}  // namespace

void maestro_frame_bytes(const std::vector<ChannelSpec>& channels, const std::vector<std::uint16_t>& qus, bool multiple,
                         std::vector<std::uint8_t>& out) {
  out.clear();
  std::size_t ch = 0;
  while (ch < channels.size()) {
    if (!channels[ch].used) {
      ++ch;
      continue;
    }
    std::size_t end = ch;
    while (end < channels.size() && channels[end].used) ++end;
    if (multiple && end - ch >= 2) {
      std::uint8_t packet[3 + 2 * 24];
      const std::size_t n = mp::set_multiple_targets(static_cast<std::uint8_t>(ch), qus.data() + ch, end - ch, packet,
                                                     sizeof packet);
      out.insert(out.end(), packet, packet + n);
    } else {
      for (std::size_t c = ch; c < end; ++c) append(out, mp::set_target(static_cast<std::uint8_t>(c), qus[c]));
    }
    ch = end;
  }
}

MaestroLink::MaestroLink(hal::SerialPort& port, hal::Clock& clock, MaestroLinkOptions options,
                         std::vector<ChannelSpec> channels, LinkLog& log)
    : ServoLink(clock, std::move(channels), options.require_hardware, log), port_(port), options_(std::move(options)) {}

bool MaestroLink::try_connect() {
  const hal::SerialError e = port_.open(options_.port.c_str(), options_.baud);
  if (e != hal::SerialError::none) {
    if (first_try_failing())
      say_once("mien: error: no Maestro at " + options_.port + " (" + hal::serial_error_name(e) + ")");
    else if (e == hal::SerialError::permission_denied)
      say_once("mien: cannot open " + options_.port + ": permission denied; add yourself to its group "
               "('sudo usermod -aG dialout $USER', then log in again); retrying");
    else
      say_once("mien: waiting for the Maestro at " + options_.port + " (" + hal::serial_error_name(e) +
               "); the engine keeps running");
    return false;
  }
  // The host limits speed and acceleration: the device must add no limiter of its own.
  buffer_.clear();
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    if (!channels_[ch].used) continue;
    append(buffer_, mp::set_speed(static_cast<std::uint8_t>(ch), 0));
    append(buffer_, mp::set_acceleration(static_cast<std::uint8_t>(ch), 0));
  }
  const hal::SerialResult r = port_.write(buffer_.data(), buffer_.size(), options_.write_timeout_ms);
  if (!r.ok()) {
    port_.close();
    say_once("mien: waiting for the Maestro at " + options_.port + " (" + hal::serial_error_name(r.error) +
             " at the first write); retrying");
    if (first_try_failing()) make_fatal();
    return false;
  }
  stalls_ = unanswered_ = 0;
  // Errors left from before this run (a previous host's bytes) are not this run's: read and forget.
  const std::uint8_t get_errors = mp::kGetErrors;
  std::uint8_t stale[2] = {};
  if (port_.write(&get_errors, 1, options_.write_timeout_ms).ok()) port_.read(stale, 2, options_.read_timeout_ms);
  last_errors_us_ = clock_.now_us();
  connected_now("mien: Maestro " + options_.port + " connected (" + std::to_string(options_.model_channels) +
                    " channels, " + (options_.model_channels >= 12 ? "Set Multiple Targets" : "Set Target") +
                    "; speed and acceleration limited on the host)",
                "mien: Maestro " + options_.port +
                    " reconnected; re-armed from the failsafe position through the rate limiter");
  return true;
}

bool MaestroLink::write(const std::vector<std::uint8_t>& bytes) {
  const hal::SerialResult r = port_.write(bytes.data(), bytes.size(), options_.write_timeout_ms);
  if (r.ok()) {
    stalls_ = 0;
    return true;
  }
  if (r.error == hal::SerialError::timeout && ++stalls_ < options_.stalls_before_lost) return false;  // dropped
  lost(name(), r.error == hal::SerialError::timeout ? "writes stalled" : hal::serial_error_name(r.error));
  return false;
}

bool MaestroLink::write_frame(const std::vector<std::uint16_t>& clamped_qus) {
  maestro_frame_bytes(channels_, clamped_qus, options_.model_channels >= 12, buffer_);
  if (!write(buffer_)) return false;
  if (static_cast<std::int32_t>(clock_.now_us() - last_errors_us_) >= static_cast<std::int32_t>(options_.errors_interval_us))
    poll_errors();
  return true;  // the frame went out whatever Get Errors says
}

void MaestroLink::bad_answer(const std::string& why) {
  ++bad_answers_;
  if (++unanswered_ >= options_.stalls_before_lost) {
    lost(name(), "stopped answering Get Errors");
    return;
  }
  log_.line("mien: " + name() + ": " + why + "; retrying");
}

void MaestroLink::poll_errors() {
  last_errors_us_ = clock_.now_us();
  const std::uint8_t get_errors = mp::kGetErrors;
  const hal::SerialResult w = port_.write(&get_errors, 1, options_.write_timeout_ms);
  if (!w.ok()) {
    if (w.error != hal::SerialError::timeout) lost(name(), hal::serial_error_name(w.error));
    return;
  }
  std::uint8_t answer[2] = {};
  const hal::SerialResult r = port_.read(answer, 2, options_.read_timeout_ms);
  if (r.error == hal::SerialError::absent) {
    lost(name(), hal::serial_error_name(r.error));
    return;
  }
  if (!r.ok()) {
    bad_answer("no answer to Get Errors within " + std::to_string(options_.read_timeout_ms) +
               " ms (is its serial mode USB Dual Port?)");
    return;
  }
  // More than two bytes, or bits the register does not have: not an answer to our question.
  std::uint8_t extra[64];
  const hal::SerialResult more =
      options_.check_extra_bytes ? port_.read(extra, sizeof extra, 0) : hal::SerialResult{0, hal::SerialError::timeout};
  const auto bits = static_cast<std::uint16_t>(answer[0] | (answer[1] << 8));
  if (more.bytes > 0 || (bits & ~kKnownErrorBits) != 0) {
    bad_answer("answered garbage to Get Errors (" + std::to_string(2 + more.bytes) + " bytes, first " + hex4(bits) +
               ")");
    return;
  }
  unanswered_ = 0;
  if (bits == 0) return;
  ++error_reports_;
  errors_seen_ = static_cast<std::uint16_t>(errors_seen_ | bits);
  log_.line("mien: " + name() + " reports errors " + hex4(bits) + ": " + mp::error_bits_text(bits));
}

bool MaestroLink::send_failsafe() {
  if (!connected()) return false;
  buffer_.clear();
  for (std::size_t ch = 0; ch < channels_.size(); ++ch) {
    const ChannelSpec& c = channels_[ch];
    if (!c.used || c.failsafe == Failsafe::hold) continue;  // hold: keep the last pulse
    append(buffer_, mp::set_target(static_cast<std::uint8_t>(ch), c.failsafe == Failsafe::limp ? 0 : c.neutral_qus));
  }
  if (buffer_.empty()) return true;
  return port_.write(buffer_.data(), buffer_.size(), options_.write_timeout_ms).ok();
}

}  // namespace mien::rig
