// A head that never jumps and a host that listens: a short glitch resumes
// without the failsafe snap; a power loss or a watchdog trip re-arms from
// the failsafe position, limp (and unknown hold) servos from neutral at a
// quarter of their speed; the device's growing error counters are one line
// each; unused channels are "no change"; a transient I/O error keeps the
// device open. All on the emulator and a fake clock.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>

#include "hid_test_support.hpp"
#include "mien/hal/hidapi_device.hpp"

namespace mien::test {
namespace {

namespace hidp = hal::hidp;

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// Jaw open, neck turned, lid shut: every servo far from neutral.
Frame far_from_neutral(Tick t) {
  Frame fr = frame_at(t, Param::masseter, 1.0);
  fr.value[index(Param::head_yaw)] = kOne;
  fr.value[index(Param::orbicularis_oculi_palpebralis_l)] = kOne;
  return fr;
}

void stream(HostRig& rig, FakeClock& clock, Tick from, Tick to) {
  for (Tick t = from; t < to; ++t) {
    ASSERT_TRUE(rig.out.write(far_from_neutral(t)));
    clock.advance_us(20000);
  }
}

std::vector<hal::EmulatedFrame> armed_frames(const hal::HidEmulator& dev) {
  std::vector<hal::EmulatedFrame> out;
  for (const auto& f : dev.frames())
    if ((f.flags & hidp::kFlagFailsafe) == 0) out.push_back(f);
  return out;
}

int failsafes(const hal::HidEmulator& dev) {
  int n = 0;
  for (const auto& f : dev.frames()) n += (f.flags & hidp::kFlagFailsafe) != 0;
  return n;
}

TEST(HidReconnect, AShortGlitchResumesWithoutTheFailsafe) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 250));
  hal::HidEmulatorFaults f;
  f.unplug_after_frames = 100;      // all servos at their far positions by then
  f.replug_after_enumerations = 1;  // back at the next scan, 20 ms later: still armed
  dev.set_faults(f);
  HostRig rig(small_head(), dev, clock);
  stream(rig, clock, 0, 200);
  const std::string text = rig.text.str();
  EXPECT_NE(text.find("reconnected (protocol 1.0, 16 channels, watchdog 250 ms); still armed at frame "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(": resumed without the failsafe"), std::string::npos);
  EXPECT_EQ(failsafes(dev), 1);  // the one at the first connect, never again
  EXPECT_EQ(rig.link.resumes(), 1u);
  // The frames either side of the glitch (the failsafe and 99 armed frames
  // before it): the same positions, nothing moved.
  const auto frames = armed_frames(dev);
  ASSERT_GT(frames.size(), 100u);
  for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(frames[99].values[c], frames[98].values[c]) << "channel " << c;
  EXPECT_EQ(frames[98].values[0], 1700 * 4);
}

TEST(HidReconnect, AGlitchLongerThanTheWatchdogReArmsFromTheFailsafe) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 100));
  hal::HidEmulatorFaults f;
  f.unplug_after_frames = 100;
  f.replug_after_enumerations = 2;  // 500 ms later: the watchdog (100 ms) fired
  dev.set_faults(f);
  HostRig rig(small_head(), dev, clock);
  stream(rig, clock, 0, 400);
  EXPECT_EQ(failsafes(dev), 2);
  EXPECT_EQ(rig.link.resumes(), 0u);
  const auto frames = armed_frames(dev);
  ASSERT_GT(frames.size(), 100u);
  const auto& first = frames[99];  // the first after the reconnect
  EXPECT_LE(std::abs(first.values[0] - 1300 * 4), 160);  // jaw: from neutral, its failsafe
  EXPECT_EQ(first.values[1], frames[98].values[1]);       // neck: held, the device kept power
  // Lid (limp): from neutral, not from the shut lid it had before (1700 µs),
  // at a quarter of its acceleration (20 µs per tick² -> 5 µs).
  EXPECT_LE(first.values[2], 1305 * 4);
  EXPECT_EQ(frames[98].values[2], 1700 * 4);
  for (std::size_t i = 100; i < frames.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c)
      EXPECT_LE(std::abs(frames[i].values[c] - frames[i - 1].values[c]), 160) << "jump at " << i << " ch " << c;
  EXPECT_EQ(frames.back().values[2], 1700 * 4);  // and it gets there
}

TEST(HidReconnect, APowerLossRampsEveryServoFromItsFailsafePositionSlowlyWhereUnknown) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 250));
  HostRig rig(small_head(), dev, clock);
  stream(rig, clock, 0, 100);
  dev.power_loss();
  stream(rig, clock, 100, 110);  // absent: dropped, counted
  dev.replug();
  stream(rig, clock, 110, 400);
  const std::string text = rig.text.str();
  EXPECT_NE(text.find("re-armed from the failsafe position"), std::string::npos) << text;
  EXPECT_EQ(failsafes(dev), 2);
  const auto frames = armed_frames(dev);
  ASSERT_GT(frames.size(), 150u);
  const auto& first = frames[100];
  EXPECT_LE(std::abs(first.values[0] - 1300 * 4), 160);  // jaw: neutral is what the failsafe set
  // Neck (hold) and lid (limp) lost their pulses with the power: from
  // neutral, slowly (5 µs per tick² = 20 qus instead of 80).
  EXPECT_LE(std::abs(first.values[1] - 1500 * 4), 20);
  EXPECT_LE(std::abs(first.values[2] - 1300 * 4), 20);
  EXPECT_LE(std::abs(frames[101].values[2] - first.values[2]), 40);
  EXPECT_EQ(frames.back().values[1], 2000 * 4);
  EXPECT_EQ(frames.back().values[2], 1700 * 4);
}

