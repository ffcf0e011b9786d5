// SPI: the fake spidev's transfers shifted into the MAX7219 chain model
// (one transfer = CS low … CS high = LOAD's rising edge), and the real
// spidev backend's verdicts on nodes that are not spidev.
#include <gtest/gtest.h>

#include "mien/hal/bitbang_spi_bus.hpp"
#include "mien/hal/fake_gpio_lines.hpp"
#include "mien/hal/fake_spi_bus.hpp"
#include "mien/hal/max7219_model.hpp"
#include "mien/hal/spidev_bus.hpp"

namespace mien::test {
namespace {

// Mode 0, MSB first: each bit on DIN, sampled on CLK's rising edge.
void shift_into(hal::Max7219Chain& chain, const std::vector<std::uint8_t>& bytes) {
  chain.on_change(2, false);
  for (const std::uint8_t byte : bytes)
    for (int bit = 7; bit >= 0; --bit) {
      chain.on_change(0, ((byte >> bit) & 1) != 0);
      chain.on_change(1, true);
      chain.on_change(1, false);
    }
  chain.on_change(2, true);
}

TEST(FakeSpiBus, ATransferLatchesOneWordPerChipOfTheChain) {
  hal::FakeSpiBus bus;
  hal::Max7219Chain chain(2, 0, 1, 2);
  bus.on_transfer([&](const std::vector<std::uint8_t>& bytes) { shift_into(chain, bytes); });
  ASSERT_EQ(bus.open("/dev/spidev0.0", hal::SpiConfig{}), hal::SpiError::none);
  // The far chip's word goes first: intensity 7 to module 1, row 3 = 0x5A to module 0.
  const std::uint8_t words[4] = {0x0A, 0x07, 0x03, 0x5A};
  hal::SpiSegment s;
  s.tx = words;
  s.size = 4;
  ASSERT_EQ(bus.transfer(&s, 1), hal::SpiError::none);
  EXPECT_EQ(chain.module(1).intensity, 7);
  EXPECT_EQ(chain.module(0).rows[2], 0x5A);
  EXPECT_EQ(chain.loads(), 1u);
  EXPECT_EQ(bus.transfers().size(), 1u);
}

TEST(FakeSpiBus, RefusesSettingsTheControllerCannotDo) {
  hal::FakeSpiBus bus;
  hal::FakeSpiFaults f;
  f.max_speed_hz = 10000000;
  bus.set_faults(f);
  hal::SpiConfig c;
  c.speed_hz = 20000000;
  EXPECT_EQ(bus.open("/dev/spidev0.0", c), hal::SpiError::unsupported);
  EXPECT_EQ(bus.open("/dev/spidev9.9", hal::SpiConfig{}), hal::SpiError::absent);
}

TEST(BitbangSpiBus, ModeZeroOverThreeLinesLatchesWhatSpidevWould) {
  hal::FakeGpioLines lines({"GPIO10", "GPIO11", "GPIO8"});
  const char* names[3] = {"GPIO10", "GPIO11", "GPIO8"};
  std::size_t failed = 0;
  ASSERT_EQ(lines.request_outputs(nullptr, names, 3, "test", failed), hal::GpioError::none);
  hal::Max7219Chain by_pins(2, 0, 1, 2), by_spidev(2, 0, 1, 2);
  lines.on_change([&](std::size_t line, bool high) { by_pins.on_change(line, high); });
  hal::BitbangSpiBus bus(lines);
  hal::SpiConfig mode3;
  mode3.mode = 3;
  EXPECT_EQ(bus.open("", mode3), hal::SpiError::unsupported);  // the MAX7219 wants mode 0
  ASSERT_EQ(bus.open("", hal::SpiConfig{}), hal::SpiError::none);
  EXPECT_TRUE(lines.level(hal::BitbangSpiBus::kCs));  // idle: CS high
  const std::uint8_t words[4] = {0x0A, 0x07, 0x03, 0x5A};
  hal::SpiSegment s;
  s.tx = words;
  s.size = 4;
  ASSERT_EQ(bus.transfer(&s, 1), hal::SpiError::none);
  by_spidev.on_spi_transfer({0x0A, 0x07, 0x03, 0x5A});
  for (std::size_t m = 0; m < 2; ++m) {
    EXPECT_EQ(by_pins.module(m).rows, by_spidev.module(m).rows);
    EXPECT_EQ(by_pins.module(m).intensity, by_spidev.module(m).intensity);
  }
  EXPECT_EQ(by_pins.module(1).intensity, 7);
  EXPECT_EQ(by_pins.module(0).rows[2], 0x5A);
  EXPECT_EQ(by_pins.loads(), 2u);  // open's CS high (a rising edge from the lines' low: a no-op word), the transfer
  // 32 bits: two SCLK writes each, MOSI only when it changes, CS twice.
  EXPECT_LE(bus.writes(), 3u + 32u * 3u + 2u);
  EXPECT_GE(bus.writes(), 3u + 32u * 2u + 2u);
}

TEST(SpidevBus, AMissingNodeIsAbsentAndANonSpidevIsUnsupported) {
  hal::SpidevBus bus;
  EXPECT_EQ(bus.open("/dev/spidev-not-here", hal::SpiConfig{}), hal::SpiError::absent);
  EXPECT_EQ(bus.open("/dev/null", hal::SpiConfig{}), hal::SpiError::unsupported);
  EXPECT_FALSE(bus.is_open());
}

}  // namespace
}  // namespace mien::test
