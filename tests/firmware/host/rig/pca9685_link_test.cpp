// The PCA9685 backend against the register-level model (written from NXP's
// datasheet) behind the fake I²C bus: PRE_SCALE 0x79 at 25 MHz and 50 Hz,
// written only while asleep; 1500 µs is OFF count 307; only changed
// channels, in one transaction; limp is full off (and OE high when wired);
// the capture's text lines replayed into the model; a board that stops
// acknowledging, comes back power-cycled, or answers garbage.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "fake_clock.hpp"
#include "memory_file.hpp"
#include "mien/hal/capture.hpp"
#include "mien/hal/fake_gpio_lines.hpp"
#include "mien/hal/fake_i2c_bus.hpp"
#include "mien/hal/pca9685_model.hpp"
#include "mien/rig/pca9685_link.hpp"
#include "servo_board.hpp"

namespace mien::test {
namespace {

using rig::Failsafe;

// The PCA9685 boards: 1000..2000 µs.
rig::Servo servo(const char* name, std::uint8_t channel, Failsafe failsafe, std::size_t param) {
  return link_test_servo(name, channel, failsafe, param, 1000, 2000);
}

rig::BoardConfig board(Failsafe second = Failsafe::limp, Failsafe first = Failsafe::neutral) {
  return link_test_board(rig::Transport::pca9685,
                         {servo("jaw", 0, first, 34), servo("lid", 1, second, 30), servo("eye", 5, Failsafe::neutral, 35)});
}

struct Rig {
  Rig(hal::I2cBus& bus, hal::GpioLines* oe, rig::BoardConfig board, bool verify = true)
      : log(text), b(std::move(board)), link(bus, oe, clock, options(oe, verify), rig::channel_specs(b.servos), log),
        output(b, link) {}
  static rig::Pca9685LinkOptions options(hal::GpioLines* oe, bool verify) {
    rig::Pca9685LinkOptions o;
    o.oe_line = oe != nullptr ? "GPIO17" : "";
    o.verify = verify;
    return o;
  }
  bool tick(q14 jaw = 0, q14 eye = 0) {
    Frame f;
    f.tick = k++;
    f.value[34] = static_cast<q14_storage>(jaw);
    f.value[35] = static_cast<q14_storage>(eye);
    const bool ok = output.write(f);
    clock.advance_us(20000);
    return ok;
  }
  std::ostringstream text;
  FakeClock clock{1};
  rig::LinkLog log;
  rig::BoardConfig b;
  rig::Pca9685Link link;
  rig::LinkServoOutput output;
  Tick k = 0;
};

TEST(Pca9685Link, StartsAsleepPrescale0x79TotemPoleAndNeutralIs307) {
  hal::FakeI2cBus bus;
  hal::Pca9685Model chip;
  bus.attach(0x40, chip);
  Rig r(bus, nullptr, board());
  ASSERT_TRUE(r.tick()) << r.text.str();
  EXPECT_EQ(chip.prescale(), 0x79);
  EXPECT_EQ(chip.ignored_prescale_writes(), 0u);  // PRE_SCALE only ever written while asleep
  EXPECT_FALSE(chip.sleeping());
  EXPECT_EQ(chip.reg(0x00) & 0x20, 0x20);  // auto-increment
  EXPECT_EQ(chip.reg(0x01), 0x04);         // totem-pole
  EXPECT_EQ(chip.off_count(0), 307);       // 1500 µs
  EXPECT_EQ(chip.off_count(5), 307);
  EXPECT_FALSE(chip.full_off(0));
  EXPECT_FALSE(chip.full_off(1));  // full off (limp) at connect, then the map's neutral
  EXPECT_EQ(chip.off_count(1), 307);
  // The first write of MODE1 set SLEEP, before PRE_SCALE.
  const auto& log = bus.log();
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[0].bytes, (std::vector<std::uint8_t>{0x00, 0x31}));
  EXPECT_EQ(log[1].bytes, (std::vector<std::uint8_t>{0xFE, 0x79}));
  EXPECT_EQ(chip.high_ns(0) / 1000, 1498u);  // 307 counts of 4.88 µs: the nearest count to 1500 µs
}

TEST(Pca9685Link, OnlyChangedChannelsInOneTransaction) {
  hal::FakeI2cBus bus;
  hal::Pca9685Model chip;
  bus.attach(0x40, chip);
  Rig r(bus, nullptr, board());
  r.tick();
  r.tick();
  const auto transactions = r.link.transactions();
  const auto messages = bus.log().size();
  r.tick();  // nothing changed: nothing sent
  EXPECT_EQ(r.link.transactions(), transactions);
  EXPECT_EQ(bus.log().size(), messages);
  for (int i = 0; i < 50; ++i) r.tick(kOne, -kOne);  // channels 0 and 5 move, 1 does not
  EXPECT_EQ(chip.off_count(0), 410);                // 2000 µs
  EXPECT_EQ(chip.off_count(5), 205);                // 1000 µs
  EXPECT_GT(r.link.transactions(), transactions);
  for (std::size_t i = messages; i < bus.log().size(); ++i) {
    const auto& m = bus.log()[i];
    ASSERT_FALSE(m.read);
    EXPECT_TRUE(m.bytes[0] == 0x06 || m.bytes[0] == 0x1A) << int{m.bytes[0]};  // channel 0 or 5, never 1
    EXPECT_EQ(m.bytes.size(), 5u);
  }
  EXPECT_EQ(chip.ignored_prescale_writes(), 0u);
}

TEST(Pca9685Link, LimpIsFullOffAndOeHighWhenEveryChannelIsLimp) {
  hal::FakeI2cBus bus;
  hal::Pca9685Model chip;
  bus.attach(0x40, chip);
  hal::FakeGpioLines oe({"GPIO17"});
  Rig r(bus, &oe, board(Failsafe::limp, Failsafe::limp));
  for (int i = 0; i < 10; ++i) r.tick(kOne);
  EXPECT_FALSE(oe.level(0));  // OE low: outputs on
  EXPECT_FALSE(chip.full_off(1));
  ASSERT_TRUE(r.link.send_failsafe());
  EXPECT_TRUE(chip.full_off(0));
  EXPECT_TRUE(chip.full_off(1));
  EXPECT_EQ(chip.off_count(5), 307);  // the eye's failsafe is neutral
  EXPECT_FALSE(oe.level(0));          // so OE stays low
  hal::FakeI2cBus bus2;
  hal::Pca9685Model chip2;
  bus2.attach(0x40, chip2);
  rig::BoardConfig all_limp = board(Failsafe::limp, Failsafe::limp);
  all_limp.servos[2].failsafe = Failsafe::limp;
  hal::FakeGpioLines oe2({"GPIO17"});
  Rig r2(bus2, &oe2, all_limp);
  r2.tick(kOne);
  ASSERT_TRUE(r2.link.send_failsafe());
  EXPECT_TRUE(chip2.full_off(0) && chip2.full_off(1) && chip2.full_off(5));
  EXPECT_TRUE(oe2.level(0));  // every output off at the pin too
}

// The capture's lines, parsed here, replayed into a fresh model.
TEST(Pca9685Capture, TextLinesReplayIntoTheModel) {
  MemoryFile out;
  ASSERT_NE(out.get(), nullptr);
  {
    hal::I2cCaptureBus bus(out.get());
    Rig r(bus, nullptr, board(), false);
    for (int i = 0; i < 60; ++i) r.tick(kOne);
    ASSERT_TRUE(r.link.send_failsafe());
  }
  const std::string text = out.text();
  EXPECT_EQ(text.substr(0, 18), "40 00 31\n40 fe 79\n");
  hal::Pca9685Model chip;
  std::istringstream lines(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::vector<std::uint8_t> bytes;
    unsigned v = 0;
    words >> std::hex >> v;
    ASSERT_EQ(v, 0x40u) << line;
    while (words >> std::hex >> v) bytes.push_back(static_cast<std::uint8_t>(v));
    ASSERT_FALSE(bytes.empty()) << line;
    chip.on_write(bytes.data(), bytes.size());
    ++n;
  }
  EXPECT_GT(n, 10u);
  EXPECT_EQ(chip.prescale(), 0x79);
  EXPECT_EQ(chip.ignored_prescale_writes(), 0u);
  EXPECT_EQ(chip.off_count(0), 307);  // the failsafe: neutral
  EXPECT_TRUE(chip.full_off(1));      // limp
  EXPECT_FALSE(chip.sleeping());
}

TEST(Pca9685Link, NoAcknowledgeDropsFramesThenAPowerCycledChipIsReinitialised) {
  hal::FakeI2cBus bus;
  hal::Pca9685Model chip;
  bus.attach(0x40, chip);
  Rig r(bus, nullptr, board());
  for (int i = 0; i < 5; ++i) r.tick();
  bus.detach(0x40);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(r.tick(i % 2 ? kOne : -kOne));
  EXPECT_NE(r.text.str().find("lost (no acknowledge)"), std::string::npos) << r.text.str();
  EXPECT_GT(r.link.frames_dropped(), 10u);
  hal::Pca9685Model fresh;  // power-cycled: asleep at 200 Hz
  bus.attach(0x40, fresh);
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(r.tick());
  EXPECT_EQ(r.link.reconnects(), 1u);
  EXPECT_EQ(fresh.prescale(), 0x79);
  EXPECT_FALSE(fresh.sleeping());
  EXPECT_EQ(fresh.off_count(0), 307);
}

// A device that acknowledges but does not read back what was written.
class Liar final : public hal::I2cTargetModel {
 public:
  bool on_write(const std::uint8_t*, std::size_t) override { return true; }
  bool on_read(std::uint8_t* data, std::size_t size) override {
    for (std::size_t i = 0; i < size; ++i) data[i] = 0x5A;
    return true;
  }
};

TEST(Pca9685Link, GarbageAnswersAreRefusedWithOneLineAndRetried) {
  hal::FakeI2cBus bus;
  Liar liar;
  bus.attach(0x40, liar);
  Rig r(bus, nullptr, board());
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(r.tick());
  EXPECT_FALSE(r.link.connected());
  const std::string t = r.text.str();
  EXPECT_NE(t.find("answers PRE_SCALE 0x5a, not 0x79"), std::string::npos) << t;
  EXPECT_EQ(t.find("answers PRE_SCALE"), t.rfind("answers PRE_SCALE"));  // said once while it persists
  EXPECT_EQ(r.link.frames_dropped(), 100u);
}

TEST(Pca9685Link, AbsentBusWaitsOrIsFatalWithRequireHardware) {
  hal::FakeI2cBus bus;
  bus.set_faults({true, false, 0});
  Rig r(bus, nullptr, board());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(r.tick());
  EXPECT_NE(r.text.str().find("waiting for the PCA9685 at /dev/i2c-1 address 0x40"), std::string::npos);
}

}  // namespace
}  // namespace mien::test
