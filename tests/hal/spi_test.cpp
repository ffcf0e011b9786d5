// SPI: the fake spidev's transfers shifted into the MAX7219 chain model
// (one transfer = CS low … CS high = LOAD's rising edge), and the real
// spidev backend's verdicts on nodes that are not spidev.
#include <gtest/gtest.h>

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

TEST(SpidevBus, AMissingNodeIsAbsentAndANonSpidevIsUnsupported) {
  hal::SpidevBus bus;
  EXPECT_EQ(bus.open("/dev/spidev-not-here", hal::SpiConfig{}), hal::SpiError::absent);
  EXPECT_EQ(bus.open("/dev/null", hal::SpiConfig{}), hal::SpiError::unsupported);
  EXPECT_FALSE(bus.is_open());
}

}  // namespace
}  // namespace mien::test
