// A board as data (boards/<name>/board.toml, docs/boards.md): which output it
// drives, its rate, and how each actuator or display maps the 40 parameters.
// Read and validated by read_board (board_toml.cpp); everything here is
// already checked, so the output stages can trust it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mien/engine/fixed.hpp"
#include "mien/diagnostic.hpp"

namespace mien::rig {

// semihosting: a bare-metal board (boards/mps2-an386) that plays a cue from
// its flash; the host cannot stream to it. maestro: a Pololu Maestro's
// command port (serial); pca9685: a PCA9685 PWM board on Linux I²C.
enum class Transport : std::uint8_t { sim, file, hid, led_gpio, semihosting, maestro, pca9685 };
// The transports that drive [[servo]] tables.
constexpr bool drives_servos(Transport t) {
  return t == Transport::hid || t == Transport::maestro || t == Transport::pca9685;
}
const char* transport_name(Transport t);

// What a servo does when the link is lost or the host stops (Pololu Maestro's
// "go to / off / ignore"): keep its pulse, go to its neutral, stop pulsing.
enum class Failsafe : std::uint8_t { hold, neutral, limp };

// The response curve applied to a servo's drive |s| in [0, 1] (sign kept).
enum class Curve : std::uint8_t {
  linear,      // s
  ease_in,     // s^2: gentle start, for heavy parts (neck)
  ease_out,    // 1 - (1 - s)^2: quick start (eyelids)
  smoothstep,  // 3s^2 - 2s^3
};

struct Source {
  std::size_t param = 0;  // index into the 40 parameters (params.hpp)
  q14 weight = kOne;      // Q14, [-4, 4]
};

struct Servo {
  std::string name;
  std::uint8_t channel = 0;
  std::uint16_t pulse_min_us = 1000;
  std::uint16_t pulse_max_us = 2000;
  std::uint16_t pulse_neutral_us = 1500;
  bool invert = false;                     // positive drive moves towards pulse_min_us
  std::uint32_t max_speed_us_per_s = 0;    // > 0
  std::uint32_t max_accel_us_per_s2 = 0;   // > 0
  Failsafe failsafe = Failsafe::neutral;
  Curve curve = Curve::linear;
  std::vector<Source> sources;  // drive s = sum of weight x parameter, clamped to [-1, 1]
};

struct HidConfig {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string serial;  // "" = the first device with the ids
};

// A Pololu Maestro (transport "maestro"): its command port and model.
struct MaestroConfig {
  std::string port = "/dev/ttyACM0";  // the command port (USB Dual Port mode: the first of the two)
  unsigned channels = 12;             // 6 (Micro), 12, 18 or 24 (Mini: Set Multiple Targets)
  std::uint32_t baud = 115200;        // the TTL port's rate; the USB command port ignores it
};

// A PCA9685 board (transport "pca9685") on Linux I²C.
struct Pca9685Config {
  std::string bus = "/dev/i2c-1";
  std::uint8_t address = 0x40;       // 7-bit; A0..A5 jumpers give 0x40..0x7F
  std::uint32_t osc_hz = 25000000;   // this board's oscillator, calibrated (docs/boards.md)
  std::string oe_line;               // GPIO line wired to OE (active low); "" = not wired
  std::string oe_chip;               // "" = search every chip for oe_line
};

// What one MAX7219 module of the chain shows.
enum class LedModule : std::uint8_t { left_eye, right_eye, mouth_0, mouth_1, mouth_2, mouth_3 };

// How a module's picture is turned before it is sent: clockwise by
// rotate_deg (0, 90, 180, 270), then flipped left-right when mirror. FC-16
// modules are wired turned 90° against the generic ones.
struct LedOrientation {
  std::uint16_t rotate_deg = 0;
  bool mirror = false;
};

// How the chain is wired: the SPI controller's pins through spidev (the
// default), or any three GPIO lines bit-banged through libgpiod.
enum class LedBus : std::uint8_t { spi, gpio };

struct LedConfig {
  LedBus bus = LedBus::gpio;  // the board file's default is spi (board_toml.cpp), gpio when din/clk/load are named
  std::string spi_device = "/dev/spidev0.0";  // bus spi
  std::uint32_t spi_speed_hz = 1000000;       // bus spi; the MAX7219 takes up to 10 MHz
  std::string chip;  // bus gpio: "" = search every chip for the line names
  std::string din, clk, load;  // bus gpio: GPIO line names (gpiod_chip_find_line, or their Pi alias)
  std::uint8_t intensity = 4;  // MAX7219 register 0x0A, 0..15
  std::vector<LedModule> chain;  // from the module wired to DIN onwards; exactly the six
  std::vector<LedOrientation> orientation;  // per chain module (missing: upright)
};

struct SimConfig {
  unsigned width = 640, height = 480;  // pixels
  unsigned fps = 0;                    // 0 = the tick rate
};

struct BoardConfig {
  std::string path;  // the file read
  std::string name;
  std::string description;
  Transport transport = Transport::file;
  unsigned tick_hz = 100;
  SimConfig sim;
  HidConfig hid;
  MaestroConfig maestro;
  Pca9685Config pca9685;
  std::vector<Servo> servos;  // transports hid, maestro, pca9685
  LedConfig led;              // transport led_gpio
};

// Reads text (the bytes of path): the board, or every problem found (each
// printed with mien::format_diagnostic as "FILE:LINE:COL: error: message").
Result<BoardConfig, Diagnostics> parse_board(const std::string& path, const std::string& text);
// Reads the file; an unreadable file is one diagnostic at 1:1.
Result<BoardConfig, Diagnostics> read_board(const std::string& path);

}  // namespace mien::rig
