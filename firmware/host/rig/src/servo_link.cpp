#include "mien/rig/servo_link.hpp"

#include <algorithm>

namespace mien::rig {

std::vector<ChannelSpec> channel_specs(const std::vector<Servo>& servos) {
  std::size_t n = 0;
  for (const Servo& s : servos) n = std::max<std::size_t>(n, s.channel + 1u);
  std::vector<ChannelSpec> specs(n);
  for (const Servo& s : servos) {
    ChannelSpec& c = specs[s.channel];
    c.used = true;
    c.min_qus = static_cast<std::uint16_t>(s.pulse_min_us * kQusPerUs);
    c.max_qus = static_cast<std::uint16_t>(s.pulse_max_us * kQusPerUs);
    c.neutral_qus = static_cast<std::uint16_t>(s.pulse_neutral_us * kQusPerUs);
    c.failsafe = s.failsafe;
  }
  return specs;
}

ServoLink::ServoLink(hal::Clock& clock, std::vector<ChannelSpec> channels, bool require_hardware, LinkLog& log)
    : clock_(clock), channels_(std::move(channels)), log_(log), require_hardware_(require_hardware) {}

bool ServoLink::ensure_connected() {
  if (connected_) return true;
  if (fatal_) return false;
  const std::uint32_t now = clock_.now_us();
  if (ever_tried_ && static_cast<std::int32_t>(now - last_scan_us_) < static_cast<std::int32_t>(rescan_interval_us_))
    return false;
  const bool first = !ever_tried_;
  ever_tried_ = true;
  last_scan_us_ = now;
  const bool ok = try_connect();
  if (!ok && first && require_hardware_) fatal_ = true;
  return ok && !fatal_;
}

void ServoLink::say_once(const std::string& text) {
  if (text != last_said_ || first_try_failing()) log_.line(text);
  last_said_ = text;
}

void ServoLink::connected_now(const std::string& line_first, const std::string& line_again) {
  connected_ = true;
  last_said_.clear();
  ++generation_;
  if (ever_connected_) ++reconnects_;
  log_.line(ever_connected_ ? line_again : line_first);
  ever_connected_ = true;
}

void ServoLink::lost(const std::string& what, const std::string& why) {
  if (!connected_) return;
  connected_ = false;
  last_scan_us_ = clock_.now_us();
  log_.line("mien: " + what + " lost (" + why + ") after " + std::to_string(frames_sent_) +
            " frames; reconnecting, the engine keeps running");
  close();
}

ServoLink::Outcome ServoLink::send_frame(const std::vector<std::uint16_t>& channel_qus, std::uint32_t generation) {
  if (fatal_) return Outcome::fatal;
  if (!ensure_connected() || generation != generation_) {
    ++dropped_;
    return fatal_ ? Outcome::fatal : Outcome::dropped;
  }
  // The limits once more, on the host, whatever computed the pulses.
  clamped_.assign(channels_.size(), 0);
  for (std::size_t ch = 0; ch < channels_.size() && ch < channel_qus.size(); ++ch)
    if (channels_[ch].used) clamped_[ch] = std::clamp(channel_qus[ch], channels_[ch].min_qus, channels_[ch].max_qus);
  if (!write_frame(clamped_)) {
    ++dropped_;
    return fatal_ ? Outcome::fatal : Outcome::dropped;
  }
  ++frames_sent_;
  return Outcome::sent;
}

LinkServoOutput::LinkServoOutput(const BoardConfig& board, ServoLink& link)
    : mapper_(board.servos, board.tick_hz), link_(link), channels_(link.channels().size(), 0) {}

bool LinkServoOutput::write(const Frame& frame) {
  if (link_.fatal()) return false;
  ++frames_;
  link_.ensure_connected();
  const std::uint32_t generation = link_.generation();
  if (generation != generation_) {
    mapper_.rearm_from_failsafe();
    generation_ = generation;
  }
  mapper_.map(frame, pulses_);
  for (std::size_t i = 0; i < pulses_.size(); ++i) channels_[mapper_.servos()[i].channel] = pulses_[i];
  return link_.send_frame(channels_, generation) != ServoLink::Outcome::fatal;
}

}  // namespace mien::rig
