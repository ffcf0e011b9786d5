// Board files: the shipped boards validate, and every kind of mistake is
// reported at its line and column with a message naming what to change.
#include <gtest/gtest.h>

#include <string>

#include "mien/rig/board.hpp"
#include "mien/engine/params.hpp"

namespace mien::rig {

using rig::BoardConfig;
using rig::parse_board;
using rig::read_board;
namespace {

// Build targets sit in boards/, attached rigs in boards/rigs/.
std::string shipped(const std::string& name) {
  const bool rig = name == "hid-servo-head" || name == "rpi-led-face";
  return std::string(MIEN_BOARDS_DIR) + (rig ? "/rigs/" : "/") + name + "/board.toml";
}

using BoardResult = Result<BoardConfig, Diagnostics>;

// The problems a read found (none when it succeeded).
Diagnostics errors_of(const BoardResult& r) { return r.ok() ? Diagnostics{} : r.error(); }

// The board a read must have produced; every problem is a test failure.
BoardConfig valid(const std::string& path, const BoardResult& r) {
  for (const Diagnostic& e : errors_of(r)) ADD_FAILURE() << format_diagnostic(path, e);
  return r.ok() ? *r : BoardConfig{};
}

TEST(BoardFile, ShippedBoardsValidate) {
  for (const char* name : {"sim", "hid-servo-head", "rpi-led-face", "rpi-arm64"}) {
    const BoardConfig b = valid(shipped(name), read_board(shipped(name)));
    EXPECT_EQ(b.name, name);
  }
}

TEST(BoardFile, ServoHeadHasTheSixteenServos) {
  const BoardResult r = read_board(shipped("hid-servo-head"));
  ASSERT_TRUE(r.ok());
  const BoardConfig& b = *r;
  EXPECT_EQ(b.transport, Transport::hid);
  ASSERT_EQ(b.servos.size(), 16u);
  const char* names[] = {"jaw", "upper_lip", "lower_lip", "lip_corner_left", "lip_corner_right", "pucker", "brow_left",
                         "brow_right", "eyelid_left", "eyelid_right", "eye_yaw_left", "eye_yaw_right", "eyes_pitch",
                         "neck_pan", "neck_tilt", "neck_roll"};
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(b.servos[i].name, names[i]);
    EXPECT_EQ(b.servos[i].channel, i);
    EXPECT_LT(b.servos[i].pulse_min_us, b.servos[i].pulse_max_us);
    EXPECT_FALSE(b.servos[i].sources.empty());
  }
  EXPECT_EQ(b.servos[0].sources[0].param, index(Param::masseter));
  EXPECT_EQ(b.servos[13].failsafe, Failsafe::hold);
  EXPECT_TRUE(b.servos[3].invert);
  EXPECT_EQ(b.servos[4].sources[3].weight, -kOne);
}

TEST(BoardFile, LedFaceHasSixModulesOnSpidev) {
  const BoardResult r = read_board(shipped("rpi-led-face"));
  ASSERT_TRUE(r.ok());
  const BoardConfig& b = *r;
  EXPECT_EQ(b.transport, Transport::led_gpio);
  EXPECT_EQ(b.led.chain.size(), 6u);
  EXPECT_EQ(b.led.bus, rig::LedBus::spi);
  EXPECT_EQ(b.led.spi_device, "/dev/spidev0.0");
  EXPECT_EQ(b.led.spi_speed_hz, 1000000u);
  EXPECT_TRUE(b.led.din.empty());
  ASSERT_EQ(b.led.orientation.size(), 6u);
  EXPECT_EQ(b.led.orientation[0].rotate_deg, 0);
}

const char* kServoHead = R"(name = "t"
transport = "hid"
tick_hz = 50
[hid]
vendor_id = 0x1209
product_id = 0x0001
[[servo]]
name = "jaw"
channel = 0
pulse_min_us = 1300
pulse_max_us = 1700
pulse_neutral_us = 1300
max_speed_us_per_s = 2000
max_accel_us_per_s2 = 20000
failsafe = "neutral"
sources = [ { param = "masseter", weight = 1.0 } ]
)";

