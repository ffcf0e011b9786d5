#include "mien/rig/led_output.hpp"

namespace mien::rig {

std::array<std::uint8_t, 8> orient(const std::array<std::uint8_t, 8>& in, LedOrientation o) {
  // pixel(r, c): row r, column c (0 = left), bit 7 - c of rows[r].
  const auto at = [&](unsigned r, unsigned c) { return ((static_cast<unsigned>(in[r]) >> (7u - c)) & 1u) != 0; };
  std::array<std::uint8_t, 8> out{};
  for (unsigned r = 0; r < 8; ++r)
    for (unsigned c = 0; c < 8; ++c) {
      const unsigned cc = o.mirror ? 7u - c : c;  // the flip comes after the turn
      bool lit = false;
      switch (o.rotate_deg) {
        case 90: lit = at(7u - cc, r); break;  // clockwise: the left column becomes the top row
        case 180: lit = at(7u - r, 7u - cc); break;
        case 270: lit = at(cc, 7u - r); break;
        default: lit = at(r, cc); break;
      }
      if (lit) out[r] = static_cast<std::uint8_t>(out[r] | (0x80u >> c));
    }
  return out;
}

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
    if (m < led.orientation.size()) rows[m] = orient(rows[m], led.orientation[m]);
  }
  return rows;
}

std::array<std::string, 3> spi_pin_names(const std::string& spi_device) {
  if (spi_device == "/dev/spidev0.0") return {"GPIO10", "GPIO11", "GPIO8"};
  if (spi_device == "/dev/spidev0.1") return {"GPIO10", "GPIO11", "GPIO7"};
  return {"MOSI", "SCLK", "CS"};
}

LedOutput::LedOutput(const rig::BoardConfig& board, hal::GpioLines& lines)
    : LedOutput(board, lines, {board.led.din, board.led.clk, board.led.load}) {}

LedOutput::LedOutput(const rig::BoardConfig& board, hal::GpioLines& lines, std::array<std::string, 3> names)
    : board_(board),
      lines_(&lines),
      names_(std::move(names)),
      bitbang_(std::make_unique<hal::BitbangSpiBus>(lines)),
      bus_(*bitbang_),
      driver_(bus_, board.led.chain.size()) {}

LedOutput::LedOutput(const rig::BoardConfig& board, hal::SpiBus& spi)
    : board_(board), bus_(spi), driver_(spi, board.led.chain.size()) {}

bool LedOutput::start_lines(std::ostream& err) {
  const char* names[3] = {names_[0].c_str(), names_[1].c_str(), names_[2].c_str()};
  std::size_t failed = 0;
  const hal::GpioError e = lines_->request_outputs(board_.led.chip.c_str(), names, 3, "mien", failed);
  if (e != hal::GpioError::none) {
    static const char* const kRole[3] = {"din", "clk", "load"};
    err << "mien: cannot get GPIO line '" << names[failed] << "' (" << kRole[failed] << " in " << board_.path
        << "): " << hal::gpio_error_name(e);
    if (e == hal::GpioError::permission_denied) err << "; add yourself to the gpio group";
    if (e == hal::GpioError::line_not_found) err << "; `mien devices` lists the named lines";
    err << '\n';
    return false;
  }
  if (bus_.open("", hal::SpiConfig{}) != hal::SpiError::none) {
    err << "mien: GPIO write failed while initialising the MAX7219 chain\n";
    return false;
  }
  return true;
}

bool LedOutput::start_spi(std::ostream& err) {
  hal::SpiConfig config;
  config.speed_hz = board_.led.spi_speed_hz;
  const hal::SpiError e = bus_.open(board_.led.spi_device.c_str(), config);
  if (e == hal::SpiError::none) return true;
  err << "mien: cannot open " << board_.led.spi_device << " (device in " << board_.path
      << "): " << hal::spi_error_name(e);
  if (e == hal::SpiError::absent)
    err << "; enable SPI (dtparam=spi=on in /boot/firmware/config.txt, then reboot), or wire the chain to three GPIO "
           "lines with bus = \"gpio\"";
  if (e == hal::SpiError::permission_denied) err << "; add yourself to the spi group";
  if (e == hal::SpiError::unsupported) err << "; lower speed_hz (the MAX7219 takes up to 10 MHz)";
  err << '\n';
  return false;
}

bool LedOutput::start(std::ostream& err) {
  if (!(lines_ != nullptr ? start_lines(err) : start_spi(err))) return false;
  started_ = driver_.init(board_.led.intensity);
  if (!started_) err << "mien: " << (lines_ != nullptr ? "GPIO" : "SPI") << " write failed while initialising the MAX7219 chain\n";
  return started_;
}

bool LedOutput::write(const Frame& frame) {
  if (!started_) return false;
  return driver_.show(chain_rows(board_.led, draw_face(frame)));
}

void LedOutput::stop() {
  if (started_) driver_.blank();
  started_ = false;
  bus_.close();
  if (lines_ != nullptr) lines_->release();
}

}  // namespace mien::rig
