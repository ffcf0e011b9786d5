// The Pololu Maestro servo head (transport "maestro"): LinkServoOutput over
// a MaestroLink, on libserialport or on the serial capture (the bytes exactly
// as they would go to the port). Written from the loop's thread: every write
// is bounded by the link's timeouts.
#include <memory>
#include <sstream>

#include "mien/firmware/exit_codes.hpp"
#include "mien/hal/capture.hpp"
#include "mien/hal/libserialport_port.hpp"
#include "mien/rig/maestro_link.hpp"
#include "mien/rig/rig_backend.hpp"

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

class MaestroBackend final : public RigBackend {
 public:
  explicit MaestroBackend(const BackendContext& c)
      : log_(c.err),
        captured_(c.capture != nullptr ? std::make_unique<hal::SerialCapturePort>(c.capture) : nullptr),
        real_(captured_ ? nullptr : std::make_unique<hal::LibserialportPort>()),
        link_(captured_ ? static_cast<hal::SerialPort&>(*captured_) : *real_, c.clock, maestro_options(c),
              channel_specs(c.board.servos), log_),
        output_(c.board, link_) {}

  // --require-hardware fails here, nothing sent.
  bool connect() { return link_.ensure_connected() || !link_.fatal(); }

  hal::FrameSink& sink() override { return output_; }
  bool stop(Tick /*last_tick*/) override {
    failsafe_sent_ = link_.send_failsafe();
    link_.close();
    return !link_.fatal();
  }
  bool output_ok() const override { return true; }  // a failed write is a reconnect, a fatal link stop()'s
  const char* write_failure() const override { return "Maestro write failed"; }
  std::string summary(bool stopped, std::uint32_t /*frames*/) const override {
    std::ostringstream s;
    s << (stopped ? "stopped" : "streamed") << ": " << link_.frames_sent() << " frames sent to the Maestro, "
      << link_.frames_dropped() << " dropped, " << link_.reconnects() << " reconnects, " << link_.error_reports()
      << " error reports; failsafe ("
      << failsafe_words(link_.channels()) << ") " << (failsafe_sent_ ? "sent" : "not sent (not connected)");
    return s.str();
  }
  bool capture_failed() const override { return captured_ != nullptr && captured_->failed(); }

 private:
  LinkLog log_;
  std::unique_ptr<hal::SerialCapturePort> captured_;  // one of the two
  std::unique_ptr<hal::LibserialportPort> real_;
  MaestroLink link_;
  LinkServoOutput output_;
  bool failsafe_sent_ = false;
};

}  // namespace

std::unique_ptr<RigBackend> open_maestro_backend(const BackendContext& context, int& exit_code) {
  auto backend = std::make_unique<MaestroBackend>(context);
  if (backend->connect()) return backend;
  exit_code = firmware::kExitFailure;  // the link said why
  return nullptr;
}

}  // namespace mien::rig
