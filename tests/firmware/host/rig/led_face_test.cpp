// The LED face end to end without hardware: frames -> LedOutput -> fake GPIO
// lines -> MAX7219 chain model decoding the bit-banged words -> bitmaps.
// Rest, open mouth, smile, blink and gaze are checked on the decoded pixels.
#include <gtest/gtest.h>

#include <bitset>
#include <sstream>

#include "mien/rig/board.hpp"
#include "mien/hal/fake_gpio_lines.hpp"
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

}  // namespace
}  // namespace mien::test
