// The Maestro backend against the Maestro model (written from Pololu's
// user's guide) on a real pseudo-terminal and on the in-memory port: only
// valid packets, the guide's bytes, targets within the board's limits, the
// failsafe on stop, Get Errors reported with its bits named, and a device
// that answers garbage, stops answering, is absent or goes away.
#include <gtest/gtest.h>

#include <deque>
#include <sstream>
#include <string>
#include <vector>

#include "fake_clock.hpp"
#include "mien/hal/fake_serial_ports.hpp"
#include "mien/hal/maestro_model.hpp"
#include "mien/hal/maestro_protocol.hpp"
#include "mien/rig/maestro_link.hpp"
#include "servo_board.hpp"

namespace mien::test {
namespace {

using rig::ChannelSpec;
using rig::Failsafe;

// The Maestro boards: 1200..1800 µs.
rig::Servo servo(const char* name, std::uint8_t channel, Failsafe failsafe, std::size_t param) {
  return link_test_servo(name, channel, failsafe, param, 1200, 1800);
}

rig::BoardConfig board() {
  return link_test_board(rig::Transport::maestro,
                         {servo("jaw", 0, Failsafe::neutral, 34), servo("lid", 1, Failsafe::limp, 30),
                          servo("neck", 2, Failsafe::hold, 38), servo("eye", 4, Failsafe::neutral, 35)});
}

// A Maestro that can be made to answer garbage or nothing at all.
class FlakyMaestro final : public hal::SerialDeviceModel {
 public:
  enum class Mode { ok, garbage, silent };
  explicit FlakyMaestro(hal::MaestroModel& m) : m_(m) {}
  void receive(const std::uint8_t* data, std::size_t size) override { m_.receive(data, size); }
  std::size_t transmit(std::uint8_t* out, std::size_t max) override {
    std::uint8_t scratch[64];
    const std::size_t n = m_.transmit(scratch, sizeof scratch);
    if (mode == Mode::garbage && n > 0) queue_.insert(queue_.end(), 5, 0xFF);  // five bytes for a two-byte answer
    if (mode == Mode::ok) queue_.insert(queue_.end(), scratch, scratch + n);
    std::size_t k = 0;
    for (; k < max && !queue_.empty(); ++k) {
      out[k] = queue_.front();
      queue_.pop_front();
    }
    return k;
  }
  Mode mode = Mode::ok;

 private:
  hal::MaestroModel& m_;
  std::deque<std::uint8_t> queue_;
};

struct Rig {
  explicit Rig(hal::SerialPort& port, const std::string& path, unsigned model_channels = 12, bool require = false)
      : log(text), b(board()), link(port, clock, options(path, model_channels, require), rig::channel_specs(b.servos), log),
        output(b, link) {}
  static rig::MaestroLinkOptions options(const std::string& path, unsigned channels, bool require) {
    rig::MaestroLinkOptions o;
    o.port = path;
    o.model_channels = channels;
    o.require_hardware = require;
    return o;
  }
  // One frame at the board's rate, the clock 20 ms on.
  bool tick(q14 jaw = 0) {
    Frame f;
    f.tick = k++;
    f.value[34] = static_cast<q14_storage>(jaw);
    f.value[30] = static_cast<q14_storage>(-jaw);
    f.value[38] = static_cast<q14_storage>(jaw / 2);
    f.value[35] = static_cast<q14_storage>(jaw);
    const bool ok = output.write(f);
    clock.advance_us(20000);
    return ok;
  }
  std::ostringstream text;
  FakeClock clock{1};
  rig::LinkLog log;
  rig::BoardConfig b;
  rig::MaestroLink link;
  rig::LinkServoOutput output;
  Tick k = 0;
};

void wide_open(hal::MaestroModel& m) {  // no clamping in the model: what arrives is what was sent
  for (std::size_t ch = 0; ch < m.channel_count(); ++ch) {
    m.channel(ch).min = 0;
    m.channel(ch).max = hal::maestro_protocol::kMaxValue;
  }
}

TEST(MaestroFrame, SetTargetPerChannelIsTheGuidesBytes) {
  std::vector<ChannelSpec> ch(3);
  ch[2].used = true;
  std::vector<std::uint8_t> out;
  rig::maestro_frame_bytes(ch, {0, 0, 6000}, false, out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0x84, 0x02, 0x70, 0x2E}));
  // A Mini: runs of consecutive used channels as one Set Multiple Targets, a lone channel as Set Target.
  std::vector<ChannelSpec> mini(5);
  mini[0].used = mini[1].used = mini[4].used = true;
  rig::maestro_frame_bytes(mini, {6000, 4000, 0, 0, 8000}, true, out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0x9F, 2, 0, 0x70, 0x2E, 0x20, 0x1F, 0x84, 4, 0x40, 0x3E}));
}

