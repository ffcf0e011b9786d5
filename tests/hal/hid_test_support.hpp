// Shared set-up for the HID tests: a small servo board, an emulated device
// and the host link around it.
#pragma once
#include <sstream>
#include <vector>

#include "fake_clock.hpp"
#include "mien/rig/board.hpp"
#include "mien/hal/hid_emulator.hpp"
#include "mien/rig/hid_link.hpp"
#include "mien/rig/hid_writer.hpp"
#include "mien/rig/servo_output.hpp"

namespace mien::test {

// Three servos at 50 Hz: the jaw (masseter), a neck (head_yaw, hold), a lid (limp).
inline rig::BoardConfig small_head() {
  rig::BoardConfig b;
  b.name = "test-head";
  b.transport = rig::Transport::hid;
  b.tick_hz = 50;
  b.hid.vendor_id = 0x1209;
  b.hid.product_id = 0x0001;
  rig::Servo jaw;
  jaw.name = "jaw";
  jaw.channel = 0;
  jaw.pulse_min_us = 1300;
  jaw.pulse_max_us = 1700;
  jaw.pulse_neutral_us = 1300;
  jaw.max_speed_us_per_s = 2000;   // 40 µs per 20 ms tick
  jaw.max_accel_us_per_s2 = 50000;  // 20 µs per tick per tick
  jaw.failsafe = rig::Failsafe::neutral;
  jaw.sources = {{index(Param::masseter), kOne}};
  rig::Servo neck = jaw;
  neck.name = "neck";
  neck.channel = 1;
  neck.pulse_min_us = 1000;
  neck.pulse_max_us = 2000;
  neck.pulse_neutral_us = 1500;
  neck.failsafe = rig::Failsafe::hold;
  neck.sources = {{index(Param::head_yaw), kOne}};
  rig::Servo lid = jaw;
  lid.name = "lid";
  lid.channel = 2;
  lid.failsafe = rig::Failsafe::limp;
  lid.sources = {{index(Param::orbicularis_oculi_palpebralis_l), kOne}};
  b.servos = {jaw, neck, lid};
  return b;
}

inline hal::hidp::DeviceInfo emulated_info(std::uint8_t channels = 16, std::uint16_t watchdog_ms = 250) {
  hal::hidp::DeviceInfo info;
  info.channels = channels;
  info.watchdog_ms = watchdog_ms;
  return info;
}

inline Frame frame_at(Tick tick, Param p, double value) {
  Frame f;
  f.tick = tick;
  f.value[index(p)] = static_cast<q14_storage>(value * kOne);
  return f;
}

// The host side wired to an emulator, synchronous (no writer thread).
struct HostRig {
  explicit HostRig(rig::BoardConfig board, hal::HidDevice& device, FakeClock& clock, bool require = false)
      : b(std::move(board)),
        log(text),
        link(device, clock, options(b, require), rig::failsafe_table(b.servos), log),
        writer(link, log, false),
        out(b, link, writer) {}
  static rig::HidLinkOptions options(const rig::BoardConfig& b, bool require) {
    rig::HidLinkOptions o;
    o.vendor_id = b.hid.vendor_id;
    o.product_id = b.hid.product_id;
    o.require_hardware = require;
    o.channels_needed = rig::failsafe_table(b.servos).size();
    return o;
  }
  rig::BoardConfig b;
  std::ostringstream text;
  rig::LinkLog log;
  rig::HidLink link;
  rig::HidWriter writer;
  rig::ServoOutput out;
};

}  // namespace mien::test