// One error expected: at line:col, its message containing what.
void expect_one(const std::string& text, int line, int column, const std::string& what) {
  const Diagnostics errors = errors_of(parse_board("b.toml", text));
  ASSERT_EQ(errors.size(), 1u) << [&] {
    std::string s;
    for (const auto& e : errors) s += format_diagnostic("b.toml", e) + "\n";
    return s;
  }();
  EXPECT_EQ(errors[0].at.line, line) << errors[0].message;
  EXPECT_EQ(errors[0].at.column, column) << errors[0].message;
  EXPECT_NE(errors[0].message.find(what), std::string::npos) << errors[0].message;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(BoardFile, TheBaseTextIsValid) {
  const BoardConfig b = valid("b.toml", parse_board("b.toml", kServoHead));
  EXPECT_EQ(b.servos.size(), 1u);
}

TEST(BoardFile, UnknownKeyWithDidYouMean) {
  expect_one(replace(kServoHead, "pulse_max_us = 1700", "pulse_maxi_us = 1700\npulse_max_us = 1700"), 11, 1,
             "unknown key 'pulse_maxi_us' in [[servo]] (did you mean 'pulse_max_us'?)");
  expect_one(replace(kServoHead, "tick_hz = 50", "tick_hz = 50\ntickhz = 50"), 4, 1, "(did you mean 'tick_hz'?)");
}

TEST(BoardFile, WrongType) {
  expect_one(replace(kServoHead, "channel = 0", "channel = \"zero\""), 9, 11, "channel must be an integer, not a string");
  expect_one(replace(kServoHead, "tick_hz = 50", "tick_hz = 50.5"), 3, 11, "tick_hz must be an integer, not a number");
}

TEST(BoardFile, SourceNamingAnUnknownParameter) {
  expect_one(replace(kServoHead, "param = \"masseter\"", "param = \"maseter\""), 16, 23,
             "unknown parameter 'maseter' (did you mean 'masseter'?)");
}

TEST(BoardFile, ChannelUsedTwice) {
  std::string two = kServoHead;
  two += "[[servo]]\nname = \"lip\"\nchannel = 0\npulse_min_us = 1300\npulse_max_us = 1700\npulse_neutral_us = 1500\n"
         "max_speed_us_per_s = 2000\nmax_accel_us_per_s2 = 20000\nfailsafe = \"hold\"\n"
         "sources = [ { param = \"mentalis_l\" } ]\n";
  expect_one(two, 19, 11, "channel 0 is used twice: servo 'jaw' at line 9 has it already");
}

TEST(BoardFile, PulseLimitsOutOfOrder) {
  expect_one(replace(kServoHead, "pulse_max_us = 1700", "pulse_max_us = 1200"), 11, 16,
             "pulse limits out of order: pulse_max_us (1200) must be greater than pulse_min_us (1300)");
  expect_one(replace(kServoHead, "pulse_neutral_us = 1300", "pulse_neutral_us = 1800"), 12, 20,
             "pulse_neutral_us (1800) must lie within [pulse_min_us, pulse_max_us] = [1300, 1700]");
  expect_one(replace(kServoHead, "pulse_min_us = 1300", "pulse_min_us = 300"), 10, 16, "out of range [500, 2500]");
}

const char* kLed = R"(name = "face"
transport = "led-gpio"
tick_hz = 50
[led]
din = "GPIO10"
clk = "GPIO11"
load = "GPIO8"
chain = ["left_eye", "right_eye", "mouth_0", "mouth_1", "mouth_2", "mouth_3"]
)";

TEST(BoardFile, LineNameMissing) {
  EXPECT_TRUE(errors_of(parse_board("b.toml", kLed)).empty());
  expect_one(replace(kLed, "load = \"GPIO8\"\n", ""), 4, 1, "[led] needs load = ...");
  expect_one(replace(kLed, "load = \"GPIO8\"", "load = \"\""), 7, 8, "load is empty: name the GPIO line");
  expect_one(replace(kLed, "load = \"GPIO8\"", "load = \"GPIO10\""), 7, 8, "GPIO line 'GPIO10' is used twice (also at line 5)");
}

TEST(BoardFile, ChainProblems) {
  expect_one(replace(kLed, "\"mouth_3\"", "\"mouth_4\""), 8, 68, "is not one of");
  expect_one(replace(kLed, ", \"mouth_3\"", ""), 8, 9, "chain must list all six modules");
  expect_one(replace(kLed, "\"mouth_3\"", "\"mouth_2\""), 8, 68, "module 'mouth_2' appears twice");
}

TEST(BoardFile, LedBusSpiByDefaultGpioWhenLinesAreNamed) {
  const BoardConfig gpio = valid("b.toml", parse_board("b.toml", kLed));
  EXPECT_EQ(gpio.led.bus, rig::LedBus::gpio);
  const std::string spi = replace(kLed, "din = \"GPIO10\"\nclk = \"GPIO11\"\nload = \"GPIO8\"\n", "");
  const BoardConfig b = valid("b.toml", parse_board("b.toml", spi));
  EXPECT_EQ(b.led.bus, rig::LedBus::spi);
  EXPECT_EQ(b.led.spi_device, "/dev/spidev0.0");
  const BoardConfig b1 =
      valid("b.toml", parse_board("b.toml", replace(spi, "[led]\n", "[led]\ndevice = \"/dev/spidev0.1\"\nspeed_hz = 5000000\n")));
  EXPECT_EQ(b1.led.spi_device, "/dev/spidev0.1");
  EXPECT_EQ(b1.led.spi_speed_hz, 5000000u);
  expect_one(replace(kLed, "[led]\n", "[led]\nbus = \"spi\"\n"), 7, 7, "GPIO lines belong to bus = \"gpio\"");  // clk: keys in order
  expect_one(replace(kLed, "[led]\n", "[led]\ndevice = \"/dev/spidev0.0\"\n"), 5, 10, "device and speed_hz belong to bus = \"spi\"");
  EXPECT_EQ(errors_of(parse_board("b.toml", replace(spi, "[led]\n", "[led]\nbus = \"gpio\"\n"))).size(), 3u);  // din, clk, load
  expect_one(replace(spi, "[led]\n", "[led]\nbus = \"i2c\"\n"), 5, 7, "bus = \"i2c\" is not one of spi|gpio");
  expect_one(replace(spi, "[led]\n", "[led]\nspeed_hz = 20000000\n"), 5, 12, "is out of range [10000, 10000000]");
}

