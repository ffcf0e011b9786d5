// Parameters to servo pulses: soft limits, inversion, response curves, and
// the rate and acceleration limiter, tick by tick and on a fake clock
// through the stream's loop (run_paced, the rate converter to the board).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "engine_harness.hpp"
#include "hid_test_support.hpp"
#include "mien/firmware/rate_converter.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/rig/servo_map.hpp"

namespace mien::test {
namespace {

rig::Servo jaw() { return small_head().servos[0]; }

TEST(ServoMap, DriveToPulseNeutralLimitsAndInversion) {
  rig::Servo s = jaw();
  s.pulse_min_us = 1000;
  s.pulse_max_us = 2000;
  s.pulse_neutral_us = 1400;
  EXPECT_EQ(rig::target_pulse_qus(s, 0), 1400 * 4);
  EXPECT_EQ(rig::target_pulse_qus(s, kOne), 2000 * 4);
  EXPECT_EQ(rig::target_pulse_qus(s, -kOne), 1000 * 4);
  EXPECT_EQ(rig::target_pulse_qus(s, kOne / 2), 1700 * 4);   // half of 600 above neutral
  EXPECT_EQ(rig::target_pulse_qus(s, -kOne / 2), 1200 * 4);  // half of 400 below
  s.invert = true;
  EXPECT_EQ(rig::target_pulse_qus(s, kOne), 1000 * 4);
  EXPECT_EQ(rig::target_pulse_qus(s, kOne / 2), 1200 * 4);
  EXPECT_EQ(rig::target_pulse_qus(s, -kOne), 2000 * 4);
}

TEST(ServoMap, SourcesWeightsAndCurves) {
  rig::Servo s = jaw();
  s.sources = {{index(Param::zygomatic_major_l), kOne}, {index(Param::triangularis_l), -kOne}};
  Frame f;
  f.value[index(Param::zygomatic_major_l)] = kOne / 2;
  EXPECT_EQ(rig::servo_drive(s, f), kOne / 2);
  f.value[index(Param::triangularis_l)] = kOne;
  EXPECT_EQ(rig::servo_drive(s, f), -kOne / 2);
  // Weights summing past 1 are clamped: the drive never leaves [-1, 1].
  s.sources = {{index(Param::masseter), 4 * kOne}};
  f.value[index(Param::masseter)] = kOne;
  EXPECT_EQ(rig::servo_drive(s, f), kOne);
  f.value[index(Param::masseter)] = kOne / 2;
  s.sources = {{index(Param::masseter), kOne}};
  s.curve = rig::Curve::ease_in;
  EXPECT_EQ(rig::servo_drive(s, f), kOne / 4);
  s.curve = rig::Curve::ease_out;
  EXPECT_EQ(rig::servo_drive(s, f), kOne * 3 / 4);
  s.curve = rig::Curve::smoothstep;
  EXPECT_EQ(rig::servo_drive(s, f), kOne / 2);
}

TEST(ServoMap, NeverOutsideTheSoftLimitsWhateverTheInput) {
  rig::Servo s = jaw();
  s.sources = {{index(Param::head_yaw), 4 * kOne}, {index(Param::masseter), -4 * kOne}};
  s.max_speed_us_per_s = 1000000;
  s.max_accel_us_per_s2 = 10000000;
  rig::SlewLimiter lim(s, 50);
  std::srand(7);
  for (int i = 0; i < 5000; ++i) {
    Frame f;
    f.value[index(Param::head_yaw)] = static_cast<q14_storage>((std::rand() % (2 * kOne + 1)) - kOne);
    f.value[index(Param::masseter)] = static_cast<q14_storage>(std::rand() % (kOne + 1));
    const std::uint16_t p = lim.step(rig::target_pulse_qus(s, rig::servo_drive(s, f)));
    ASSERT_GE(p, 1300 * 4);
    ASSERT_LE(p, 1700 * 4);
  }
  EXPECT_EQ(lim.step(0), 1300 * 4);        // a target below the limits is clamped
  for (int i = 0; i < 100; ++i) lim.step(0xFFFF);
  EXPECT_EQ(lim.position_qus(), 1700 * 4);  // and above
}

TEST(ServoMap, SlewAndAccelerationLimitsOnEveryTick) {
  rig::Servo s = jaw();  // 2000 µs/s and 50000 µs/s² at 50 Hz: 40 µs/tick, 20 µs/tick²
  rig::SlewLimiter lim(s, 50);
  lim.reset(1300 * 4);
  int prev = 1300 * 4, prev_v = 0, max_v = 0, ticks = 0;
  for (; ticks < 200; ++ticks) {
    const int p = lim.step(1700 * 4);
    const int v = p - prev;
    ASSERT_LE(std::abs(v), 160 + 1) << ticks;              // speed, qus per tick (+1: rounding to qus)
    ASSERT_LE(std::abs(v - prev_v), 80 + 2) << ticks;     // acceleration, qus per tick²
    ASSERT_LE(p, 1700 * 4);                                 // no overshoot
    max_v = std::max(max_v, v);
    prev = p;
    prev_v = v;
    if (p == 1700 * 4 && v == 0) break;
  }
  EXPECT_GE(max_v, 159);  // reached the speed limit on a 400 µs move
  // 400 µs at 40 µs/tick with 2-tick ramps: about 12 ticks, certainly not instant and not 50.
  EXPECT_GT(ticks, 10);
  EXPECT_LT(ticks, 20);
  // Reversing mid-move decelerates first: no instant change of direction.
  lim.reset(1300 * 4);
  for (int i = 0; i < 6; ++i) lim.step(1700 * 4);
  const std::int64_t v_before = lim.velocity_q8();
  lim.step(1300 * 4);
  EXPECT_GT(lim.velocity_q8(), 0);  // still moving up, slower
  EXPECT_GE(lim.velocity_q8(), v_before - lim.max_accel_q8());
}

TEST(ServoMap, ASlowStartIsAQuarterOfTheLimitsUntilTheTargetIsReached) {
  rig::SlewLimiter normal(jaw(), 50), slow(jaw(), 50);  // 2000 µs/s, 50000 µs/s² at 50 Hz
  normal.reset(1300 * 4);
  slow.reset_slow(1300 * 4, 100);
  EXPECT_TRUE(slow.slow());
  std::int64_t top = 0;
  for (int t = 0; t < 30; ++t) {
    normal.step(1700 * 4);
    slow.step(1700 * 4);
    top = std::max<std::int64_t>(top, slow.velocity_q8());
  }
  EXPECT_EQ(top, slow.max_velocity_q8() / 4);  // 10 µs per tick instead of 40
  EXPECT_EQ(normal.position_qus(), 1700 * 4);
  EXPECT_LT(slow.position_qus(), 1700 * 4);
  for (int t = 0; t < 40 && slow.slow(); ++t) slow.step(1700 * 4);
  EXPECT_FALSE(slow.slow());  // arrived: full speed from here on
  EXPECT_EQ(slow.position_qus(), 1700 * 4);
  // And it ends after slow_ticks even when the target keeps running away.
  rig::SlewLimiter chase(jaw(), 50);
  chase.reset_slow(1300 * 4, 5);
  for (int t = 0; t < 5; ++t) chase.step(static_cast<std::uint16_t>(t % 2 == 0 ? 1700 * 4 : 1300 * 4));
  EXPECT_FALSE(chase.slow());
}

TEST(ServoMap, ReArmStartsEachServoWhereItIs) {
  const rig::BoardConfig b = small_head();  // jaw neutral, neck hold, lid limp; channels 0, 1, 2
  rig::ServoMapper m(b.servos, 50);
  rig::RearmPlan plan;
  plan.channel_pulses = {1650 * 4, 1900 * 4, 1600 * 4};
  plan.resume = true;  // a glitch: all three where the device has them
  m.rearm(plan);
  EXPECT_EQ(m.position_qus(0), 1650 * 4);
  EXPECT_EQ(m.position_qus(1), 1900 * 4);
  EXPECT_EQ(m.position_qus(2), 1600 * 4);
  EXPECT_FALSE(m.slow(2));
  plan.resume = false;
  plan.kept_power = true;  // after a watchdog trip
  m.rearm(plan);
  EXPECT_EQ(m.position_qus(0), 1300 * 4);  // its failsafe: neutral
  EXPECT_EQ(m.position_qus(1), 1900 * 4);  // held
  EXPECT_EQ(m.position_qus(2), 1300 * 4);  // limp: from neutral, never from 1600
  EXPECT_TRUE(m.slow(2));
  EXPECT_FALSE(m.slow(1));
  plan.kept_power = false;  // a power loss: the held pulse is gone too
  m.rearm(plan);
  EXPECT_EQ(m.position_qus(1), 1500 * 4);
  EXPECT_TRUE(m.slow(1));
  EXPECT_FALSE(m.slow(0));
}

TEST(ServoMap, EmulatedHeadObeysTheSpeedLimitInRealUnits) {
  // The head through the loop at 100 Hz, the rate converter to the board's
  // 50 Hz, the link and the emulator, all on one fake clock: the device's
  // own timestamps show <= 2000 µs/s on the jaw. The jaw opens fully for
  // the first second (no onset or offset ramp), then closes.
  FakeClock clock;
  hal::HidEmulator dev(clock, emulated_info());
  HostRig rig(small_head(), dev, clock);
  const std::vector<MovementSpec> plan = {
      testing::movement(Channel::manipulator, 0, 1.0, 0, 0, {{Param::masseter, 1.0}})};
  auto engine = std::make_unique<Engine<>>();
  ASSERT_EQ(engine->configure(EngineConfig::at_rate(100)), Status::ok);
  firmware::ArrayPlanSource source(plan.data(), plan.size());
  firmware::RateConverter to_board(rig.out, 100, 50);
  const auto r = firmware::run_paced(*engine, source, 199, to_board, clock);
  ASSERT_EQ(r.run.status, Status::ok);
  ASSERT_FALSE(r.run.sink_failed);
  const auto frames = dev.frames();
  ASSERT_GT(frames.size(), 90u);
  for (std::size_t i = 2; i < frames.size(); ++i) {
    const double dt_s = static_cast<std::int32_t>(frames[i].time_us - frames[i - 1].time_us) / 1e6;
    ASSERT_NEAR(dt_s, 0.020, 1e-9);
    const double speed = std::abs(frames[i].values[0] - frames[i - 1].values[0]) / 4.0 / dt_s;  // µs/s
    EXPECT_LE(speed, 2000.0 + 1.0 / 4 / 0.02) << "frame " << i;
  }
  EXPECT_EQ(frames[40].values[0], 1700 * 4);  // open by board tick 39 (engine tick 78)
  EXPECT_EQ(frames.back().values[0], 1300 * 4);  // and closed again
}

}  // namespace
}  // namespace mien::test
