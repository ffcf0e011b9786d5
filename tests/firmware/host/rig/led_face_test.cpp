// The LED face end to end without hardware: frames -> LedOutput -> fake GPIO
// lines -> MAX7219 chain model decoding the bit-banged words -> bitmaps.
// Rest, open mouth, smile, blink and gaze are checked on the decoded pixels.
#include <gtest/gtest.h>

#include <bitset>
#include <sstream>

#include "mien/rig/board.hpp"
#include "mien/hal/fake_gpio_lines.hpp"
#include "mien/hal/fake_spi_bus.hpp"
#include "mien/hal/max7219_model.hpp"
#include "mien/rig/led_output.hpp"

namespace mien::test {
namespace {

rig::BoardConfig led_board() {
  rig::BoardConfig b;
  b.path = "test-board.toml";
  b.transport = rig::Transport::led_gpio;
  b.tick_hz = 50;
  b.led.din = "GPIO10";
  b.led.clk = "GPIO11";
  b.led.load = "GPIO8";
  b.led.intensity = 5;
  // Not in the obvious order, so the chain mapping is tested too.
  b.led.chain = {rig::LedModule::right_eye, rig::LedModule::left_eye, rig::LedModule::mouth_0,
                 rig::LedModule::mouth_1,   rig::LedModule::mouth_2,  rig::LedModule::mouth_3};
  return b;
}

// The rig: decoded pictures as the viewer sees them.
struct Rig {
  Rig() : lines({"GPIO8", "GPIO10", "GPIO11", "GPIO17"}), chain(6, 0, 1, 2), out(board, lines) {
    lines.on_change([this](std::size_t line, bool high) { chain.on_change(line, high); });
  }
  std::array<std::uint8_t, 8> eye(bool left) const { return chain.visible(left ? 1 : 0); }
  std::array<std::uint32_t, 8> mouth() const {
    std::array<std::uint32_t, 8> rows{};
    for (std::size_t k = 0; k < 4; ++k) {
      const auto m = chain.visible(2 + k);
      for (std::size_t r = 0; r < 8; ++r) rows[r] |= static_cast<std::uint32_t>(m[r]) << (24 - 8 * k);
    }
    return rows;
  }
  rig::BoardConfig board = led_board();
  hal::FakeGpioLines lines;
  hal::Max7219Chain chain;
  rig::LedOutput out;
};

std::string picture(const std::array<std::uint32_t, 8>& rows) {
  std::string s;
  for (auto r : rows) {
    for (int c = 31; c >= 0; --c) s += ((r >> c) & 1u) != 0 ? '#' : '.';
    s += '\n';
  }
  return s;
}

// Lit rows in a mouth column (bit 31 - x), top to bottom.
std::vector<int> rows_lit(const std::array<std::uint32_t, 8>& m, int x) {
  std::vector<int> v;
  for (int r = 0; r < 8; ++r)
    if (((m[static_cast<std::size_t>(r)] >> (31 - x)) & 1u) != 0) v.push_back(r);
  return v;
}

Frame with(std::initializer_list<std::pair<Param, double>> values) {
  Frame f;
  for (const auto& [p, v] : values) f.value[index(p)] = static_cast<q14_storage>(v * kOne);
  return f;
}

TEST(LedFace, InitialisesTheChipsFromTheEdges) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err)) << err.str();
  for (std::size_t m = 0; m < 6; ++m) {
    const auto& s = rig.chain.module(m);
    EXPECT_FALSE(s.shutdown);
    EXPECT_FALSE(s.display_test);
    EXPECT_EQ(s.decode_mode, 0);
    EXPECT_EQ(s.scan_limit, 7);
    EXPECT_EQ(s.intensity, 5);
  }
}

TEST(LedFace, RestEyesOpenPupilsCentredMouthClosedLine) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  ASSERT_TRUE(rig.out.write(Frame{}));
  for (bool left : {true, false}) {
    const auto e = rig.eye(left);
    EXPECT_NE(e[1], 0) << "brow on row 1";
    EXPECT_EQ(e[0], 0);
    EXPECT_EQ(e[2], 0) << "upper lid covers the top of the eyeball";
    EXPECT_EQ(e[3], 0x7E);
    EXPECT_EQ(e[4], 0x7E & ~0x18) << "pupil at columns 3-4";
    EXPECT_EQ(e[5], 0x7E & ~0x18);
    EXPECT_EQ(e[7], 0x3C);
  }
  const auto m = rig.mouth();
  // Closed: one lit row per mouth column, the same row across (a straight line), 20 columns wide.
  int lit_columns = 0;
  for (int x = 0; x < 32; ++x) {
    const auto rows = rows_lit(m, x);
    if (rows.empty()) continue;
    ++lit_columns;
    EXPECT_EQ(rows, std::vector<int>{4}) << picture(m);
  }
  EXPECT_EQ(lit_columns, 20) << picture(m);
}

