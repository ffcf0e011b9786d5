// The device side of HID v1 on its own: clamping to the device's limits,
// frames from fragments, the failsafe table and the watchdog, the input
// report's rate and state-change reports, a flipped bit, and the report
// descriptor a USB stack publishes.
#include <gtest/gtest.h>

#include <vector>

#include "mien/hid_device/device_core.hpp"
#include "mien/hid_device/usb_descriptor.hpp"

namespace mien::test {
namespace {

namespace hidp = hal::hidp;
using hid_device::DeviceCore;

hidp::Report frame(std::uint8_t flags, std::uint16_t seq, std::vector<std::uint16_t> values, std::uint8_t first = 0) {
  hidp::OutputFragment f;
  f.flags = flags;
  f.sequence = seq;
  f.first_channel = first;
  f.count = static_cast<std::uint8_t>(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) f.values[i] = values[i];
  return hidp::encode_output(f);
}

constexpr std::uint8_t kArmed = hidp::kFlagArm | hidp::kFlagLast;
constexpr std::uint8_t kFailsafe = hidp::kFlagFailsafe | hidp::kFlagLast;

template <std::size_t N>
hid_device::Outcome send(DeviceCore<N>& d, const hidp::Report& r, std::uint32_t now_us) {
  return d.on_output_report(r.data(), r.size(), now_us);
}

TEST(HidDeviceCore, ClampsWhateverItIsSentToItsOwnLimits) {
  DeviceCore<4> d;
  d.set_limits(1, {1300 * 4, 1600 * 4});
  EXPECT_EQ(send(d, frame(kArmed, 1, {100, 9000, 0xFFFE, 0}), 0).verdict, hid_device::Verdict::frame_applied);
  EXPECT_EQ(d.output(0), 500 * 4);   // the default range: 500–2500 µs
  EXPECT_EQ(d.output(1), 1600 * 4);  // this channel's own maximum
  EXPECT_EQ(d.output(2), 2500 * 4);
  EXPECT_EQ(d.output(3), 0);         // no pulse stays no pulse
  EXPECT_EQ(d.status().state, hidp::DeviceState::armed);
}

TEST(HidDeviceCore, NoChangeLeavesAChannelAsItIsUnclamped) {
  DeviceCore<3> d;
  send(d, frame(kArmed, 1, {6000, 7000, 0}), 0);
  // 0xFFFF in an armed frame: channel 1 keeps 7000, channel 2 keeps no pulse.
  EXPECT_EQ(send(d, frame(kArmed, 2, {6400, hidp::kNoChange, hidp::kNoChange}), 0).verdict,
            hid_device::Verdict::frame_applied);
  EXPECT_EQ(d.output(0), 6400);
  EXPECT_EQ(d.output(1), 7000);
  EXPECT_EQ(d.output(2), 0);  // not clamped up to 2500 µs
  // And a pulse once more: applied again.
  send(d, frame(kArmed, 3, {6400, 6800, 6000}), 0);
  EXPECT_EQ(d.output(1), 6800);
  EXPECT_EQ(d.output(2), 6000);
}

TEST(HidDeviceCore, PowerUpForgetsEverything) {
  DeviceCore<2> d;
  send(d, frame(kFailsafe, 1, {6000, hidp::kFailsafeHold}), 0);
  send(d, frame(kArmed, 2, {6400, 6400}), 1000);
  d.power_up(2000);
  EXPECT_EQ(d.status().state, hidp::DeviceState::disarmed);
  EXPECT_EQ(d.status().frames_applied, 0);
  EXPECT_EQ(d.output(0), 0);
  EXPECT_EQ(d.failsafe_entry(1), hidp::kFailsafeLimp);
}

TEST(HidDeviceCore, AppliesAFrameOnlyWhenItsLastFragmentArrives) {
  DeviceCore<40> d;
  std::vector<std::uint16_t> first(24, 6000), second(16, 7000);
  EXPECT_EQ(send(d, frame(hidp::kFlagArm, 9, first), 0).verdict, hid_device::Verdict::fragment_stored);
  EXPECT_EQ(d.output(0), 0);
  EXPECT_EQ(send(d, frame(kArmed, 9, second, 24), 0).verdict, hid_device::Verdict::frame_applied);
  EXPECT_EQ(d.output(23), 6000);
  EXPECT_EQ(d.output(39), 7000);
  EXPECT_EQ(d.status().frames_applied, 1);
  // Past its channels: refused.
  EXPECT_EQ(send(d, frame(kArmed, 10, {6000}, 40), 0).verdict, hid_device::Verdict::refused);
}

TEST(HidDeviceCore, WatchdogAppliesTheFailsafeTableAfterWatchdogMsOfSilence) {
  hid_device::DeviceSettings s;
  s.watchdog_ms = 100;
  DeviceCore<3> d(s);
  send(d, frame(kFailsafe, 1, {6000, hidp::kFailsafeHold, hidp::kFailsafeLimp}), 0);
  EXPECT_EQ(d.status().state, hidp::DeviceState::failsafe);
  send(d, frame(kArmed, 2, {7000, 7000, 7000}), 20000);
  d.poll(120000);  // exactly 100 ms after the last frame: not yet
  EXPECT_EQ(d.status().state, hidp::DeviceState::armed);
  hidp::Report r;
  EXPECT_TRUE(d.next_input_report(r, 120000));
  EXPECT_FALSE(d.next_input_report(r, 120000));  // nothing new: the next one in 100 ms
  d.poll(120001);
  EXPECT_EQ(d.status().state, hidp::DeviceState::failsafe);
  EXPECT_TRUE(d.next_input_report(r, 120001));  // the trip is reported at once
  EXPECT_EQ(d.status().watchdog_trips, 1);
  EXPECT_EQ(d.output(0), 6000);  // go to
  EXPECT_EQ(d.output(1), 7000);  // hold
  EXPECT_EQ(d.output(2), 0);     // limp
  d.poll(500000);
  EXPECT_EQ(d.status().watchdog_trips, 1);  // one trip, not one per poll
}

TEST(HidDeviceCore, WatchdogIsWrapSafe) {
  hid_device::DeviceSettings s;
  s.watchdog_ms = 100;
  DeviceCore<1> d(s);
  send(d, frame(kArmed, 1, {6000}), 0xFFFF0000u);
  d.poll(0x00000100u);  // 65.8 ms later, across the wrap
  EXPECT_EQ(d.status().state, hidp::DeviceState::armed);
  d.poll(0x00010000u);  // 131 ms later
  EXPECT_EQ(d.status().state, hidp::DeviceState::failsafe);
}

TEST(HidDeviceCore, InputReportTenTimesASecondAndOnEveryStateChange) {
  hid_device::DeviceSettings settings;
  settings.watchdog_ms = 0;  // no trip in this second: only the frame changes the state
  DeviceCore<2> d(settings);
  hidp::Report r;
  int periodic = 0, changes = 0;
  EXPECT_TRUE(d.next_input_report(r, 0));  // power-up: at once
  for (std::uint32_t t = 1000; t <= 1000000; t += 1000) {
    if (t == 505000) {
      EXPECT_EQ(send(d, frame(kArmed, 1, {6000, 6000}), t).verdict, hid_device::Verdict::frame_applied);
    }
    if (d.next_input_report(r, t)) (t == 505000 ? changes : periodic) += 1;
  }
  // Every 100 ms: at 100..500 ms, then 100 ms after the change report at
  // 505 ms (605..905 ms): nine in this second.
  EXPECT_EQ(periodic, 9);
  EXPECT_EQ(changes, 1);
  hidp::InputStatus s;
  ASSERT_EQ(hidp::decode_input(r.data(), r.size(), s), hidp::DecodeError::none);
  EXPECT_EQ(s.state, hidp::DeviceState::armed);
}

TEST(HidDeviceCore, OneFlippedBitIsOneCrcError) {
  DeviceCore<2> d;
  hidp::Report r = frame(kArmed, 1, {6000, 6000});
  r[12] ^= 0x10;
  EXPECT_EQ(send(d, r, 0).error, hidp::DecodeError::bad_crc);
  EXPECT_EQ(d.status().crc_errors, 1);
  EXPECT_EQ(d.refused_reports(), 1u);
  EXPECT_EQ(d.output(0), 0);
}

TEST(HidDeviceCore, RepeatsAreCountedAndNotAppliedAgain) {
  DeviceCore<1> d;
  send(d, frame(kArmed, 7, {6000}), 0);
  EXPECT_EQ(send(d, frame(kArmed, 7, {7000}), 0).verdict, hid_device::Verdict::repeat_dropped);
  EXPECT_EQ(d.output(0), 6000);
  send(d, frame(kArmed, 9, {7000}), 0);  // a gap: counted, applied
  EXPECT_EQ(d.output(0), 7000);
  EXPECT_EQ(d.status().sequence_errors, 2);
  d.on_bus_reset();  // a new host session starts its own sequence
  send(d, frame(kArmed, 0, {6500}), 0);
  EXPECT_EQ(d.status().sequence_errors, 2);
}

TEST(HidDeviceCore, FeatureReportNamesChannelsAndWatchdog) {
  hid_device::DeviceSettings s;
  s.watchdog_ms = 150;
  DeviceCore<24> d(s, 16);
  const hidp::Report r = d.feature_report();
  hidp::DeviceInfo info;
  ASSERT_EQ(hidp::decode_feature(r.data(), r.size(), info), hidp::DecodeError::none);
  EXPECT_EQ(info.channels, 16);
  EXPECT_EQ(info.watchdog_ms, 150);
  EXPECT_EQ(info.major, 1);
}

// Walks the descriptor's short items (HID 1.11 §6.2.2.2): prefix byte =
// tag (4 bits) | type (2) | size (2, where 3 means 4 bytes).
TEST(HidDeviceDescriptor, VendorPageAndThree63ByteReportsWithTheirIds) {
  const auto& d = hid_device::kReportDescriptor;
  std::uint32_t usage_page = 0, report_size = 0, report_count = 0, report_id = 0;
  struct Main {
    std::uint8_t kind;  // 0x8 input, 0x9 output, 0xB feature
    std::uint32_t id, bits;
  };
  std::vector<Main> mains;
  int depth = 0;
  for (std::size_t i = 0; i < sizeof d;) {
    const std::uint8_t prefix = d[i];
    const std::size_t size = (prefix & 3u) == 3 ? 4 : prefix & 3u;
    ASSERT_LE(i + 1 + size, sizeof d);
    std::uint32_t data = 0;
    for (std::size_t k = 0; k < size; ++k) data |= std::uint32_t{d[i + 1 + k]} << (8 * k);
    const std::uint8_t tag_type = prefix & 0xFCu;
    if (tag_type == 0x04) usage_page = data;
    if (tag_type == 0x74) report_size = data;
    if (tag_type == 0x94) report_count = data;
    if (tag_type == 0x84) report_id = data;
    if (tag_type == 0xA0) ++depth;
    if (tag_type == 0xC0) --depth;
    if (tag_type == 0x80 || tag_type == 0x90 || tag_type == 0xB0)
      mains.push_back({static_cast<std::uint8_t>(tag_type >> 4), report_id, report_size * report_count});
    i += 1 + size;
  }
  EXPECT_EQ(depth, 0);
  EXPECT_EQ(usage_page, 0xFF00u);
  ASSERT_EQ(mains.size(), 3u);
  EXPECT_EQ(mains[0].kind, 0x9);  // output
  EXPECT_EQ(mains[0].id, hidp::kOutputReportId);
  EXPECT_EQ(mains[1].kind, 0x8);  // input
  EXPECT_EQ(mains[1].id, hidp::kInputReportId);
  EXPECT_EQ(mains[2].kind, 0xB);  // feature
  EXPECT_EQ(mains[2].id, hidp::kFeatureReportId);
  for (const Main& m : mains) EXPECT_EQ(m.bits, 8u * (hidp::kReportSize - 1)) << "report " << m.id;
  EXPECT_EQ(hid_device::kDevelopmentVendorId, 0x1209);
  EXPECT_EQ(hid_device::kDevelopmentProductId, 0x0001);
}

}  // namespace
}  // namespace mien::test
