// The Maestro compact protocol: the host encoder's bytes against the
// user's guide's example, and the Maestro model (written from the guide)
// decoding them, answering Get Errors and refusing bad packets; then the
// same bytes through the in-memory port and a real pseudo-terminal.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mien/hal/capture.hpp"
#include "mien/hal/fake_serial_ports.hpp"
#include "mien/hal/libserialport_port.hpp"
#include "mien/hal/maestro_model.hpp"
#include "mien/hal/maestro_protocol.hpp"
#include "mien/hal/serial_errno.hpp"
#include "memory_file.hpp"

namespace mien::test {
namespace {

namespace mp = hal::maestro_protocol;

void feed(hal::MaestroModel& m, std::vector<std::uint8_t> bytes) { m.receive(bytes.data(), bytes.size()); }

TEST(Maestro, SetTargetChannel2At1500usIsTheGuidesBytes) {
  const auto c = mp::set_target(2, 1500 * 4);
  EXPECT_EQ(c, (mp::Command4{0x84, 0x02, 0x70, 0x2E}));
  hal::MaestroModel m(12);
  m.receive(c.data(), c.size());
  EXPECT_EQ(m.channel(2).target, 6000);
  EXPECT_EQ(m.packets(), 1u);
  EXPECT_EQ(m.invalid_packets(), 0u);
}

TEST(Maestro, SpeedAccelerationAndMultipleTargets) {
  hal::MaestroModel m(18);
  const auto s = mp::set_speed(5, 140);
  const auto a = mp::set_acceleration(5, 3);
  m.receive(s.data(), s.size());
  m.receive(a.data(), a.size());
  EXPECT_EQ(m.channel(5).speed, 140);
  EXPECT_EQ(m.channel(5).acceleration, 3);
  const std::uint16_t targets[3] = {4000, 6000, 7999};
  std::uint8_t buf[16];
  const std::size_t n = mp::set_multiple_targets(3, targets, 3, buf, sizeof buf);
  ASSERT_EQ(n, 9u);
  EXPECT_EQ(buf[0], 0x9F);
  EXPECT_EQ(buf[1], 3);
  EXPECT_EQ(buf[2], 3);
  m.receive(buf, n);
  EXPECT_EQ(m.channel(3).target, 4000);
  EXPECT_EQ(m.channel(4).target, 6000);
  EXPECT_EQ(m.channel(5).target, 7999);
  EXPECT_EQ(m.invalid_packets(), 0u);
}

TEST(Maestro, TargetsAreClampedToTheChannelsOwnRangeAndZeroStopsPulses) {
  hal::MaestroModel m(6);
  feed(m, {0x84, 0x00, 0x00, 0x7F});  // 16256 qus: past max
  EXPECT_EQ(m.channel(0).target, 8000);
  feed(m, {0x84, 0x00, 0x10, 0x00});  // 16 qus: below min
  EXPECT_EQ(m.channel(0).target, 3968);
  feed(m, {0x84, 0x00, 0x00, 0x00});
  EXPECT_EQ(m.channel(0).target, 0);
}

TEST(Maestro, GetErrorsAnswersTwoBytesLowFirstAndClears) {
  hal::MaestroModel m(6);
  feed(m, {0x05});                    // a data byte without a command
  feed(m, {0x84, 0x01, 0x70, 0xA1});  // Set Target cut short by Get Errors
  std::uint8_t answer[4] = {};
  ASSERT_EQ(m.transmit(answer, sizeof answer), 2u);
  EXPECT_EQ(answer[0], hal::maestro::kErrSerialProtocol);
  EXPECT_EQ(answer[1], 0);
  EXPECT_EQ(m.invalid_packets(), 2u);
  feed(m, {0xA1});
  ASSERT_EQ(m.transmit(answer, sizeof answer), 2u);
  EXPECT_EQ(answer[0], 0);  // read once, cleared
  EXPECT_EQ(mp::error_bits_text(0x0030), "serial protocol, serial timeout");
  EXPECT_EQ(mp::error_bits_text(0), "none");
}

TEST(Maestro, RejectsAndCountsEveryKindOfBadPacket) {
  hal::MaestroModel micro(6);
  feed(micro, {0x84, 0x06, 0x70, 0x2E});        // channel 6 on a 6-channel Micro
  feed(micro, {0x9F, 0x01, 0x00, 0x70, 0x2E});  // Set Multiple Targets: Mini only (0x9F refused, 4 stray data bytes)
  feed(micro, {0xC3});                          // no such command
  EXPECT_EQ(micro.invalid_packets(), 7u);
  EXPECT_EQ(micro.packets(), 0u);
  EXPECT_EQ(micro.channel(0).target, 0);
  hal::MaestroModel mini(12);
  feed(mini, {0x9F, 0x02, 0x0B, 0x70, 0x2E, 0x70, 0x2E});  // channels 11 and 12 of 12
  EXPECT_EQ(mini.invalid_packets(), 1u);
  EXPECT_EQ(mini.channel(11).target, 0);
  EXPECT_NE(mini.errors() & hal::maestro::kErrSerialProtocol, 0);
}

TEST(Maestro, PololuProtocolForAnotherDeviceIsParsedNotApplied) {
  hal::MaestroModel m(6, 12);
  feed(m, {0xAA, 0x0B, 0x04, 0x00, 0x70, 0x2E});  // device 11
  EXPECT_EQ(m.channel(0).target, 0);
  feed(m, {0xAA, 0x0C, 0x04, 0x00, 0x70, 0x2E});  // device 12: this one
  EXPECT_EQ(m.channel(0).target, 6000);
  EXPECT_EQ(m.invalid_packets(), 0u);
}

TEST(Maestro, SerialTimeoutSendsChannelsHome) {
  hal::MaestroModel m(6);
  m.channel(0).home = hal::MaestroHome::go_to;
  m.channel(0).home_target = 5000;
  m.channel(1).home = hal::MaestroHome::ignore;
  m.set_serial_timeout_ms(250);
  feed(m, {0x84, 0x00, 0x70, 0x2E, 0x84, 0x01, 0x70, 0x2E, 0x84, 0x02, 0x70, 0x2E});
  m.advance_ms(249);
  EXPECT_EQ(m.channel(0).target, 6000);
  m.advance_ms(1);
  EXPECT_EQ(m.channel(0).target, 5000);  // go to
  EXPECT_EQ(m.channel(1).target, 6000);  // ignore
  EXPECT_EQ(m.channel(2).target, 0);     // off
  EXPECT_NE(m.errors() & hal::maestro::kErrSerialTimeout, 0);
}

TEST(MemorySerialPort, TellsARemovedPortFromATransientError) {
  hal::MaestroModel m(6);
  hal::MemorySerialPort port(m);
  EXPECT_EQ(port.open("/dev/ttyACM1", 115200), hal::SerialError::absent);
  ASSERT_EQ(port.open("/dev/ttyACM0", 115200), hal::SerialError::none);
  hal::MemorySerialFaults f;
  f.transient_writes = 1;
  f.remove_after_bytes = 6;
  port.set_faults(f);
  const auto c = mp::set_target(0, 6000);
  EXPECT_EQ(port.write(c.data(), c.size(), 100).error, hal::SerialError::transient);
  EXPECT_TRUE(port.write(c.data(), c.size(), 100).ok());
  const hal::SerialResult r = port.write(c.data(), c.size(), 100);
  EXPECT_EQ(r.error, hal::SerialError::absent);
  EXPECT_EQ(r.bytes, 2u);
  EXPECT_EQ(port.written().size(), 6u);
  EXPECT_EQ(port.open("/dev/ttyACM0", 115200), hal::SerialError::absent);
  port.reinsert();
  EXPECT_EQ(port.open("/dev/ttyACM0", 115200), hal::SerialError::none);
}

TEST(PtySerialPort, CarriesTheProtocolRawAndAnswersGetErrors) {
  hal::MaestroModel m(12);
  hal::PtySerialPort port(m);
  ASSERT_TRUE(port.created());
  m.channel(10).min = m.channel(11).min = 0;  // the odd targets below are not clamped
  ASSERT_EQ(port.open(port.device_path().c_str(), 115200), hal::SerialError::none);
  EXPECT_TRUE(port.line_is_raw_8n1());
  // Targets whose bytes a cooked tty would mangle: 0x0D (CR→LF), 0x0A, 0x11/0x13 (XON/XOFF).
  const std::vector<std::uint8_t> bytes = {0x84, 0x0A, 0x0D, 0x11, 0x84, 0x0B, 0x13, 0x0A, 0x3F};
  ASSERT_TRUE(port.write(bytes.data(), bytes.size(), 1000).ok());
  EXPECT_EQ(m.channel(10).target, 0x0D | (0x11 << 7));
  EXPECT_EQ(m.channel(11).target, 0x13 | (0x0A << 7));
  EXPECT_EQ(m.invalid_packets(), 1u);  // the stray 0x3F
  const std::uint8_t get_errors = mp::kGetErrors;
  ASSERT_TRUE(port.write(&get_errors, 1, 1000).ok());
  std::uint8_t answer[2] = {};
  const hal::SerialResult r = port.read(answer, 2, 1000);
  ASSERT_TRUE(r.ok()) << hal::serial_error_name(r.error);
  EXPECT_EQ(answer[0], hal::maestro::kErrSerialProtocol);
  EXPECT_EQ(answer[1], 0);
}

TEST(PtySerialPort, SilenceIsATimeoutAndAHangUpIsARemovedPort) {
  hal::MaestroModel m(6);
  hal::PtySerialPort port(m);
  ASSERT_EQ(port.open(port.device_path().c_str(), 115200), hal::SerialError::none);
  std::uint8_t b = 0;
  EXPECT_EQ(port.read(&b, 1, 10).error, hal::SerialError::timeout);  // still there: try again later
  const std::string path = port.device_path();
  port.hang_up();  // what unplugging a CDC-ACM Maestro does to its tty
  const auto c = mp::set_target(0, 6000);
  EXPECT_EQ(port.write(c.data(), c.size(), 100).error, hal::SerialError::absent);
  EXPECT_EQ(port.read(&b, 1, 10).error, hal::SerialError::absent);
  port.close();
  EXPECT_EQ(port.open(path.c_str(), 115200), hal::SerialError::absent);
}

TEST(SerialErrno, VerdictsDependOnWhetherTheNodeIsStillThere) {
  EXPECT_EQ(hal::serial_error_from_errno(EIO, true), hal::SerialError::transient);
  EXPECT_EQ(hal::serial_error_from_errno(EIO, false), hal::SerialError::absent);
  EXPECT_EQ(hal::serial_error_from_errno(ENODEV, true), hal::SerialError::absent);
  EXPECT_EQ(hal::serial_error_from_errno(EACCES, true), hal::SerialError::permission_denied);
  EXPECT_EQ(hal::serial_error_from_errno(EBUSY, true), hal::SerialError::busy);
}

TEST(SerialCapturePort, HoldsExactlyTheBytesWrittenAndAnswersNoErrors) {
  MemoryFile out;
  ASSERT_NE(out.get(), nullptr);
  {
    hal::SerialCapturePort port(out.get());
    ASSERT_EQ(port.open("/dev/ttyACM0", 115200), hal::SerialError::none);
    const auto c = mp::set_target(2, 6000);
    ASSERT_TRUE(port.write(c.data(), c.size(), 100).ok());
    std::uint8_t answer[2] = {0xFF, 0xFF};
    EXPECT_TRUE(port.read(answer, 2, 100).ok());
    EXPECT_EQ(answer[0] | answer[1], 0);
  }
  EXPECT_EQ(out.text(), std::string("\x84\x02\x70\x2E", 4));
}

TEST(LibserialportPort, AMissingNodeAndANonSerialNodeAreAbsent) {
  hal::LibserialportPort port;
  EXPECT_EQ(port.open("/dev/ttyACM-not-here", 115200), hal::SerialError::absent);
  EXPECT_EQ(port.open("/dev/null", 115200), hal::SerialError::absent);  // no /sys/class/tty entry
  EXPECT_FALSE(port.is_open());
  std::uint8_t b = 0;
  EXPECT_EQ(port.write(&b, 1, 10).error, hal::SerialError::absent);
}

}  // namespace
}  // namespace mien::test
