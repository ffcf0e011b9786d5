// The Pololu Maestro servo head (transport "maestro"): LinkServoOutput over
// a MaestroLink, on libserialport or on the serial capture (the bytes exactly
// as they would go to the port). Written from the loop's thread: every write
// is bounded by the link's timeouts.
#include "mien/hal/capture.hpp"
#include "mien/hal/libserialport_port.hpp"
#include "mien/rig/maestro_link.hpp"
#include "servo_link_backend.hpp"

namespace mien::rig {
namespace {

MaestroLinkOptions maestro_options(const BackendContext& c) {
  MaestroLinkOptions o;
  o.port = c.board.maestro.port;
  o.model_channels = c.board.maestro.channels;
  o.baud = c.board.maestro.baud;
  o.require_hardware = c.require_hardware;
  o.check_extra_bytes = c.capture == nullptr;
  return o;
}

const char* failsafe_words(const std::vector<ChannelSpec>& channels) {
  bool neutral = false, limp = false;
  for (const ChannelSpec& ch : channels) {
    neutral = neutral || (ch.used && ch.failsafe == Failsafe::neutral);
    limp = limp || (ch.used && ch.failsafe == Failsafe::limp);
  }
  return neutral && limp ? "neutral and limp" : neutral ? "neutral" : limp ? "limp" : "hold";
}

class MaestroBackend final : public ServoLinkBackend {
 public:
  explicit MaestroBackend(const BackendContext& c)
      : ServoLinkBackend(c, "Maestro"),
        port_(c.capture),
        link_(port_.device(), c.clock, maestro_options(c), channel_specs(c.board.servos), log_) {
    attach(c.board, link_);
  }
  bool capture_failed() const override { return port_.capture_failed(); }

 private:
  void counters_detail(std::ostream& s) const override { s << ", " << link_.error_reports() << " error reports"; }
  void failsafe_detail(std::ostream& s) const override { s << "(" << failsafe_words(link_.channels()) << ") "; }

  CaptureOrReal<hal::SerialPort, hal::SerialCapturePort, hal::LibserialportPort> port_;
  MaestroLink link_;
};

}  // namespace

std::unique_ptr<RigBackend> open_maestro_backend(const BackendContext& context, int& exit_code) {
  return open_servo_link_backend<MaestroBackend>(context, exit_code);
}

}  // namespace mien::rig
