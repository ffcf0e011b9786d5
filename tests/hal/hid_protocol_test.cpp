// The mien HID protocol v1: CRC check value, golden report bytes, and every
// refusal of the decoder (docs/hid-protocol.md).
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "mien/hal/hid_protocol.hpp"
#include "mien/hal/number_text.hpp"

namespace hidp = mien::hal::hidp;

namespace {

// The report's bytes as two lower-case hex digits each, no separators.
std::string hex(const hidp::Report& r) {
  std::string s;
  for (auto b : r) s += mien::hal::to_hex(b, 2).view().substr(2);  // without "0x"
  return s;
}

TEST(HidProtocol, CrcCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(hidp::crc16_ccitt_false(reinterpret_cast<const std::uint8_t*>(check), 9), 0x29B1);
  EXPECT_EQ(hidp::crc16_ccitt_false(nullptr, 0), 0xFFFF);  // init, nothing shifted in
}

TEST(HidProtocol, OutputReportGoldenBytes) {
  hidp::OutputFragment f;
  f.flags = hidp::kFlagArm | hidp::kFlagLast;
  f.sequence = 0x1234;
  f.tick = 100;
  f.first_channel = 0;
  f.count = 2;
  f.values[0] = 6000;  // 1500 µs in 0.25 µs units
  f.values[1] = 5200;  // 1300 µs
  // Computed independently (Python, the same byte layout): CRC 0xEDFE little-endian at 62..63.
  EXPECT_EQ(hex(hidp::encode_output(f)),
            "0101033412640000000002701750140000000000000000000000000000000000"
            "000000000000000000000000000000000000000000000000000000000000feed");
}

TEST(HidProtocol, FeatureAndInputRoundTrip) {
  hidp::DeviceInfo info;
  info.channels = 16;
  info.watchdog_ms = 250;
  const hidp::Report fr = hidp::encode_feature(info);
  EXPECT_EQ(fr[0], 0x10);
  EXPECT_EQ(fr[3], 16);
  EXPECT_EQ(fr[4], 250);
  EXPECT_EQ(fr[5], 0);
  hidp::DeviceInfo back;
  ASSERT_EQ(hidp::decode_feature(fr.data(), fr.size(), back), hidp::DecodeError::none);
  EXPECT_EQ(back.channels, 16);
  EXPECT_EQ(back.watchdog_ms, 250);

  hidp::InputStatus s;
  s.state = hidp::DeviceState::armed;
  s.last_sequence = 513;
  s.crc_errors = 2;
  s.sequence_errors = 3;
  s.watchdog_trips = 4;
  s.frames_applied = 77;
  const hidp::Report ir = hidp::encode_input(s);
  EXPECT_EQ(ir[0], 0x02);
  EXPECT_EQ(ir[2], 1);  // 513 = 0x0201, little-endian
  EXPECT_EQ(ir[3], 2);
  hidp::InputStatus t;
  ASSERT_EQ(hidp::decode_input(ir.data(), ir.size(), t), hidp::DecodeError::none);
  EXPECT_EQ(t.last_sequence, 513);
  EXPECT_EQ(t.watchdog_trips, 4);
  EXPECT_EQ(t.state, hidp::DeviceState::armed);
}

TEST(HidProtocol, MajorVersionMismatchRefused) {
  hidp::DeviceInfo info;
  info.major = 2;
  info.channels = 8;
  const hidp::Report fr = hidp::encode_feature(info);
  hidp::DeviceInfo back;
  EXPECT_EQ(hidp::decode_feature(fr.data(), fr.size(), back), hidp::DecodeError::unsupported_version);
  EXPECT_EQ(back.major, 2);  // the caller can say which version it refused
}

TEST(HidProtocol, DecoderRefusesEveryMalformedReport) {
  hidp::OutputFragment f;
  f.flags = hidp::kFlagArm | hidp::kFlagLast;
  f.count = 3;
  f.values = {1, 2, 3};
  const hidp::Report good = hidp::encode_output(f);
  hidp::OutputFragment out;
  ASSERT_EQ(hidp::decode_output(good.data(), good.size(), out), hidp::DecodeError::none);
  EXPECT_EQ(out.count, 3);
  EXPECT_EQ(out.values[2], 3);

  const auto resealed = [](hidp::Report r) {
    const std::uint16_t c = hidp::crc16_ccitt_false(&r[1], 61);
    r[62] = static_cast<std::uint8_t>(c & 0xFF);
    r[63] = static_cast<std::uint8_t>(c >> 8);
    return r;
  };
  hidp::Report r = good;
  EXPECT_EQ(hidp::decode_output(r.data(), 63, out), hidp::DecodeError::wrong_size);
  r[0] = 0x02;
  EXPECT_EQ(hidp::decode_output(r.data(), r.size(), out), hidp::DecodeError::wrong_report_id);
  r = good;
  r[20] ^= 0x01;  // one bit flipped
  EXPECT_EQ(hidp::decode_output(r.data(), r.size(), out), hidp::DecodeError::bad_crc);
  r = good;
  r[1] = 2;
  EXPECT_EQ(hidp::decode_output(resealed(r).data(), r.size(), out), hidp::DecodeError::unsupported_version);
  r = good;
  r[2] |= 0x80;
  EXPECT_EQ(hidp::decode_output(resealed(r).data(), r.size(), out), hidp::DecodeError::unknown_flags);
  r = good;
  r[10] = 25;
  EXPECT_EQ(hidp::decode_output(resealed(r).data(), r.size(), out), hidp::DecodeError::too_many_values);
  r = good;
  r[9] = 240;
  r[10] = 20;
  EXPECT_EQ(hidp::decode_output(resealed(r).data(), r.size(), out), hidp::DecodeError::channel_overflow);
  r = good;
  r[40] = 7;  // past the three values: padding must be zero
  EXPECT_EQ(hidp::decode_output(resealed(r).data(), r.size(), out), hidp::DecodeError::nonzero_padding);
}

TEST(HidProtocol, FramesSplitIntoFragmentsOf24) {
  std::uint16_t values[40];
  for (std::uint16_t i = 0; i < 40; ++i) values[i] = static_cast<std::uint16_t>(4000 + i);
  hidp::OutputFragment frags[4];
  ASSERT_EQ(hidp::fragment_frame(values, 40, hidp::kFlagArm, 9, 77, frags, 4), 2u);
  EXPECT_EQ(frags[0].first_channel, 0);
  EXPECT_EQ(frags[0].count, 24);
  EXPECT_EQ(frags[0].flags, hidp::kFlagArm);  // not the last
  EXPECT_EQ(frags[1].first_channel, 24);
  EXPECT_EQ(frags[1].count, 16);
  EXPECT_EQ(frags[1].flags, hidp::kFlagArm | hidp::kFlagLast);
  EXPECT_EQ(frags[1].values[15], 4039);
  EXPECT_EQ(frags[0].sequence, frags[1].sequence);
  EXPECT_EQ(hidp::fragment_frame(values, 40, 0, 0, 0, frags, 1), 0u);  // no room
  EXPECT_EQ(hidp::fragment_frame(values, 0, 0, 0, 0, frags, 4), 0u);
}

}  // namespace
