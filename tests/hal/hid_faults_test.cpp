// Every HID fault, each with its one-line message and the engine kept
// running: device absent, permission denied, unplug mid-stream (reconnect,
// re-read the device info, re-arm without a jump), write stall (frames
// dropped, never queued, counted), version mismatch, and the failsafe at
// Ctrl-C / end of stream.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "hid_test_support.hpp"
#include "mien/hal/steady_clock.hpp"

namespace mien::test {
namespace {

int count_lines(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

TEST(HidFaults, AbsentDeviceWaitsListsWhatWasSeenAndKeepsRunning) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info());
  hal::HidEmulatorFaults f;
  f.absent = true;
  dev.set_faults(f);
  HostRig rig(small_head(), dev, clock);
  for (Tick t = 0; t < 100; ++t) {
    ASSERT_TRUE(rig.out.write(frame_at(t, Param::masseter, 0.5)));  // the engine keeps going
    clock.advance_us(20000);
  }
  EXPECT_EQ(count_lines(rig.text.str(), "mien: waiting for HID device 1209:0001 (seen: none)"), 1);  // once, not per scan
  EXPECT_EQ(rig.link.frames_sent(), 0u);
  EXPECT_EQ(rig.link.frames_dropped_disconnected(), 100u);
  // It appears: found at the next scan (every 500 ms), no restart needed.
  f.absent = false;
  dev.set_faults(f);
  for (Tick t = 100; t < 130; ++t) {
    ASSERT_TRUE(rig.out.write(frame_at(t, Param::masseter, 0.5)));
    clock.advance_us(20000);
  }
  EXPECT_GT(rig.link.frames_sent(), 0u);
  EXPECT_NE(rig.text.str().find("connected (protocol 1.0, 16 channels, watchdog 250 ms)"), std::string::npos);
}

TEST(HidFaults, RequireHardwareIsFatalWhenAbsent) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info());
  hal::HidEmulatorFaults f;
  f.absent = true;
  dev.set_faults(f);
  HostRig rig(small_head(), dev, clock, true);
  EXPECT_FALSE(rig.link.ensure_connected());
  EXPECT_TRUE(rig.link.fatal());
  EXPECT_FALSE(rig.out.write(frame_at(0, Param::masseter, 0.5)));
  EXPECT_EQ(rig.text.str(), "mien: error: no HID device 1209:0001 found (seen: none)\n");
}

TEST(HidFaults, PermissionDeniedNamesTheNodeAndTheUdevRule) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(), "/dev/hidraw7");
  hal::HidEmulatorFaults f;
  f.open_permission_denied = true;
  dev.set_faults(f);
  HostRig rig(small_head(), dev, clock);
  for (Tick t = 0; t < 60; ++t) {
    ASSERT_TRUE(rig.out.write(frame_at(t, Param::masseter, 0.5)));
    clock.advance_us(20000);
  }
  const std::string text = rig.text.str();
  EXPECT_EQ(count_lines(text, "\n"), 1) << text;  // one line, however often it retried
  EXPECT_NE(text.find("mien: cannot open /dev/hidraw7: permission denied"), std::string::npos);
  EXPECT_NE(text.find("KERNEL==\"hidraw*\", ATTRS{idVendor}==\"1209\", ATTRS{idProduct}==\"0001\", MODE=\"0660\", "
                      "GROUP=\"plugdev\""),
            std::string::npos);
  EXPECT_EQ(dev.opens(), 0);
}

TEST(HidFaults, UnplugMidStreamReconnectsAndReArmsWithoutAJump) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(16, 100));
  hal::HidEmulatorFaults f;
  f.unplug_after_frames = 40;        // ENODEV on the write after 40 frames (the jaw wide open by then)
  f.replug_after_enumerations = 3;   // back 1.5 s later
  dev.set_faults(f);
  HostRig rig(small_head(), dev, clock);
  for (Tick t = 0; t < 250; ++t) {
    ASSERT_TRUE(rig.out.write(frame_at(t, Param::masseter, 1.0)));
    clock.advance_us(20000);
  }
  const std::string text = rig.text.str();
  EXPECT_NE(text.find("lost (device disconnected) after 39 frames; reconnecting"), std::string::npos) << text;
  EXPECT_NE(text.find("reconnected (protocol 1.0, 16 channels, watchdog 100 ms); re-armed from the failsafe position"),
            std::string::npos)
      << text;
  EXPECT_EQ(dev.opens(), 2);
  EXPECT_EQ(dev.feature_reads(), 2);  // the device info read again after the replug
  EXPECT_EQ(rig.link.reconnects(), 1u);
  // Every applied frame, across the replug, moves the jaw at most one
  // tick's maximum speed (40 µs = 160 qus) from where it was; after the
  // replug it starts from the failsafe (neutral) position, not from the
  // open jaw the engine still asks for.
  const auto frames = dev.frames();
  std::uint16_t prev = 1300 * 4;
  bool saw_rearm = false;
  for (const auto& fr : frames) {
    if ((fr.flags & hal::hidp::kFlagFailsafe) != 0) {
      if (&fr != &frames.front()) saw_rearm = true;
      prev = fr.values[0] == 0 ? prev : fr.values[0];
      continue;
    }
    const int step = std::abs(static_cast<int>(fr.values[0]) - static_cast<int>(prev));
    EXPECT_LE(step, 160) << "jump at tick " << fr.tick;
    prev = fr.values[0];
  }
  EXPECT_TRUE(saw_rearm);
  EXPECT_EQ(frames.back().values[0], 1700 * 4);  // and it gets back to where the engine is
}