TEST(LedFace, OpenMouthTwoLipCurvesApart) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  ASSERT_TRUE(rig.out.write(with({{Param::masseter, 1.0}})));
  const auto m = rig.mouth();
  const auto centre = rows_lit(m, 15);
  ASSERT_EQ(centre.size(), 2u) << picture(m);
  EXPECT_GE(centre[1] - centre[0], 5) << picture(m);  // lips ~5.5 rows apart at the centre
  const auto near_corner = rows_lit(m, 7);
  ASSERT_FALSE(near_corner.empty());
  EXPECT_LT(near_corner.back() - near_corner.front(), centre[1] - centre[0]) << "the lips meet towards the corners\n"
                                                                           << picture(m);
  // Half open lies between closed and fully open: the shape follows the parameter.
  ASSERT_TRUE(rig.out.write(with({{Param::masseter, 0.5}})));
  const auto half = rows_lit(rig.mouth(), 15);
  ASSERT_EQ(half.size(), 2u);
  EXPECT_LT(half[1] - half[0], centre[1] - centre[0]);
  EXPECT_GE(half[1] - half[0], 2);
}

TEST(LedFace, SmileLiftsTheCornersAboveTheCentre) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  ASSERT_TRUE(rig.out.write(with({{Param::zygomatic_major_l, 1.0}, {Param::zygomatic_major_r, 1.0}})));
  const auto m = rig.mouth();
  int first = -1, last = -1;
  for (int x = 0; x < 32; ++x)
    if (!rows_lit(m, x).empty()) {
      if (first < 0) first = x;
      last = x;
    }
  ASSERT_GE(first, 0);
  const int centre_row = rows_lit(m, 15).front();
  EXPECT_LE(rows_lit(m, first).front(), centre_row - 2) << picture(m);
  EXPECT_LE(rows_lit(m, last).front(), centre_row - 2) << picture(m);
  EXPECT_GT(last - first + 1, 20) << "a smile is wider than the mouth at rest\n" << picture(m);
  // A one-sided smile lifts only that corner (the face's left = the viewer's right).
  ASSERT_TRUE(rig.out.write(with({{Param::zygomatic_major_l, 1.0}})));
  const auto one = rig.mouth();
  int l = -1, r = -1;
  for (int x = 0; x < 32; ++x)
    if (!rows_lit(one, x).empty()) {
      if (l < 0) l = x;
      r = x;
    }
  EXPECT_LT(rows_lit(one, r).front(), rows_lit(one, l).front()) << picture(one);
  // Frown: triangularis pulls the corners down.
  ASSERT_TRUE(rig.out.write(with({{Param::triangularis_l, 1.0}, {Param::triangularis_r, 1.0}})));
  const auto frown = rig.mouth();
  EXPECT_GT(rows_lit(frown, 7).back(), rows_lit(frown, 15).back()) << picture(frown);
}

TEST(LedFace, FunnelerNarrowsPressorSeals) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  const auto width = [&](const Frame& f) {
    EXPECT_TRUE(rig.out.write(f));
    int n = 0;
    for (int x = 0; x < 32; ++x) n += rows_lit(rig.mouth(), x).empty() ? 0 : 1;
    return n;
  };
  EXPECT_LT(width(with({{Param::orbicularis_oris_funneler, 1.0}})), width(Frame{}) - 6);
  EXPECT_GT(width(with({{Param::risorius_l, 1.0}, {Param::risorius_r, 1.0}})), width(Frame{}) + 4);
  ASSERT_TRUE(rig.out.write(with({{Param::masseter, 0.6}, {Param::orbicularis_oris_pressor, 1.0}})));
  EXPECT_EQ(rows_lit(rig.mouth(), 15).size(), 1u) << "pressed lips: a closed line";
}

