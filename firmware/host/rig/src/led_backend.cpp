// The LED face (transport "led-gpio"): LedOutput on a MAX7219 chain over
// libgpiod lines, or over the GPIO capture.
#include <memory>
#include <string>

#include "mien/hal/capture.hpp"
#include "mien/hal/gpiod_lines.hpp"
#include "mien/rig/led_output.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/rig/rig_backend.hpp"

namespace mien::rig {
namespace {

class LedBackend final : public RigBackend {
 public:
  explicit LedBackend(const BackendContext& c)
      : captured_(c.capture != nullptr ? std::make_unique<hal::GpioCaptureLines>(c.capture) : nullptr),
        gpiod_(captured_ ? nullptr : std::make_unique<hal::GpiodLines>()),
        led_(c.board, captured_ ? static_cast<hal::GpioLines&>(*captured_) : *gpiod_) {}

  bool start(std::ostream& err) {
    if (led_.start(err)) return true;
    if (captured_ == nullptr) {
      std::string seen;
      for (const auto& chip : hal::list_gpio_chips()) seen += (seen.empty() ? "" : ", ") + chip.name + " [" + chip.label + "]";
      err << "mien: GPIO chips seen: " << (seen.empty() ? "none" : seen) << '\n';
    }
    return false;
  }

  hal::FrameSink& sink() override { return led_; }
  bool stop(Tick /*last_tick*/) override {
    writes_ = led_.gpio_writes();  // the stream's writes, before blanking
    led_.stop();  // blank, shut down, release the lines: at the end and on Ctrl-C alike
    return true;
  }
  bool output_ok() const override { return true; }  // a failed GPIO write fails the sink
  const char* write_failure() const override { return "GPIO write failed"; }
  std::string summary(bool stopped, std::uint32_t frames) const override {
    return std::string(stopped ? "stopped" : "streamed") + ": " + std::to_string(frames) + " frames, " +
           std::to_string(writes_) + " GPIO writes; LEDs blanked, lines released";
  }
  bool capture_failed() const override { return captured_ != nullptr && captured_->failed(); }

 private:
  std::unique_ptr<hal::GpioCaptureLines> captured_;  // one of the two
  std::unique_ptr<hal::GpiodLines> gpiod_;
  LedOutput led_;
  std::size_t writes_ = 0;
};

}  // namespace

std::unique_ptr<RigBackend> open_led_backend(const BackendContext& context, int& exit_code) {
  auto backend = std::make_unique<LedBackend>(context);
  if (backend->start(context.err)) return backend;
  exit_code = firmware::kExitFailure;  // start() said why
  return nullptr;
}

}  // namespace mien::rig
