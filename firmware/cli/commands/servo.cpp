#include "commands/servo.hpp"

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <optional>
#include <vector>

#include "mien/did_you_mean.hpp"
#include "mien/engine/params.hpp"
#include "mien/firmware/exit_codes.hpp"
#include "mien/rig/rig.hpp"
#include "mien/rig/servo_map.hpp"

namespace mien::cli {
namespace {

using firmware::kExitBadInput;
using firmware::kExitOk;

// How long anything may take: a sweep of the widest servo (500..2500 µs) at 10 µs/s is 400 s.
constexpr unsigned kMaxSeconds = 600;
constexpr unsigned kDwellMs = 500;  // at each end stop of a sweep, and after arriving

// The servo CHANNEL names: a channel number, or a servo's name.
std::optional<std::size_t> find_servo(const rig::BoardConfig& b, const std::string& what) {
  for (std::size_t i = 0; i < b.servos.size(); ++i)
    if (b.servos[i].name == what) return i;
  if (what.empty() || what.find_first_not_of("0123456789") != std::string::npos || what.size() > 3) return std::nullopt;
  const unsigned long ch = std::stoul(what);
  for (std::size_t i = 0; i < b.servos.size(); ++i)
    if (b.servos[i].channel == ch) return i;
  return std::nullopt;
}

std::string servo_list(const rig::BoardConfig& b) {
  std::string s;
  for (const auto& servo : b.servos)
    s += (s.empty() ? "" : ", ") + std::to_string(servo.channel) + " " + servo.name;
  return s;
}

// The drive (Q14) that makes target_pulse_qus() give exactly p (0.25 µs):
// servo i is fed by parameter i alone, linear, not inverted (retarget()).
q14_storage drive_for(const rig::Servo& s, std::int64_t p) {
  const std::int64_t n = std::int64_t{s.pulse_neutral_us} * rig::kQusPerUs;
  const std::int64_t span = p >= n ? std::int64_t{s.pulse_max_us} * rig::kQusPerUs - n
                                   : n - std::int64_t{s.pulse_min_us} * rig::kQusPerUs;
  if (span <= 0) return 0;
  const std::int64_t d = p - n;
  // Rounded to the nearest Q14 step: the error is below span / 32768 < 0.25 µs, so the pulse comes back exact.
  const std::int64_t q = (d * kOne + (d >= 0 ? span / 2 : -span / 2)) / span;
  return static_cast<q14_storage>(std::clamp<std::int64_t>(q, -kOne, kOne));
}

// The board with servo i driven by parameter i alone, so a frame sets each
// servo's target pulse directly; limits, speeds and failsafes are the file's.
void retarget(rig::BoardConfig& b) {
  for (std::size_t i = 0; i < b.servos.size(); ++i) {
    rig::Servo& s = b.servos[i];
    s.sources = {rig::Source{i, kOne}};
    s.curve = rig::Curve::linear;
    s.invert = false;
  }
}

// Targets (0.25 µs) per tick for the servo that moves; the others stay at neutral.
struct Motion {
  std::size_t servo = 0;
  std::vector<std::int64_t> targets;  // per tick
};

// Ticks after the last target until the limiter has settled there, plus the hold.
void settle(const rig::Servo& s, unsigned hz, unsigned hold_ms, Motion& m) {
  rig::SlewLimiter lim(s, hz);
  for (const std::int64_t t : m.targets) lim.step(static_cast<std::uint16_t>(t));
  const std::int64_t last = m.targets.empty() ? std::int64_t{s.pulse_neutral_us} * rig::kQusPerUs : m.targets.back();
  const std::size_t cap = std::size_t{kMaxSeconds} * hz;
  while (m.targets.size() < cap && (lim.position_qus() != last || lim.velocity_q8() != 0)) {
    lim.step(static_cast<std::uint16_t>(last));
    m.targets.push_back(last);
  }
  m.targets.insert(m.targets.end(), std::size_t{hold_ms} * hz / 1000, last);
}

// neutral -> min -> max -> neutral, the target ramping at speed (µs/s), a dwell at each end.
Motion sweep_motion(const rig::Servo& s, std::size_t index, unsigned hz, unsigned speed_us_per_s) {
  Motion m;
  m.servo = index;
  const std::int64_t step_q16 = std::max<std::int64_t>(1, std::int64_t{speed_us_per_s} * rig::kQusPerUs * 65536 / hz);
  const std::int64_t points[] = {std::int64_t{s.pulse_neutral_us} * rig::kQusPerUs,
                                 std::int64_t{s.pulse_min_us} * rig::kQusPerUs, std::int64_t{s.pulse_max_us} * rig::kQusPerUs,
                                 std::int64_t{s.pulse_neutral_us} * rig::kQusPerUs};
  std::int64_t at = points[0] * 65536;
  for (std::size_t w = 1; w < 4; ++w) {
    const std::int64_t goal = points[w] * 65536;
    while (at != goal) {
      at = at < goal ? std::min(goal, at + step_q16) : std::max(goal, at - step_q16);
      m.targets.push_back((at + 32768) >> 16);
    }
    if (w < 3) m.targets.insert(m.targets.end(), std::size_t{kDwellMs} * hz / 1000, points[w]);
  }
  return m;
}

// Frames at the board's rate through the rig, paced on its clock.
int drive(const rig::BoardConfig& board, const ServoCommand& c, const Motion& m, std::ostream& err) {
  const rig::OpenedRig opened = rig::open_rig(board, rig_options(c.output, board.tick_hz), err);  // a frame a board tick
  if (opened.rig == nullptr) return opened.exit_code;
  rig::Rig& r = *opened.rig;
  Frame frame;
  for (std::size_t i = 0; i < board.servos.size(); ++i) frame.value[i] = 0;  // neutral
  firmware::RunResult run;
  const std::uint32_t start = r.clock().now_us();
  for (std::size_t k = 0; k < m.targets.size(); ++k) {
    r.clock().wait_until_us(start + static_cast<std::uint32_t>(std::uint64_t{k} * 1000000u / board.tick_hz));
    frame.tick = static_cast<Tick>(k);
    frame.value[m.servo] = drive_for(board.servos[m.servo], m.targets[k]);
    if (!r.write(frame)) {
      run.sink_failed = true;
      break;
    }
    run.frames = static_cast<Tick>(k + 1);
  }
  return r.finish(run, run.frames);
}

int servo_command(const ServoCommand& c, std::ostream& err) {
  std::string path;
  rig::BoardConfig board;
  if (!rig::find_board(c.output.board, path, err) || !rig::load_board(path, board, err)) return kExitBadInput;
  if (!rig::drives_servos(board.transport)) {
    err << "mien: error: board '" << board.name << "' (transport " << rig::transport_name(board.transport)
        << ") has no servos; `mien servo` drives hid, maestro and pca9685 boards\n";
    return kExitBadInput;
  }
  if (board.servos.size() > kParamCount) {
    err << "mien: error: board '" << board.name << "' has " << board.servos.size() << " servos; `mien servo` drives at most "
        << kParamCount << "\n";
    return kExitBadInput;
  }
  retarget(board);
  const unsigned hz = board.tick_hz;
  const auto hold_ms = static_cast<unsigned>(std::clamp(c.hold_s, 0.0, double{kMaxSeconds}) * 1000.0);
  Motion m;
  if (c.which == ServoCommand::Which::center) {
    m.targets.assign(std::size_t{hold_ms} * hz / 1000 + 1, std::int64_t{board.servos[0].pulse_neutral_us} * rig::kQusPerUs);
    err << "mien: every servo of '" << board.name << "' to neutral, held " << c.hold_s << " s; then the failsafe\n";
    return drive(board, c, m, err);
  }
  const auto index = find_servo(board, c.channel);
  if (!index) {
    std::vector<std::string> names;
    for (const auto& s : board.servos) names.push_back(s.name);
    err << "mien: error: board '" << board.name << "' has no servo '" << c.channel << "'" << did_you_mean(c.channel, names)
        << "; its servos: " << servo_list(board) << "\n";
    return kExitBadInput;
  }
  const rig::Servo& s = board.servos[*index];
  if (c.which == ServoCommand::Which::set) {
    if (c.pulse_us < s.pulse_min_us || c.pulse_us > s.pulse_max_us) {
      err << "mien: error: " << c.pulse_us << " us is outside servo '" << s.name << "' (channel " << int{s.channel}
          << ")'s limits [" << s.pulse_min_us << ", " << s.pulse_max_us
          << "] us; to go further, widen pulse_min_us/pulse_max_us in " << path << "\n";
      return kExitBadInput;
    }
    m.servo = *index;
    m.targets.push_back(std::int64_t{c.pulse_us} * rig::kQusPerUs);
    settle(s, hz, hold_ms, m);
    err << "mien: servo '" << s.name << "' (channel " << int{s.channel} << ") from " << s.pulse_neutral_us << " to "
        << c.pulse_us << " us at most " << s.max_speed_us_per_s << " us/s, held " << c.hold_s << " s; then the failsafe\n";
    return drive(board, c, m, err);
  }
  const unsigned speed = std::max(1u, std::min<unsigned>(c.speed_us_per_s, s.max_speed_us_per_s));
  m = sweep_motion(s, *index, hz, speed);
  settle(s, hz, kDwellMs, m);
  err << "mien: sweeping servo '" << s.name << "' (channel " << int{s.channel} << ") " << s.pulse_neutral_us << " -> "
      << s.pulse_min_us << " -> " << s.pulse_max_us << " -> " << s.pulse_neutral_us << " us at " << speed << " us/s ("
      << (m.targets.size() + hz / 2) / hz << " s)\n";
  return drive(board, c, m, err);
}

}  // namespace

int run_servo_command(const ServoCommand& c) {
  if (c.which == ServoCommand::Which::none) return -1;
  return servo_command(c, std::cerr);
}

}  // namespace mien::cli
