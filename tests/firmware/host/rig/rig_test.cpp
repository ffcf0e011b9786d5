// open_rig, the one seam between the loop and a board's output: finding
// boards, a capture on simulated time, Ctrl-C, a board with nothing to
// stream to. The transports end to end: tests/firmware/cli (cli.hardware).
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "engine_harness.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/rig/rig.hpp"

namespace mien::test {
namespace {

namespace fs = std::filesystem;

rig::BoardConfig file_board(unsigned hz) {
  rig::BoardConfig b;
  b.name = "test-file";
  b.transport = rig::Transport::file;
  b.tick_hz = hz;
  return b;
}

std::string scratch(const char* name) { return (fs::temp_directory_path() / (std::string("mien_rig_test_") + name)).string(); }

std::size_t lines_in(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

firmware::PacedResult play_into(rig::Rig& rig, Tick last_tick) {
  const std::vector<MovementSpec> plan = {
      testing::movement(Channel::emotion, 0.1, 1.0, 0.2, 0.3, {{Param::zygomatic_major_l, 0.7}})};
  auto engine = std::make_unique<Engine<>>();
  EXPECT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  return firmware::run_paced(*engine, source, last_tick, rig, rig.clock());
}

TEST(Rig, FindsBoardsAndRigsByNameAndListsThemOtherwise) {
  std::string path;
  std::ostringstream err;
  ASSERT_TRUE(rig::find_board("sim", path, err));
  EXPECT_EQ(fs::path(path).parent_path().filename(), "sim");
  ASSERT_TRUE(rig::find_board("hid-servo-head", path, err));
  EXPECT_EQ(fs::path(path).parent_path().parent_path().filename(), "rigs");
  EXPECT_TRUE(err.str().empty());
  EXPECT_FALSE(rig::find_board("no-such-board", path, err));
  EXPECT_NE(err.str().find("no board 'no-such-board'"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("rpi-led-face"), std::string::npos) << err.str();
}

TEST(Rig, ACaptureRunsOnSimulatedTimeAtTheBoardsRate) {
  const std::string out = scratch("capture.csv");
  fs::remove(out);
  rig::RigOptions options;
  options.engine_hz = 100;
  options.capture = out;
  std::ostringstream err;
  auto opened = rig::open_rig(file_board(50), options, err);
  ASSERT_NE(opened.rig, nullptr) << err.str();
  const std::uint32_t before = opened.rig->clock().now_us();
  const auto r = play_into(*opened.rig, 199);
  EXPECT_EQ(r.pace.deadline_misses, 0u);
  EXPECT_EQ(static_cast<std::uint32_t>(opened.rig->clock().now_us() - before), 1990000u);  // simulated: 1.99 s
  EXPECT_EQ(opened.rig->finish(r.run, 199), firmware::kExitOk);
  opened.rig.reset();
  EXPECT_EQ(lines_in(out), 1u + 100u);  // the header, then every other engine frame
  EXPECT_FALSE(fs::exists(out + ".partial"));
  fs::remove(out);
}

TEST(Rig, InterruptStopsTheRunAndExits130) {
  const std::string out = scratch("sigint.csv");
  rig::RigOptions options;
  options.capture = out;
  std::ostringstream err;
  auto opened = rig::open_rig(file_board(100), options, err);
  ASSERT_NE(opened.rig, nullptr) << err.str();
  std::raise(SIGINT);  // the rig's handler takes it: the next write refuses
  EXPECT_TRUE(opened.rig->stopped());
  const auto r = play_into(*opened.rig, 199);
  EXPECT_TRUE(r.run.sink_failed);
  EXPECT_EQ(r.run.frames, 0);
  EXPECT_EQ(opened.rig->finish(r.run, 199), firmware::kExitInterrupted);
  EXPECT_TRUE(err.str().empty()) << err.str();
  opened.rig.reset();
  fs::remove(out);
}

TEST(Rig, ABareMetalBoardHasNothingToStreamToAndWritesNothing) {
  rig::BoardConfig b = file_board(100);
  b.name = "mps2-an386";
  b.transport = rig::Transport::semihosting;
  const std::string out = scratch("never.csv");
  rig::RigOptions options;
  options.capture = out;
  std::ostringstream err;
  const auto opened = rig::open_rig(b, options, err);
  EXPECT_EQ(opened.rig, nullptr);
  EXPECT_EQ(opened.exit_code, firmware::kExitBadInput);
  EXPECT_NE(err.str().find("runs bare metal"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

}  // namespace
}  // namespace mien::test
