// The board file's servo sections: [[servo]] (hid, maestro, pca9685),
// [maestro] and [pca9685], and what the servo transports need of them.
#include <cstdio>

#include "board_toml_reader.hpp"
#include "mien/engine/params.hpp"

namespace mien::rig::board_file {
namespace {

const std::vector<std::pair<std::string, Failsafe>> kFailsafes = {
    {"hold", Failsafe::hold}, {"neutral", Failsafe::neutral}, {"limp", Failsafe::limp}};
const std::vector<std::pair<std::string, Curve>> kCurves = {
    {"linear", Curve::linear}, {"ease-in", Curve::ease_in}, {"ease-out", Curve::ease_out}, {"smoothstep", Curve::smoothstep}};

// Servo PWM extremes (reference-data.md: 500–2500 µs).
constexpr std::int64_t kPulseFloorUs = 500, kPulseCeilingUs = 2500;

std::vector<std::string> param_names() {
  std::vector<std::string> v;
  for (std::size_t p = 0; p < kParamCount; ++p) v.emplace_back(kParamInfo[p].name);
  return v;
}

void read_source(Reader& r, const toml::node& n, std::vector<Source>& out) {
  if (!n.is_table()) {
    r.error(n.source(), "each source must be a table like { param = \"masseter\", weight = 1.0 }, not " +
                            std::string(type_name(n)));
    return;
  }
  Source s;
  bool named = false;
  r.read_table(*n.as_table(), "a source", {
      {"param", true, [&](const toml::node& v) {
         std::string name;
         if (!r.string(v, "param", name)) return;
         const auto names = param_names();
         const auto it = std::find(names.begin(), names.end(), name);
         if (it == names.end()) {
           r.error(v.source(), "unknown parameter '" + name + "'" + did_you_mean(name, names) +
                                   "; parameters are the 40 columns of `mien frames` (masseter opens the jaw)");
           return;
         }
         s.param = static_cast<std::size_t>(it - names.begin());
         named = true;
       }},
      {"weight", false, [&](const toml::node& v) {
         double w = 0;
         if (!r.number(v, "weight", w)) return;
         if (w < -4.0 || w > 4.0) {
           r.error(v.source(), "weight must be within [-4, 4]");
           return;
         }
         s.weight = static_cast<q14>(std::lround(w * kOne));
       }},
  });
  if (named) out.push_back(s);
}

// A PCA9685's address pins give 0x40..0x7F; 0x78..0x7F are reserved I²C addresses.
constexpr std::int64_t kPcaFirstAddress = 0x40, kPcaLastAddress = 0x77;
// The oscillator: nominal 25 MHz, boards measure 25–27 MHz; outside
// 23–28 MHz the value is a typo (a missing zero) rather than a calibration.
constexpr std::int64_t kPcaOscMin = 23000000, kPcaOscMax = 28000000;

// Each servo's channel against the controller's count, at the channel's own line:col.
void check_channels(Reader& r, const BoardConfig& config, const std::vector<const toml::node*>& channel_nodes) {
  std::size_t count = 0;
  std::string what;
  if (config.transport == Transport::maestro) {
    count = config.maestro.channels;
    what = "this Maestro ([maestro] channels = " + std::to_string(count) + ")";
  } else if (config.transport == Transport::pca9685) {
    count = 16;
    what = "a PCA9685";
  } else {
    return;
  }
  for (std::size_t i = 0; i < config.servos.size() && i < channel_nodes.size(); ++i)
    if (channel_nodes[i] != nullptr && config.servos[i].channel >= count)
      r.error(channel_nodes[i]->source(), "channel " + std::to_string(config.servos[i].channel) + " is beyond " + what +
                                              ": its channels are 0.." + std::to_string(count - 1));
}

}  // namespace

void read_servo(Reader& r, const toml::table& t, BoardConfig& config, std::vector<const toml::node*>& channel_nodes) {
  Servo s;
  const toml::node* channel_node = nullptr;
  const toml::node* min_node = nullptr;
  const toml::node* neutral_node = nullptr;
  const toml::node* max_node = nullptr;
  r.read_table(t, "[[servo]]", {
      {"name", true, [&](const toml::node& v) { r.string(v, "name", s.name); }},
      {"channel", true, [&](const toml::node& v) {
         if (r.integer(v, "channel", 0, 254, s.channel)) channel_node = &v;
       }},
      {"pulse_min_us", true, [&](const toml::node& v) {
         if (r.integer(v, "pulse_min_us", kPulseFloorUs, kPulseCeilingUs, s.pulse_min_us)) min_node = &v;
       }},
      {"pulse_max_us", true, [&](const toml::node& v) {
         if (r.integer(v, "pulse_max_us", kPulseFloorUs, kPulseCeilingUs, s.pulse_max_us)) max_node = &v;
       }},
      {"pulse_neutral_us", true, [&](const toml::node& v) {
         if (r.integer(v, "pulse_neutral_us", kPulseFloorUs, kPulseCeilingUs, s.pulse_neutral_us)) neutral_node = &v;
       }},
      {"invert", false, [&](const toml::node& v) { r.boolean(v, "invert", s.invert); }},
      {"max_speed_us_per_s", true, [&](const toml::node& v) {
         r.integer(v, "max_speed_us_per_s", 1, 1000000, s.max_speed_us_per_s);
       }},
      {"max_accel_us_per_s2", true, [&](const toml::node& v) {
         r.integer(v, "max_accel_us_per_s2", 1, 10000000, s.max_accel_us_per_s2);
       }},
      {"failsafe", true, [&](const toml::node& v) { r.choice(v, "failsafe", kFailsafes, s.failsafe); }},
      {"curve", false, [&](const toml::node& v) { r.choice(v, "curve", kCurves, s.curve); }},
      {"sources", true, [&](const toml::node& v) {
         if (!v.is_array()) {
           r.error(v.source(), std::string("sources must be an array of { param = ..., weight = ... }, not ") + type_name(v));
           return;
         }
         for (const auto& e : *v.as_array()) read_source(r, e, s.sources);
         if (v.as_array()->empty()) r.error(v.source(), "sources is empty: name at least one parameter");
       }},
  });
  if (min_node != nullptr && max_node != nullptr && s.pulse_min_us >= s.pulse_max_us)
    r.error(max_node->source(), "pulse limits out of order: pulse_max_us (" + std::to_string(s.pulse_max_us) +
                                    ") must be greater than pulse_min_us (" + std::to_string(s.pulse_min_us) + ")");
  else if (min_node != nullptr && max_node != nullptr && neutral_node != nullptr &&
           (s.pulse_neutral_us < s.pulse_min_us || s.pulse_neutral_us > s.pulse_max_us))
    r.error(neutral_node->source(), "pulse limits out of order: pulse_neutral_us (" + std::to_string(s.pulse_neutral_us) +
                                        ") must lie within [pulse_min_us, pulse_max_us] = [" +
                                        std::to_string(s.pulse_min_us) + ", " + std::to_string(s.pulse_max_us) + "]");
  if (channel_node != nullptr) {
    for (std::size_t i = 0; i < config.servos.size(); ++i) {
      if (channel_nodes[i] != nullptr && config.servos[i].channel == s.channel) {
        r.error(channel_node->source(), "channel " + std::to_string(s.channel) + " is used twice: servo '" +
                                            config.servos[i].name + "' at line " +
                                            std::to_string(channel_nodes[i]->source().begin.line) + " has it already");
        break;
      }
    }
  }
  for (std::size_t i = 0; i < config.servos.size(); ++i)
    if (!s.name.empty() && config.servos[i].name == s.name) r.error(t.source(), "servo name '" + s.name + "' is used twice");
  config.servos.push_back(std::move(s));
  channel_nodes.push_back(channel_node);
}

// The Maestro models by channel count: the Micro has 6, the Minis 12, 18, 24.
void read_maestro(Reader& r, const toml::table& t, MaestroConfig& m) {
  r.read_table(t, "[maestro]", {
      {"port", true, [&](const toml::node& v) {
         if (r.string(v, "port", m.port) && m.port.empty())
           r.error(v.source(), "port is empty: name the Maestro's command port (e.g. \"/dev/ttyACM0\")");
       }},
      {"channels", true, [&](const toml::node& v) {
         if (!r.integer(v, "channels", 0, 1000, m.channels)) return;
         if (m.channels != 6 && m.channels != 12 && m.channels != 18 && m.channels != 24)
           r.error(v.source(), "channels = " + std::to_string(m.channels) +
                                   " is not a Maestro: write 6 (Micro Maestro), 12, 18 or 24 (Mini Maestro)");
       }},
      {"baud", false, [&](const toml::node& v) { r.integer(v, "baud", 1200, 250000, m.baud); }},
  });
}

void read_pca9685(Reader& r, const toml::table& t, Pca9685Config& p) {
  r.read_table(t, "[pca9685]", {
      {"bus", true, [&](const toml::node& v) {
         if (r.string(v, "bus", p.bus) && p.bus.empty())
           r.error(v.source(), "bus is empty: name the I2C bus (e.g. \"/dev/i2c-1\")");
       }},
      {"address", false, [&](const toml::node& v) {
         std::int64_t a = 0;
         if (!r.integer(v, "address", 0, 0xFFFF, a)) return;
         if (a < kPcaFirstAddress || a > kPcaLastAddress) {
           char text[96];
           std::snprintf(text, sizeof text, "address = 0x%llx is out of range: a PCA9685 answers at 0x40..0x77 "
                         "(0x40 with no jumper bridged)", static_cast<unsigned long long>(a));
           r.error(v.source(), text);
           return;
         }
         p.address = static_cast<std::uint8_t>(a);
       }},
      {"osc_hz", false, [&](const toml::node& v) {
         std::int64_t hz = 0;
         if (!r.integer(v, "osc_hz", 0, std::int64_t{1} << 40, hz)) return;
         if (hz < kPcaOscMin || hz > kPcaOscMax) {
           r.error(v.source(), "osc_hz = " + std::to_string(hz) +
                                   " is outside 23000000..28000000: the PCA9685's oscillator is nominally 25000000 Hz "
                                   "(measure yours, docs/boards.md)");
           return;
         }
         p.osc_hz = static_cast<std::uint32_t>(hz);
       }},
      {"oe_line", false, [&](const toml::node& v) { r.string(v, "oe_line", p.oe_line); }},
      {"oe_chip", false, [&](const toml::node& v) { r.string(v, "oe_chip", p.oe_chip); }},
  });
}

// The sections of the servo transports (board_toml_reader.hpp).
void check_servo_transport(Reader& r, const BoardConfig& config, const ServoNodes& n,
                           const std::vector<const toml::node*>& channel_nodes) {
  const Transport tr = config.transport;
  const std::string name = transport_name(tr);
  if (drives_servos(tr) && n.servo == nullptr)
    r.error(n.transport->source(), "transport = \"" + name + "\" needs [[servo]]");
  if (!drives_servos(tr) && n.servo != nullptr)
    r.error(n.servo->source(), "[[servo]] belongs to transport = \"hid\", \"maestro\" or \"pca9685\", but this board "
                               "has transport = \"" + name + "\"");
  const std::pair<const toml::node*, Transport> own[] = {{n.maestro, Transport::maestro}, {n.pca9685, Transport::pca9685}};
  for (const auto& [node, want] : own) {
    const std::string section = std::string("[") + transport_name(want) + "]";
    if (tr == want && node == nullptr) r.error(n.transport->source(), "transport = \"" + name + "\" needs " + section);
    if (tr != want && node != nullptr)
      r.error(node->source(), section + " belongs to transport = \"" + transport_name(want) +
                                  "\", but this board has transport = \"" + name + "\"");
  }
  check_channels(r, config, channel_nodes);
  // The PCA9685's PWM period is the board's tick: it must outlast the
  // longest pulse (2500 µs: at most 400 Hz) and fit its prescaler (>= 24 Hz).
  if (tr == Transport::pca9685 && n.tick != nullptr && (config.tick_hz < 24 || config.tick_hz > 400))
    r.error(n.tick->source(), "tick_hz = " + std::to_string(config.tick_hz) +
                                  " is the PCA9685's PWM rate here: servos want 24..400 Hz (50 is usual)");
}

}  // namespace mien::rig::board_file