TEST(LedFace, BlinkShutsTheEyesToALine) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  ASSERT_TRUE(rig.out.write(
      with({{Param::orbicularis_oculi_palpebralis_l, 1.0}, {Param::orbicularis_oculi_palpebralis_r, 1.0}})));
  for (bool left : {true, false}) {
    const auto e = rig.eye(left);
    for (int r = 2; r < 7; ++r) EXPECT_EQ(e[static_cast<std::size_t>(r)], 0) << "row " << r;
    EXPECT_EQ(e[7], 0x7E);
  }
  // Half closed: the lid comes down part way.
  ASSERT_TRUE(rig.out.write(with({{Param::orbicularis_oculi_palpebralis_l, 0.5}})));
  const auto e = rig.eye(true);
  EXPECT_EQ(e[3], 0);
  EXPECT_EQ(e[4], 0);
  EXPECT_NE(e[6], 0);
  EXPECT_EQ(rig.eye(false)[3], 0x7E);  // the other eye stays open
}

TEST(LedFace, GazeMovesThePupils) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  ASSERT_TRUE(rig.out.write(with({{Param::eye_yaw, 1.0}})));
  for (bool left : {true, false}) {
    EXPECT_EQ(rig.eye(left)[4], 0x7E & ~0x06) << "pupil at columns 5-6";
  }
  ASSERT_TRUE(rig.out.write(with({{Param::eye_yaw, -1.0}})));
  EXPECT_EQ(rig.eye(true)[4], 0x7E & ~0x60);  // columns 1-2
  ASSERT_TRUE(rig.out.write(with({{Param::eye_pitch, 1.0}})));
  EXPECT_EQ(rig.eye(true)[3], 0x7E & ~0x18);  // looking up: rows 3-4
  EXPECT_EQ(rig.eye(true)[5], 0x7E);
}

TEST(LedFace, BrowsRaiseAndFrown) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  ASSERT_TRUE(rig.out.write(with({{Param::frontalis_medialis_l, 1.0}, {Param::frontalis_lateralis_l, 1.0}})));
  EXPECT_EQ(rig.eye(true)[0], 0x7E);
  EXPECT_EQ(rig.eye(true)[1], 0);
  ASSERT_TRUE(rig.out.write(with({{Param::corrugator_supercilii_l, 1.0}})));
  const auto e = rig.eye(true);
  EXPECT_EQ(e[2] & 0x40, 0x40) << "the inner end (low columns on the face's left eye) drops";
}

TEST(LedFace, StopBlanksShutsDownAndReleases) {
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  ASSERT_TRUE(rig.out.write(with({{Param::masseter, 1.0}})));
  rig.out.stop();
  for (std::size_t m = 0; m < 6; ++m) {
    EXPECT_TRUE(rig.chain.module(m).shutdown);
    for (auto row : rig.chain.module(m).rows) EXPECT_EQ(row, 0);
  }
  EXPECT_TRUE(rig.lines.released());
}

TEST(LedFace, MissingLineNamesWhichOne) {
  rig::BoardConfig b = led_board();
  b.led.load = "GPIO99";
  hal::FakeGpioLines lines({"GPIO10", "GPIO11", "GPIO8"});
  rig::LedOutput out(b, lines);
  std::ostringstream err;
  EXPECT_FALSE(out.start(err));
  EXPECT_EQ(err.str(),
            "mien: cannot get GPIO line 'GPIO99' (load in test-board.toml): GPIO line not found; `mien devices` lists "
            "the named lines\n");
}

TEST(LedFace, GpioWritesPerFrame) {
  // docs/performance.md, "Hardware outputs": writes for a full redraw of
  // the six-module chain and for a typical frame.
  Rig rig;
  std::ostringstream err;
  ASSERT_TRUE(rig.out.start(err));
  const std::size_t at_start = rig.lines.writes();
  ASSERT_TRUE(rig.out.write(with({{Param::masseter, 1.0}, {Param::eye_yaw, 1.0}})));
  const std::size_t full = rig.lines.writes() - at_start;
  ASSERT_TRUE(rig.out.write(with({{Param::masseter, 1.0}, {Param::eye_yaw, 1.0}})));
  EXPECT_EQ(rig.lines.writes() - at_start, full) << "an unchanged frame writes nothing";
  // Every bit: two CLK writes, DIN only when it changes; LOAD twice per row.
  EXPECT_LE(full, 8u * (6u * 16u * 3u + 2u));
  EXPECT_GE(full, 4u * (6u * 16u * 2u + 2u));  // at least half the rows changed from blank
  std::printf("[ metric ] led_gpio_writes_full_frame=%zu bits_clocked=%zu\n", full, rig.chain.bits_clocked());
}

