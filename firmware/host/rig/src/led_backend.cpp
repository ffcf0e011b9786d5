// The LED face (transport "led-gpio"): LedOutput on a MAX7219 chain over
// spidev (bus "spi") or libgpiod lines (bus "gpio"), or over the GPIO
// capture: for an SPI board the pin changes the SPI controller makes, so
// one replay reads both.
#include <memory>
#include <string>

#include "mien/hal/capture.hpp"
#include "mien/hal/gpiod_lines.hpp"
#include "mien/hal/spidev_bus.hpp"
#include "mien/rig/led_output.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/rig/rig_backend.hpp"

namespace mien::rig {
namespace {

std::array<std::string, 3> capture_names(const BoardConfig& b) {
  if (b.led.bus == LedBus::spi) return spi_pin_names(b.led.spi_device);
  return {b.led.din, b.led.clk, b.led.load};
}

std::unique_ptr<LedOutput> make_output(const BackendContext& c, hal::GpioCaptureLines* captured,
                                       std::unique_ptr<hal::GpiodLines>& gpiod, std::unique_ptr<hal::SpidevBus>& spidev) {
  if (captured != nullptr) return std::make_unique<LedOutput>(c.board, *captured, capture_names(c.board));
  if (c.board.led.bus == LedBus::spi) {
    spidev = std::make_unique<hal::SpidevBus>();
    return std::make_unique<LedOutput>(c.board, *spidev);
  }
  gpiod = std::make_unique<hal::GpiodLines>();
  return std::make_unique<LedOutput>(c.board, *gpiod);
}

class LedBackend final : public RigBackend {
 public:
  explicit LedBackend(const BackendContext& c)
      : board_(c.board),
        captured_(c.capture != nullptr ? std::make_unique<hal::GpioCaptureLines>(c.capture) : nullptr),
        led_(make_output(c, captured_.get(), gpiod_, spidev_)) {}

  bool start(std::ostream& err) {
    if (led_->start(err)) return true;
    if (gpiod_ != nullptr) {
      std::string seen;
      for (const auto& chip : hal::list_gpio_chips()) seen += (seen.empty() ? "" : ", ") + chip.name + " [" + chip.label + "]";
      err << "mien: GPIO chips seen: " << (seen.empty() ? "none" : seen) << '\n';
    }
    return false;
  }

  hal::FrameSink& sink() override { return *led_; }
  bool stop(Tick /*last_tick*/) override {
    writes_ = led_->gpio_writes();  // the stream's writes, before blanking
    transfers_ = led_->spi_transfers();
    led_->stop();  // blank, shut down, release the lines: at the end and on Ctrl-C alike
    return true;
  }
  bool output_ok() const override { return true; }  // a failed write fails the sink
  const char* write_failure() const override { return spidev_ != nullptr ? "SPI write failed" : "GPIO write failed"; }
  std::string summary(bool stopped, std::uint32_t frames) const override {
    const std::string done = std::string(stopped ? "stopped" : "streamed") + ": " + std::to_string(frames) + " frames, ";
    if (spidev_ != nullptr)
      return done + std::to_string(transfers_) + " SPI transfers on " + board_.led.spi_device +
             "; LEDs blanked, device closed";
    return done + std::to_string(writes_) + " GPIO writes; LEDs blanked, lines released";
  }
  bool capture_failed() const override { return captured_ != nullptr && captured_->failed(); }

 private:
  const BoardConfig& board_;
  std::unique_ptr<hal::GpioCaptureLines> captured_;  // one of the three
  std::unique_ptr<hal::GpiodLines> gpiod_;
  std::unique_ptr<hal::SpidevBus> spidev_;
  std::unique_ptr<LedOutput> led_;
  std::size_t writes_ = 0;
  std::size_t transfers_ = 0;
};

}  // namespace

std::unique_ptr<RigBackend> open_led_backend(const BackendContext& context, int& exit_code) {
  auto backend = std::make_unique<LedBackend>(context);
  if (backend->start(context.err)) return backend;
  exit_code = firmware::kExitFailure;  // start() said why
  return nullptr;
}

}  // namespace mien::rig