TEST(MaestroLink, OverAPtyOnlyValidPacketsAndTargetsWithinTheLimits) {
  hal::MaestroModel m(12);
  wide_open(m);
  hal::PtySerialPort port(m);
  ASSERT_TRUE(port.created());
  Rig r(port, port.device_path());
  ASSERT_TRUE(r.link.ensure_connected()) << r.text.str();
  EXPECT_TRUE(port.line_is_raw_8n1());
  // Device-side speed and acceleration unlimited on the used channels: the host limits.
  std::size_t zeroed = 0;
  for (const auto& c : m.log())
    if ((c.command == hal::maestro::kSetSpeed || c.command == hal::maestro::kSetAcceleration) && c.value == 0) ++zeroed;
  EXPECT_EQ(zeroed, 8u);
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(r.tick(i % 100 < 50 ? kOne : -kOne));
  EXPECT_EQ(m.invalid_packets(), 0u);
  EXPECT_EQ(r.link.frames_sent(), 300u);
  std::size_t targets = 0;
  for (const auto& c : m.log()) {
    if (c.command != hal::maestro::kSetTarget) continue;
    ++targets;
    ASSERT_TRUE(c.channel == 0 || c.channel == 1 || c.channel == 2 || c.channel == 4) << int{c.channel};
    EXPECT_GE(c.value, 1200 * 4);
    EXPECT_LE(c.value, 1800 * 4);
  }
  EXPECT_GE(targets, 4u * 300);
  EXPECT_EQ(m.channel(3).target, 0);  // an unused channel is never touched
  EXPECT_NE(m.channel(0).target, 1500 * 4);  // it moved
}

TEST(MaestroLink, FailsafeOnStopNeutralLimpAndHold) {
  hal::MaestroModel m(12);
  wide_open(m);
  hal::PtySerialPort port(m);
  Rig r(port, port.device_path());
  for (int i = 0; i < 100; ++i) r.tick(kOne);
  const std::uint16_t neck = m.channel(2).target;
  ASSERT_NE(neck, 1500 * 4);
  ASSERT_TRUE(r.link.send_failsafe());
  EXPECT_EQ(m.channel(0).target, 1500 * 4);  // neutral
  EXPECT_EQ(m.channel(4).target, 1500 * 4);
  EXPECT_EQ(m.channel(1).target, 0);          // limp: no pulses
  EXPECT_EQ(m.channel(2).target, neck);       // hold: left as it was
  EXPECT_EQ(m.invalid_packets(), 0u);
}

TEST(MaestroLink, GetErrorsEverySecondReportsTheBitsByName) {
  hal::MaestroModel m(12);
  hal::PtySerialPort port(m);
  Rig r(port, port.device_path());
  r.tick();
  const std::uint8_t stray = 0x3F;  // a data byte without a command: the protocol error bit
  m.receive(&stray, 1);
  for (int i = 0; i < 49; ++i) r.tick();
  EXPECT_EQ(r.text.str().find("reports errors"), std::string::npos);  // not yet a second
  r.tick();
  r.tick();
  EXPECT_NE(r.text.str().find("mien: Maestro " + port.device_path() + " reports errors 0x0010: serial protocol\n"),
            std::string::npos)
      << r.text.str();
  EXPECT_EQ(r.link.error_reports(), 1u);
  for (int i = 0; i < 60; ++i) r.tick();  // the register was cleared by reading it: no second report
  EXPECT_EQ(r.link.error_reports(), 1u);
}

