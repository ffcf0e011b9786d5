// The PCA9685 servo head (transport "pca9685"): LinkServoOutput over a
// Pca9685Link, on Linux i2c-dev (and libgpiod for an OE line) or on the I²C
// capture (one text line per write message, replayable into the model).
#include "mien/hal/capture.hpp"
#include "mien/hal/gpiod_lines.hpp"
#include "mien/hal/i2c_dev_bus.hpp"
#include "mien/rig/pca9685_link.hpp"
#include "servo_link_backend.hpp"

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

class Pca9685Backend final : public ServoLinkBackend {
 public:
  explicit Pca9685Backend(const BackendContext& c)
      : ServoLinkBackend(c, "PCA9685"),
        bus_(c.capture),
        // OE is not captured: the capture holds the I²C writes only.
        oe_(bus_.captured() || c.board.pca9685.oe_line.empty() ? nullptr : std::make_unique<hal::GpiodLines>()),
        link_(bus_.device(), oe_.get(), c.clock, pca_options(c), channel_specs(c.board.servos), log_) {
    attach(c.board, link_);
  }
  bool capture_failed() const override { return bus_.capture_failed(); }

 private:
  void sent_detail(std::ostream& s) const override { s << " (" << link_.transactions() << " I2C transactions)"; }

  CaptureOrReal<hal::I2cBus, hal::I2cCaptureBus, hal::I2cDevBus> bus_;
  std::unique_ptr<hal::GpiodLines> oe_;
  Pca9685Link link_;
};

}  // namespace

std::unique_ptr<RigBackend> open_pca9685_backend(const BackendContext& context, int& exit_code) {
  return open_servo_link_backend<Pca9685Backend>(context, exit_code);
}

}  // namespace mien::rig
