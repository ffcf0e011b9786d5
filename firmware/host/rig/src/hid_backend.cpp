// The HID servo head (transport "hid"): ServoOutput over a HidLink, written
// by the HidWriter thread (synchronously for a capture), to hidapi or to the
// HID capture.
#include <memory>
#include <sstream>

#include "mien/hal/capture.hpp"
#include "mien/hal/hidapi_device.hpp"
#include "mien/rig/hid_link.hpp"
#include "mien/rig/hid_writer.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/rig/rig_backend.hpp"
#include "mien/rig/servo_output.hpp"

namespace mien::rig {
namespace {

HidLinkOptions link_options(const BackendContext& c, std::size_t channels) {
  HidLinkOptions o;
  o.vendor_id = c.board.hid.vendor_id;
  o.product_id = c.board.hid.product_id;
  o.serial = c.board.hid.serial;
  o.require_hardware = c.require_hardware;
  o.channels_needed = channels;
  if (c.capture != nullptr) o.vendor_id = o.product_id = 0;  // the capture answers any ids
  return o;
}

// The capture "device" answers with the board's channel count.
std::unique_ptr<hal::HidCaptureDevice> capture_device(const BackendContext& c, std::size_t channels) {
  if (c.capture == nullptr) return nullptr;
  hal::hidp::DeviceInfo info;
  info.channels = static_cast<std::uint8_t>(channels);
  const hal::hidp::Report feature = hal::hidp::encode_feature(info);
  return std::make_unique<hal::HidCaptureDevice>(c.capture, std::vector<std::uint8_t>(feature.begin(), feature.end()));
}

class HidBackend final : public RigBackend {
 public:
  explicit HidBackend(const BackendContext& c)
      : log_(c.err),
        failsafe_(failsafe_table(c.board.servos)),
        captured_(capture_device(c, failsafe_.size())),
        hidapi_(captured_ ? nullptr : std::make_unique<hal::HidapiDevice>()),
        link_(captured_ ? static_cast<hal::HidDevice&>(*captured_) : *hidapi_, c.clock, link_options(c, failsafe_.size()), failsafe_, log_) {}

  // Before the writer thread: --require-hardware fails here, nothing sent.
  bool connect(const BackendContext& c) {
    link_.ensure_connected();
    if (link_.fatal()) return false;
    writer_ = std::make_unique<HidWriter>(link_, log_, c.capture == nullptr);
    servos_ = std::make_unique<ServoOutput>(c.board, link_, *writer_);
    return true;
  }

  hal::FrameSink& sink() override { return *servos_; }
  bool stop(Tick last_tick) override {
    failsafe_sent_ = writer_->finish(static_cast<std::uint32_t>(last_tick), 1000);
    return !link_.fatal();
  }
  bool output_ok() const override { return true; }  // a failed write is a reconnect, a fatal link stop()'s
  const char* write_failure() const override { return "HID write failed"; }
  std::string summary(bool stopped, std::uint32_t /*frames*/) const override {
    std::ostringstream s;
    s << (stopped ? "stopped" : "streamed") << ": " << link_.frames_sent() << " frames sent, "
      << writer_->dropped_stalled() << " dropped by write stalls, " << link_.frames_dropped_disconnected()
      << " dropped while disconnected, " << link_.reconnects() << " reconnects";
    if (link_.resumes() > 0) s << " (" << link_.resumes() << " resumed after a glitch)";
    if (link_.transient_errors() > 0) s << ", " << link_.transient_errors() << " transient write errors";
    s << "; failsafe "
      << (failsafe_sent_ ? "sent"
          : link_.frames_sent() == 0 ? "not needed (never armed)"
                                     : "not sent (the device's watchdog takes over)");
    return s.str();
  }
  bool stuck() const override { return writer_->stuck(); }
  bool capture_failed() const override { return captured_ != nullptr && captured_->failed(); }

 private:
  LinkLog log_;
  std::vector<std::uint16_t> failsafe_;
  std::unique_ptr<hal::HidCaptureDevice> captured_;  // one of the two
  std::unique_ptr<hal::HidapiDevice> hidapi_;
  HidLink link_;
  std::unique_ptr<HidWriter> writer_;
  std::unique_ptr<ServoOutput> servos_;
  bool failsafe_sent_ = false;
};

}  // namespace

std::unique_ptr<RigBackend> open_hid_backend(const BackendContext& context, int& exit_code) {
  auto backend = std::make_unique<HidBackend>(context);
  if (backend->connect(context)) return backend;
  exit_code = firmware::kExitFailure;  // the link said why
  return nullptr;
}

}  // namespace mien::rig
