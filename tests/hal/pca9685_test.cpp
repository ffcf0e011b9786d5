// The PCA9685: the host's register arithmetic (pca9685_protocol.hpp)
// against the datasheet's figures, and the register-level model (written
// from the datasheet) driven through the fake I²C bus.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mien/hal/capture.hpp"
#include "mien/hal/fake_i2c_bus.hpp"
#include "mien/hal/i2c_dev_bus.hpp"
#include "mien/hal/pca9685_model.hpp"
#include "mien/hal/pca9685_protocol.hpp"
#include "memory_file.hpp"

namespace mien::test {
namespace {

namespace pp = hal::pca9685;

template <std::size_t N>
hal::I2cError write(hal::I2cBus& bus, const std::array<std::uint8_t, N>& bytes) {
  return bus.write(pp::kDefaultAddress, bytes.data(), static_cast<std::uint16_t>(N));
}

struct Board {
  Board() {
    bus.attach(pp::kDefaultAddress, chip);
    EXPECT_EQ(bus.open("/dev/i2c-1"), hal::I2cError::none);
  }
  hal::FakeI2cBus bus;
  hal::Pca9685Model chip;
};

TEST(Pca9685, PrescaleIs0x79At25MHzAnd50Hz) {
  EXPECT_EQ(pp::prescale_for(25000000, 50), 0x79);
  EXPECT_EQ(pp::prescale_for(25000000, 200), 0x1E);  // the power-up value is 200 Hz
  EXPECT_EQ(pp::prescale_for(27000000, 50), 131);    // a fast clone's oscillator, calibrated
  EXPECT_EQ(pp::prescale_for(25000000, 2000), 3);    // the chip's minimum
}

TEST(Pca9685, Pulse1500usIsOffCount307) {
  EXPECT_EQ(pp::off_count_for(1500 * 4, 25000000, 0x79), 307);
  EXPECT_EQ(pp::off_count_for(1000 * 4, 25000000, 0x79), 205);
  EXPECT_EQ(pp::channel_write(3, 307), (pp::ChannelWrite{0x12, 0x00, 0x00, 0x33, 0x01}));
}

TEST(Pca9685, PrescaleTakesAWriteOnlyInSleep) {
  Board b;
  EXPECT_TRUE(b.chip.sleeping());  // power-up
  EXPECT_EQ(write(b.bus, std::array<std::uint8_t, 2>{pp::kMode1, pp::kMode1AllCall}), hal::I2cError::none);  // wake
  EXPECT_EQ(write(b.bus, std::array<std::uint8_t, 2>{pp::kPreScale, 0x79}), hal::I2cError::none);
  EXPECT_EQ(b.chip.prescale(), 0x1E);  // ignored while running
  EXPECT_EQ(b.chip.ignored_prescale_writes(), 1u);
  write(b.bus, std::array<std::uint8_t, 2>{pp::kMode1, pp::kMode1Sleep | pp::kMode1AllCall});
  write(b.bus, std::array<std::uint8_t, 2>{pp::kPreScale, 0x79});
  EXPECT_EQ(b.chip.prescale(), 0x79);
  EXPECT_EQ(b.chip.period_ns(), 19988480u);  // 4096 × 122 / 25 MHz ≈ 20 ms
}

TEST(Pca9685, AutoIncrementWritesAChannelsFourRegistersAndTheModelShowsThePulse) {
  Board b;
  write(b.bus, std::array<std::uint8_t, 2>{pp::kMode1, pp::kMode1Sleep | pp::kMode1AutoIncrement});
  write(b.bus, std::array<std::uint8_t, 2>{pp::kPreScale, pp::prescale_for(25000000, 50)});
  write(b.bus, std::array<std::uint8_t, 2>{pp::kMode1, pp::kMode1AutoIncrement});
  write(b.bus, pp::channel_write(5, pp::off_count_for(6000, 25000000, 0x79)));
  EXPECT_EQ(b.chip.off_count(5), 307);
  EXPECT_FALSE(b.chip.full_off(5));
  EXPECT_EQ(b.chip.high_ns(5), 1498160u);  // 307 counts of 4.88 µs: within one count of 1500 µs
  EXPECT_EQ(b.chip.high_counts(4), 0u);    // untouched: still full off from power-up
  b.chip.set_output_enable(false);         // OE pulled high
  EXPECT_EQ(b.chip.high_counts(5), 0u);
}

TEST(Pca9685, WithoutAutoIncrementEveryByteLandsOnOneRegister) {
  Board b;
  write(b.bus, std::array<std::uint8_t, 4>{pp::led_register(0), 0x11, 0x22, 0x33});
  EXPECT_EQ(b.chip.reg(pp::led_register(0)), 0x33);
  EXPECT_EQ(b.chip.reg(pp::led_register(0) + 1), 0x00);
}

TEST(Pca9685, LimpSetsFullOffAndAllLedReachesEveryChannel) {
  Board b;
  write(b.bus, std::array<std::uint8_t, 2>{pp::kMode1, pp::kMode1AutoIncrement});
  for (std::size_t ch = 0; ch < 16; ++ch) write(b.bus, pp::channel_write(ch, 307));
  write(b.bus, pp::channel_write(7, 307, true));
  EXPECT_TRUE(b.chip.full_off(7));
  EXPECT_EQ(b.chip.high_counts(7), 0u);
  EXPECT_EQ(b.chip.high_counts(8), 307u);
  write(b.bus, pp::all_off_write());
  for (std::size_t ch = 0; ch < 16; ++ch) EXPECT_TRUE(b.chip.full_off(ch)) << ch;
  std::uint8_t pointer = pp::kAllLedOnL + 3;
  std::uint8_t back = 0xAA;
  hal::I2cMessage m[2];
  m[0].address = pp::kDefaultAddress;
  m[0].data = &pointer;
  m[0].size = 1;
  m[1].address = pp::kDefaultAddress;
  m[1].read = true;
  m[1].data = &back;
  m[1].size = 1;
  EXPECT_EQ(b.bus.transfer(m, 2), hal::I2cError::none);
  EXPECT_EQ(back, 0);  // ALL_LED registers read as zero
}

TEST(Pca9685, FullOnAndTheModeRegisters) {
  Board b;
  EXPECT_EQ(b.chip.reg(pp::kMode1), 0x11);
  EXPECT_EQ(b.chip.reg(pp::kMode2), pp::kMode2OutDrv);
  write(b.bus, std::array<std::uint8_t, 2>{pp::kMode1, pp::kMode1AutoIncrement});
  write(b.bus, std::array<std::uint8_t, 5>{pp::led_register(2), 0x00, pp::kFullBit, 0x00, 0x00});
  EXPECT_EQ(b.chip.high_counts(2), 4096u);
  write(b.bus, std::array<std::uint8_t, 2>{pp::kMode1, pp::kMode1AutoIncrement | pp::kMode1Sleep});
  EXPECT_NE(b.chip.reg(pp::kMode1) & pp::kMode1Restart, 0);  // PWM was running: a restart is pending
  EXPECT_EQ(b.chip.high_counts(2), 0u);                       // oscillator off
}

TEST(FakeI2cBus, NobodyAtAnAddressIsNoAcknowledge) {
  Board b;
  const std::uint8_t byte = 0;
  EXPECT_EQ(b.bus.write(0x41, &byte, 1), hal::I2cError::no_ack);
  b.bus.detach(pp::kDefaultAddress);
  EXPECT_EQ(b.bus.write(pp::kDefaultAddress, &byte, 1), hal::I2cError::no_ack);
  hal::FakeI2cFaults f;
  f.transient_transfers = 1;
  b.bus.set_faults(f);
  b.bus.attach(pp::kDefaultAddress, b.chip);
  EXPECT_EQ(b.bus.write(pp::kDefaultAddress, &byte, 1), hal::I2cError::transient);
  EXPECT_EQ(b.bus.write(pp::kDefaultAddress, &byte, 1), hal::I2cError::none);
}

TEST(I2cDevBus, AMissingBusAndANonAdapterAreAbsent) {
  hal::I2cDevBus bus;
  EXPECT_EQ(bus.open("/dev/i2c-not-here"), hal::I2cError::absent);
  EXPECT_EQ(bus.open("/dev/null"), hal::I2cError::absent);  // I2C_FUNCS: ENOTTY
  EXPECT_EQ(hal::i2c_error_from_errno(EREMOTEIO), hal::I2cError::no_ack);
  EXPECT_EQ(hal::i2c_error_from_errno(ENXIO), hal::I2cError::no_ack);
  EXPECT_EQ(hal::i2c_error_from_errno(EACCES), hal::I2cError::permission_denied);
  EXPECT_EQ(hal::i2c_error_from_errno(EAGAIN), hal::I2cError::transient);
}

TEST(I2cCaptureBus, OneHexLinePerWriteAddressFirst) {
  MemoryFile out;
  ASSERT_NE(out.get(), nullptr);
  {
    hal::I2cCaptureBus bus(out.get());
    ASSERT_EQ(bus.open("/dev/i2c-1"), hal::I2cError::none);
    write(bus, std::array<std::uint8_t, 2>{pp::kPreScale, pp::prescale_for(25000000, 50)});
    write(bus, pp::channel_write(0, 307));
    std::uint8_t back = 0xAA;
    hal::I2cMessage read;
    read.address = pp::kDefaultAddress;
    read.read = true;
    read.data = &back;
    read.size = 1;
    EXPECT_EQ(bus.transfer(&read, 1), hal::I2cError::none);
    EXPECT_EQ(back, 0);
  }
  EXPECT_EQ(out.text(), "40 fe 79\n40 06 00 00 33 01\n");
}

}  // namespace
}  // namespace mien::test
