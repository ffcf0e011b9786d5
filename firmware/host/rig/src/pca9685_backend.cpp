// The PCA9685 servo head (transport "pca9685"): LinkServoOutput over a
// Pca9685Link, on Linux i2c-dev (and libgpiod for an OE line) or on the I²C
// capture (one text line per write message, replayable into the model).
#include <memory>
#include <sstream>

#include "mien/firmware/exit_codes.hpp"
#include "mien/hal/capture.hpp"
#include "mien/hal/gpiod_lines.hpp"
#include "mien/hal/i2c_dev_bus.hpp"
#include "mien/rig/pca9685_link.hpp"
#include "mien/rig/rig_backend.hpp"

namespace mien::rig {
namespace {

Pca9685LinkOptions pca_options(const BackendContext& c) {
  Pca9685LinkOptions o;
  o.bus = c.board.pca9685.bus;
  o.address = c.board.pca9685.address;
  o.osc_hz = c.board.pca9685.osc_hz;
  o.rate_hz = c.board.tick_hz;
  o.oe_line = c.board.pca9685.oe_line;
  o.oe_chip = c.board.pca9685.oe_chip;
  o.require_hardware = c.require_hardware;
  o.verify = c.capture == nullptr;  // the capture answers reads with zeros
  return o;
}

class Pca9685Backend final : public RigBackend {
 public:
  explicit Pca9685Backend(const BackendContext& c)
      : log_(c.err),
        captured_(c.capture != nullptr ? std::make_unique<hal::I2cCaptureBus>(c.capture) : nullptr),
        real_(captured_ ? nullptr : std::make_unique<hal::I2cDevBus>()),
        // OE is not captured: the capture holds the I²C writes only.
        oe_(captured_ || c.board.pca9685.oe_line.empty() ? nullptr : std::make_unique<hal::GpiodLines>()),
        link_(captured_ ? static_cast<hal::I2cBus&>(*captured_) : *real_, oe_.get(), c.clock, pca_options(c),
              channel_specs(c.board.servos), log_),
        output_(c.board, link_) {}

  bool connect() { return link_.ensure_connected() || !link_.fatal(); }

  hal::FrameSink& sink() override { return output_; }
  bool stop(Tick /*last_tick*/) override {
    failsafe_sent_ = link_.send_failsafe();
    link_.close();
    return !link_.fatal();
  }
  bool output_ok() const override { return true; }
  const char* write_failure() const override { return "PCA9685 write failed"; }
  std::string summary(bool stopped, std::uint32_t /*frames*/) const override {
    std::ostringstream s;
    s << (stopped ? "stopped" : "streamed") << ": " << link_.frames_sent() << " frames sent to the PCA9685 ("
      << link_.transactions() << " I2C transactions), " << link_.frames_dropped() << " dropped, " << link_.reconnects()
      << " reconnects; failsafe " << (failsafe_sent_ ? "sent" : "not sent (not connected)");
    return s.str();
  }
  bool capture_failed() const override { return captured_ != nullptr && captured_->failed(); }

 private:
  LinkLog log_;
  std::unique_ptr<hal::I2cCaptureBus> captured_;  // one of the two
  std::unique_ptr<hal::I2cDevBus> real_;
  std::unique_ptr<hal::GpiodLines> oe_;
  Pca9685Link link_;
  LinkServoOutput output_;
  bool failsafe_sent_ = false;
};

}  // namespace

std::unique_ptr<RigBackend> open_pca9685_backend(const BackendContext& context, int& exit_code) {
  auto backend = std::make_unique<Pca9685Backend>(context);
  if (backend->connect()) return backend;
  exit_code = firmware::kExitFailure;
  return nullptr;
}

}  // namespace mien::rig