// The same board on spidev: the fake spidev's transfers go into a second
// chain model, one transfer per register write (CS low ... CS high).
struct SpiRig {
  explicit SpiRig(rig::BoardConfig b) : board(std::move(b)), chain(6, 0, 1, 2), out(board, bus) {
    board.led.bus = rig::LedBus::spi;
    bus.on_transfer([this](const std::vector<std::uint8_t>& bytes) { chain.on_spi_transfer(bytes); });
  }
  rig::BoardConfig board;
  hal::FakeSpiBus bus;
  hal::Max7219Chain chain;
  rig::LedOutput out;
};

std::vector<Frame> a_few_faces() {
  return {with({}),
          with({{Param::masseter, 1.0}, {Param::eye_yaw, 1.0}}),
          with({{Param::zygomatic_major_l, 1.0}, {Param::zygomatic_major_r, 0.5}, {Param::frontalis_medialis_l, 1.0}}),
          with({{Param::orbicularis_oculi_palpebralis_l, 1.0}, {Param::orbicularis_oris_funneler, 1.0}}),
          with({{Param::masseter, 0.4}, {Param::eye_pitch, -1.0}, {Param::corrugator_supercilii_l, 1.0}})};
}

TEST(LedFaceSpi, TheSamePixelsAsTheGpioPathForTheSameFrames) {
  Rig gpio;
  SpiRig spi(led_board());
  std::ostringstream err;
  ASSERT_TRUE(gpio.out.start(err));
  ASSERT_TRUE(spi.out.start(err)) << err.str();
  EXPECT_EQ(spi.bus.config().speed_hz, 1000000u);
  EXPECT_EQ(spi.bus.config().mode, 0);
  for (const Frame& f : a_few_faces()) {
    const std::size_t before = spi.bus.transfers().size();
    ASSERT_TRUE(gpio.out.write(f));
    ASSERT_TRUE(spi.out.write(f));
    EXPECT_LE(spi.bus.transfers().size() - before, 8u);  // at most one transfer per row
    for (std::size_t m = 0; m < 6; ++m) EXPECT_EQ(spi.chain.visible(m), gpio.chain.visible(m)) << "module " << m;
    for (const auto& t : spi.bus.transfers()) EXPECT_EQ(t.size(), 12u);  // a 16-bit word per module
  }
  std::size_t lit = 0;
  for (std::size_t m = 0; m < 6; ++m)
    for (auto row : spi.chain.visible(m)) lit += std::bitset<8>(row).count();
  EXPECT_GT(lit, 20u);  // not two blank pictures agreeing
  // docs/performance.md, "Hardware outputs": a full redraw from blank on spidev.
  SpiRig fresh(led_board());
  ASSERT_TRUE(fresh.out.start(err));
  const std::size_t at_start = fresh.bus.transfers().size();
  ASSERT_TRUE(fresh.out.write(with({{Param::masseter, 1.0}, {Param::eye_yaw, 1.0}})));
  const std::size_t full = fresh.bus.transfers().size() - at_start;
  ASSERT_TRUE(fresh.out.write(with({{Param::masseter, 1.0}, {Param::eye_yaw, 1.0}})));
  EXPECT_EQ(fresh.bus.transfers().size() - at_start, full) << "an unchanged frame sends nothing";
  std::printf("[ metric ] led_spi_transfers_full_frame=%zu bytes=%zu init_transfers=%zu\n", full, 12 * full, at_start);
  spi.out.stop();
  EXPECT_FALSE(spi.bus.is_open());
  for (std::size_t m = 0; m < 6; ++m) EXPECT_TRUE(spi.chain.module(m).shutdown);
}

TEST(LedFaceSpi, AMissingSpidevSaysHowToEnableIt) {
  SpiRig spi(led_board());
  hal::FakeSpiFaults f;
  f.absent = true;
  spi.bus.set_faults(f);
  std::ostringstream err;
  EXPECT_FALSE(spi.out.start(err));
  EXPECT_EQ(err.str(),
            "mien: cannot open /dev/spidev0.0 (device in test-board.toml): no such SPI device; enable SPI "
            "(dtparam=spi=on in /boot/firmware/config.txt, then reboot), or wire the chain to three GPIO lines with "
            "bus = \"gpio\"\n");
  f.absent = false;
  f.permission_denied = true;
  spi.bus.set_faults(f);
  std::ostringstream err2;
  EXPECT_FALSE(spi.out.start(err2));
  EXPECT_NE(err2.str().find("permission denied; add yourself to the spi group"), std::string::npos) << err2.str();
}