TEST(HidFaults, WriteStallDropsFramesNeverQueues) {
  hal::SteadyClock clock;
  hal::HidEmulator dev(clock, emulated_info());
  rig::BoardConfig b = small_head();
  std::ostringstream text;
  rig::LinkLog log(text);
  rig::HidLink link(dev, clock, HostRig::options(b, false), rig::failsafe_table(b.servos), log);
  ASSERT_TRUE(link.ensure_connected());
  rig::HidWriter writer(link, log, true);
  rig::ServoOutput out(b, link, writer);
  ASSERT_TRUE(out.write(frame_at(0, Param::masseter, 0.0)));
  // The failsafe table at connect and frame 0 written before the stall begins.
  // Waits for the writer thread's state, bounded (20 s) only so that a bug fails instead of hanging.
  for (int i = 0; i < 20000 && dev.reports_received() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(dev.reports_received(), 2u);
  hal::HidEmulatorFaults f;
  f.block_writes = true;
  dev.set_faults(f);
  ASSERT_TRUE(out.write(frame_at(1, Param::masseter, 0.0)));  // the writer takes it and blocks
  for (int i = 0; i < 20000 && dev.blocked_writers() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(dev.blocked_writers(), 1);
  // submit never blocks on the stalled write: all 50 return while the write
  // is still stuck (a blocking submit would never return before
  // release_writes below), and what they did not keep is counted as dropped.
  for (Tick t = 2; t < 52; ++t) ASSERT_TRUE(out.write(frame_at(t, Param::masseter, 0.0)));
  EXPECT_EQ(dev.blocked_writers(), 1);       // still the one stalled write: nothing else reached the device
  EXPECT_EQ(writer.dropped_stalled(), 49u);  // 50 submitted while stuck: one kept in the slot
  const std::size_t before = dev.reports_received();
  dev.release_writes();
  EXPECT_TRUE(writer.finish(99, 2000));
  // After the stall: the stuck frame, the one kept frame, the failsafe. Nothing queued.
  EXPECT_EQ(dev.reports_received() - before, 3u);
  const std::string t = text.str();
  EXPECT_EQ(count_lines(t, "mien: HID write stalled; dropping frames (never queued)"), 1) << t;
  EXPECT_NE(t.find("mien: HID write resumed after dropping 49 frames (49 in all)"), std::string::npos) << t;
  EXPECT_EQ(dev.status().state, hal::hidp::DeviceState::failsafe);
}

TEST(HidFaults, MajorVersionMismatchIsRefused) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info());
  hal::HidEmulatorFaults f;
  f.feature_major = 2;
  dev.set_faults(f);
  HostRig rig(small_head(), dev, clock);
  EXPECT_FALSE(rig.link.ensure_connected());
  EXPECT_TRUE(rig.link.fatal());
  EXPECT_NE(rig.text.str().find("speaks mien HID protocol 2.0, this mien speaks 1.x: refused"), std::string::npos);
  EXPECT_EQ(dev.reports_received(), 0u);  // nothing sent to it
}

TEST(HidFaults, TooFewChannelsIsRefused) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info(2));
  HostRig rig(small_head(), dev, clock);
  EXPECT_FALSE(rig.link.ensure_connected());
  EXPECT_NE(rig.text.str().find("has 2 channels, the board uses 3: refused"), std::string::npos);
}

TEST(HidFaults, StopSendsTheFailsafe) {
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info());
  HostRig rig(small_head(), dev, clock);
  for (Tick t = 0; t < 30; ++t) {
    Frame fr = frame_at(t, Param::masseter, 1.0);
    fr.value[index(Param::head_yaw)] = kOne;
    fr.value[index(Param::orbicularis_oculi_palpebralis_l)] = kOne;
    ASSERT_TRUE(rig.out.write(fr));
    clock.advance_us(20000);
  }
  const auto held = dev.channels()[1];
  EXPECT_TRUE(rig.writer.finish(30, 100));  // what Ctrl-C and the end of a stream do
  EXPECT_EQ(dev.status().state, hal::hidp::DeviceState::failsafe);
  const auto ch = dev.channels();
  EXPECT_EQ(ch[0], 1300 * 4);  // neutral
  EXPECT_EQ(ch[1], held);      // hold
  EXPECT_EQ(ch[2], 0);         // limp
  EXPECT_FALSE(dev.is_open());
}

}  // namespace
}  // namespace mien::test