TEST(MaestroLink, GarbageAndSilenceAreOneLineEachThenTheDeviceIsReopened) {
  hal::MaestroModel m(12);
  FlakyMaestro flaky(m);
  hal::MemorySerialPort port(flaky);
  Rig r(port, "/dev/ttyACM0");
  r.tick();
  flaky.mode = FlakyMaestro::Mode::garbage;
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(r.tick());
  EXPECT_NE(r.text.str().find("answered garbage to Get Errors (5 bytes"), std::string::npos) << r.text.str();
  flaky.mode = FlakyMaestro::Mode::silent;
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(r.tick());
  EXPECT_NE(r.text.str().find("no answer to Get Errors"), std::string::npos) << r.text.str();
  EXPECT_NE(r.text.str().find("lost (stopped answering Get Errors)"), std::string::npos) << r.text.str();
  EXPECT_GE(r.link.reconnects(), 1u);
  EXPECT_GE(port.opens(), 2);
  EXPECT_GE(r.link.bad_answers(), 3u);
  flaky.mode = FlakyMaestro::Mode::ok;
  const auto sent = r.link.frames_sent();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(r.tick());
  EXPECT_EQ(r.link.frames_sent(), sent + 10);
}

TEST(MaestroLink, AbsentWaitsUnplugDropsAndCountsThenReconnects) {
  hal::MaestroModel m(12);
  hal::MemorySerialPort port(m);
  port.remove();
  Rig r(port, "/dev/ttyACM0");
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(r.tick());
  EXPECT_NE(r.text.str().find("waiting for the Maestro at /dev/ttyACM0 (no such port); the engine keeps running"),
            std::string::npos);
  EXPECT_EQ(r.link.frames_dropped(), 10u);
  port.reinsert();
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(r.tick());  // within the 500 ms rescan
  EXPECT_TRUE(r.link.connected());
  const auto before = r.link.frames_dropped();
  port.set_faults({false, false, 5, 0});  // unplugged halfway through the next frame
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(r.tick());
  EXPECT_NE(r.text.str().find("lost (no such port)"), std::string::npos) << r.text.str();
  EXPECT_GT(r.link.frames_dropped(), before);
  port.reinsert();
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(r.tick());
  EXPECT_EQ(r.link.reconnects(), 1u);
  EXPECT_NE(r.text.str().find("reconnected; re-armed from the failsafe position"), std::string::npos);
}

TEST(MaestroLink, HangUpOnAPtyIsALostDeviceNotACrash) {
  hal::MaestroModel m(12);
  hal::PtySerialPort port(m);
  Rig r(port, port.device_path());
  r.tick();
  port.hang_up();
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(r.tick());
  EXPECT_NE(r.text.str().find("lost ("), std::string::npos) << r.text.str();
  EXPECT_GT(r.link.frames_dropped(), 10u);
}

TEST(MaestroLink, RequireHardwareIsFatalAtTheFirstTry) {
  hal::MaestroModel m(12);
  hal::MemorySerialPort port(m);
  port.remove();
  Rig r(port, "/dev/ttyACM0", 12, true);
  EXPECT_FALSE(r.link.ensure_connected());
  EXPECT_TRUE(r.link.fatal());
  EXPECT_FALSE(r.tick());
  EXPECT_NE(r.text.str().find("mien: error: no Maestro at /dev/ttyACM0 (no such port)"), std::string::npos);
}

TEST(MaestroLink, MicroMaestroGetsSetTargetOnly) {
  hal::MaestroModel m(6);
  hal::MemorySerialPort port(m);
  Rig r(port, "/dev/ttyACM0", 6);
  for (int i = 0; i < 20; ++i) r.tick(kOne);
  EXPECT_EQ(m.invalid_packets(), 0u);  // a Micro refuses 0x9F: none was sent
  bool multiple = false;
  for (std::uint8_t b : port.written()) multiple = multiple || b == hal::maestro::kSetMultipleTargets;
  EXPECT_FALSE(multiple);
}

}  // namespace
}  // namespace mien::test