TEST(HidReconnect, GrowingDeviceCountersAreOneLineEach) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 100));
  HostRig rig(small_head(), dev, clock);
  stream(rig, clock, 0, 20);
  // A corrupted report reaches the device (a flipped bit on the wire).
  hidp::OutputFragment bad;
  bad.flags = hidp::kFlagArm | hidp::kFlagLast;
  bad.count = 1;
  bad.values[0] = 6000;
  hidp::Report r = hidp::encode_output(bad);
  r[20] ^= 0x10;
  dev.write(r.data(), r.size());
  stream(rig, clock, 20, 40);
  // 150 ms of silence: the device's watchdog trips, the host then carries on.
  clock.advance_us(150000);
  stream(rig, clock, 40, 60);
  const std::string text = rig.text.str();
  EXPECT_EQ(count(text, "reports 1 new CRC error (1 since power-up)"), 1) << text;
  EXPECT_EQ(count(text, "1 new watchdog trip (1 since power-up)"), 1) << text;
  EXPECT_EQ(count(text, " reports "), 2) << text;  // nothing said while the counters stand still
}

TEST(HidReconnect, UnusedChannelsAreSentAsNoChange) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 250));
  rig::BoardConfig b = small_head();
  b.servos[1].channel = 3;  // channels 0, 3, 2: channel 1 is not this board's
  // Someone else's pulse on channel 1 before mien starts.
  dev.open("/dev/hidraw-emulated0");
  hidp::OutputFragment other;
  other.flags = hidp::kFlagArm | hidp::kFlagLast;
  other.first_channel = 1;
  other.count = 1;
  other.values[0] = 1600 * 4;
  const hidp::Report r = hidp::encode_output(other);
  dev.write(r.data(), r.size());
  dev.close();
  HostRig rig(b, dev, clock);
  stream(rig, clock, 0, 50);
  EXPECT_TRUE(rig.writer.finish(50, 100));
  const auto frames = dev.frames();
  ASSERT_GT(frames.size(), 3u);
  EXPECT_EQ(dev.channels()[1], 1600 * 4);  // untouched by every frame and by the failsafe
  EXPECT_EQ(rig::failsafe_table(b.servos)[1], hidp::kFailsafeHold);
}

TEST(HidReconnect, ATransientIoErrorDropsTheFrameAndKeepsTheDeviceOpen) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 250));
  HostRig rig(small_head(), dev, clock);
  stream(rig, clock, 0, 4);  // every servo moving at full speed by then
  hal::HidEmulatorFaults f;
  f.transient_write_errors = 3;
  dev.set_faults(f);
  stream(rig, clock, 4, 30);
  const std::string text = rig.text.str();
  EXPECT_EQ(count(text, "failed (I/O error) but the device is still there: frame dropped, retrying"), 1) << text;
  EXPECT_EQ(count(text, "work again after 3 failed; the device stayed open"), 1) << text;
  EXPECT_EQ(text.find("lost"), std::string::npos) << text;
  EXPECT_EQ(dev.opens(), 1);
  EXPECT_EQ(rig.link.reconnects(), 0u);
  EXPECT_EQ(rig.link.transient_errors(), 3u);
  EXPECT_EQ(rig.link.frames_sent(), 27u);
  // The device saw a gap (three frames never arrived): sequence errors, said.
  EXPECT_NE(text.find("1 new sequence error"), std::string::npos) << text;
  // No catch-up jump: after the dropped frames each servo moves one tick's
  // maximum (40 µs = 160 qus) from where the device last put it.
  const auto frames = armed_frames(dev);
  for (std::size_t i = 1; i < frames.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c)
      EXPECT_LE(std::abs(frames[i].values[c] - frames[i - 1].values[c]), 160) << "jump at " << i << " ch " << c;
}

TEST(HidReconnect, ALongStreakOfTransientErrorsCountsAsLost) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 250));
  HostRig rig(small_head(), dev, clock);
  stream(rig, clock, 0, 10);
  hal::HidEmulatorFaults f;
  f.transient_write_errors = 1000;
  dev.set_faults(f);
  stream(rig, clock, 10, 40);
  EXPECT_NE(rig.text.str().find("lost (25 writes failed in a row)"), std::string::npos) << rig.text.str();
}

TEST(HidapiErrors, AGoneNodeOrENODEVIsADisconnectAnythingElseTransient) {
  EXPECT_EQ(hal::classify_hid_failure(ENODEV, true), hal::HidError::disconnected);
  EXPECT_EQ(hal::classify_hid_failure(ESHUTDOWN, true), hal::HidError::disconnected);
  EXPECT_EQ(hal::classify_hid_failure(EIO, true), hal::HidError::io);
  EXPECT_EQ(hal::classify_hid_failure(EAGAIN, true), hal::HidError::io);
  EXPECT_EQ(hal::classify_hid_failure(ETIMEDOUT, true), hal::HidError::io);
  EXPECT_EQ(hal::classify_hid_failure(EIO, false), hal::HidError::disconnected);
  EXPECT_EQ(hal::classify_hid_failure(0, false), hal::HidError::disconnected);
  EXPECT_EQ(hal::classify_hid_failure(EACCES, true), hal::HidError::permission_denied);
}

}  // namespace
}  // namespace mien::test