TEST(BoardFile, LedOrientationPerModuleAndForAll) {
  const std::string all = replace(kLed, "[led]\n", "[led]\norientation = 90\nmirror = true\n");
  const BoardConfig b = valid("b.toml", parse_board("b.toml", all));
  ASSERT_EQ(b.led.orientation.size(), 6u);
  for (const auto& o : b.led.orientation) {
    EXPECT_EQ(o.rotate_deg, 90);
    EXPECT_TRUE(o.mirror);
  }
  const std::string one = replace(kLed, "\"mouth_0\"", "{ module = \"mouth_0\", orientation = 270 }");
  const BoardConfig b2 = valid("b.toml", parse_board("b.toml", one));
  EXPECT_EQ(b2.led.chain[2], rig::LedModule::mouth_0);
  EXPECT_EQ(b2.led.orientation[2].rotate_deg, 270);
  EXPECT_FALSE(b2.led.orientation[2].mirror);
  EXPECT_EQ(b2.led.orientation[3].rotate_deg, 0);
  expect_one(replace(kLed, "[led]\n", "[led]\norientation = 45\n"), 5, 15, "orientation = 45 is not one of 0|90|180|270");
  expect_one(replace(kLed, "[led]\n", "[led]\norientation = \"90\"\n"), 5, 15, "orientation = a string is not one of");
  expect_one(replace(kLed, "\"mouth_0\"", "{ module = \"mouth_0\", orientation = -90 }"), 8, 71, "is not one of 0|90|180|270");
  expect_one(replace(kLed, "\"mouth_0\"", "{ module = \"mouth_0\", turn = 90 }"), 8, 57, "unknown key 'turn' in a chain module");
  expect_one(replace(kLed, "\"mouth_0\"", "{ orientation = 90 }"), 8, 35, "a chain module needs module = ...");
}

TEST(BoardFile, SectionsMustMatchTheTransport) {
  {
    const Diagnostics errors = errors_of(parse_board("b.toml", replace(kLed, "transport = \"led-gpio\"", "transport = \"hid\"")));
    ASSERT_EQ(errors.size(), 3u);
    EXPECT_EQ(format_diagnostic("b.toml", errors[0]), "b.toml:2:13: error: transport = \"hid\" needs [hid]");
    EXPECT_EQ(format_diagnostic("b.toml", errors[1]), "b.toml:2:13: error: transport = \"hid\" needs [[servo]]");
    EXPECT_EQ(format_diagnostic("b.toml", errors[2]),
              "b.toml:4:1: error: [led] belongs to transport = \"led-gpio\", but this board has transport = \"hid\"");
  }
  expect_one(std::string("name = \"s\"\ntransport = \"sim\"\ntick_hz = 100\n[hid]\nvendor_id = 1\nproduct_id = 2\n"), 4, 1,
             "[hid] belongs to transport = \"hid\"");
  expect_one(replace(kServoHead, "transport = \"hid\"", "transport = \"usb\""), 2, 13,
             "transport = \"usb\" is not one of sim|file|hid|led-gpio");
}

TEST(BoardFile, TomlSyntaxErrorHasItsPosition) {
  const Diagnostics errors = errors_of(parse_board("b.toml", "name = \"x\"\ntick_hz = = 3\n"));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].at.line, 2);
  EXPECT_EQ(format_diagnostic("b.toml", errors[0]).rfind("b.toml:2:", 0), 0u);
}

TEST(BoardFile, EveryProblemReportedNotJustTheFirst) {
  std::string text = replace(kServoHead, "channel = 0", "channel = -1");
  text = replace(text, "failsafe = \"neutral\"", "failsafe = \"drop\"");
  text = replace(text, "tick_hz = 50", "tick_hz = 0");
  EXPECT_EQ(errors_of(parse_board("b.toml", text)).size(), 3u);
}

TEST(BoardFile, UnreadableFile) {
  const Diagnostics errors = errors_of(read_board("/nonexistent/board.toml"));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].at.line, 1);
  EXPECT_EQ(errors[0].at.column, 1);
}

}  // namespace
}  // namespace mien::rig
