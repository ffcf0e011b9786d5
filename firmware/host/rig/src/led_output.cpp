#include "mien/rig/led_output.hpp"

namespace mien::rig {

std::vector<std::array<std::uint8_t, 8>> chain_rows(const rig::LedConfig& led, const FaceBitmaps& face) {
  std::vector<std::array<std::uint8_t, 8>> rows(led.chain.size());
  for (std::size_t m = 0; m < led.chain.size(); ++m) {
    const rig::LedModule which = led.chain[m];
    if (which == rig::LedModule::left_eye) rows[m] = face.left_eye;
    else if (which == rig::LedModule::right_eye) rows[m] = face.right_eye;
    else {
      const unsigned k = static_cast<unsigned>(which) - static_cast<unsigned>(rig::LedModule::mouth_0);
      for (std::size_t r = 0; r < 8; ++r) rows[m][r] = static_cast<std::uint8_t>((face.mouth[r] >> (24 - 8 * k)) & 0xFFu);
    }
  }
  return rows;
}

bool LedOutput::start(std::ostream& err) {
  const char* names[3] = {board_.led.din.c_str(), board_.led.clk.c_str(), board_.led.load.c_str()};
  std::size_t failed = 0;
  const hal::GpioError e = lines_.request_outputs(board_.led.chip.c_str(), names, 3, "mien", failed);
  if (e != hal::GpioError::none) {
    static const char* const kRole[3] = {"din", "clk", "load"};
    err << "mien: cannot get GPIO line '" << names[failed] << "' (" << kRole[failed] << " in " << board_.path
        << "): " << hal::gpio_error_name(e);
    if (e == hal::GpioError::permission_denied) err << "; add yourself to the gpio group";
    if (e == hal::GpioError::line_not_found) err << "; `mien devices` lists the named lines";
    err << '\n';
    return false;
  }
  started_ = driver_.init(board_.led.intensity);
  if (!started_) err << "mien: GPIO write failed while initialising the MAX7219 chain\n";
  return started_;
}

bool LedOutput::write(const Frame& frame) {
  if (!started_) return false;
  return driver_.show(chain_rows(board_.led, draw_face(frame)));
}

void LedOutput::stop() {
  if (started_) driver_.blank();
  started_ = false;
  lines_.release();
}

}  // namespace mien::rig