// A picture with one lit pixel in the top-left corner and a bar down the
// left column's top half: where each lands tells the turn.
constexpr std::array<std::uint8_t, 8> kCorner = {0x80 | 0x40, 0x80, 0x80, 0x80, 0, 0, 0, 0};

TEST(LedOrientation, TurnsClockwiseThenMirrors) {
  using rig::orient;
  EXPECT_EQ(orient(kCorner, {0, false}), kCorner);
  // 90 clockwise: the left column becomes the top row, read from the right.
  const std::array<std::uint8_t, 8> r90 = {0x0F, 0x01, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(orient(kCorner, {90, false}), r90);
  const std::array<std::uint8_t, 8> r180 = {0, 0, 0, 0, 0x01, 0x01, 0x01, 0x03};
  EXPECT_EQ(orient(kCorner, {180, false}), r180);
  const std::array<std::uint8_t, 8> r270 = {0, 0, 0, 0, 0, 0, 0x80, 0xF0};
  EXPECT_EQ(orient(kCorner, {270, false}), r270);
  const std::array<std::uint8_t, 8> mirrored = {0x01 | 0x02, 0x01, 0x01, 0x01, 0, 0, 0, 0};
  EXPECT_EQ(orient(kCorner, {0, true}), mirrored);
  const std::array<std::uint8_t, 8> r90m = {0xF0, 0x80, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(orient(kCorner, {90, true}), r90m);
  // Four quarter turns are none; 90 then 270 is none.
  EXPECT_EQ(orient(orient(orient(orient(kCorner, {90, false}), {90, false}), {90, false}), {90, false}), kCorner);
  EXPECT_EQ(orient(orient(kCorner, {90, false}), {270, false}), kCorner);
}

TEST(LedOrientation, EachModuleOfTheChainIsTurnedByItsOwn) {
  rig::BoardConfig b = led_board();
  b.led.orientation = {{0, false}, {180, false}, {90, false}, {90, false}, {90, true}, {270, false}};
  SpiRig turned(b);
  SpiRig upright(led_board());
  std::ostringstream err;
  ASSERT_TRUE(turned.out.start(err));
  ASSERT_TRUE(upright.out.start(err));
  const Frame f = with({{Param::masseter, 1.0}, {Param::eye_yaw, 1.0}, {Param::zygomatic_major_l, 1.0}});
  ASSERT_TRUE(turned.out.write(f));
  ASSERT_TRUE(upright.out.write(f));
  bool some_differ = false;
  for (std::size_t m = 0; m < 6; ++m) {
    EXPECT_EQ(turned.chain.visible(m), rig::orient(upright.chain.visible(m), b.led.orientation[m])) << "module " << m;
    some_differ = some_differ || turned.chain.visible(m) != upright.chain.visible(m);
  }
  EXPECT_TRUE(some_differ);
}

TEST(LedFace, PiLineNamesAreFoundEitherWay) {
  // A Pi 3/4 kernel names BCM GPIO 10, 11, 8 by function; the board says GPIO10 ...
  Rig rig;
  hal::FakeGpioLines pi4({"SPI_MOSI", "SPI_SCLK", "SPI_CE0_N"});
  rig::LedOutput out(rig.board, pi4);
  std::ostringstream err;
  EXPECT_TRUE(out.start(err)) << err.str();
  EXPECT_GT(pi4.writes(), 0u);
  // ... and the other way round: a board written for a Pi 4 on a Pi 5.
  rig::BoardConfig b = led_board();
  b.led.din = "SPI_MOSI";
  b.led.clk = "SPI_SCLK";
  b.led.load = "SPI_CE0_N";
  hal::FakeGpioLines pi5({"GPIO10", "GPIO11", "GPIO8"});
  rig::LedOutput out5(b, pi5);
  EXPECT_TRUE(out5.start(err)) << err.str();
  EXPECT_EQ(hal::gpio_line_alias("GPIO7"), std::string("SPI_CE1_N"));
  EXPECT_EQ(hal::gpio_line_alias("GPIO17"), nullptr);
}

}  // namespace
}  // namespace mien::test
