// The board-file reader: toml++ (Debian libtomlplusplus-dev) for the syntax,
// then one schema table per TOML table ({key, reader}) that both reads the
// keys and names the valid ones when a key is unknown.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string_view>

#include "mien/rig/board.hpp"
#include "mien/hal/whole_file.hpp"
#include "mien/engine/limits.hpp"
#include "mien/engine/params.hpp"
#include "mien/did_you_mean.hpp"
#include "mien/text_encoding.hpp"

namespace mien::rig {
namespace {


const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date or time";
  }
}

class Reader {
 public:
  Diagnostics errors;

  void error(const toml::source_region& at, std::string message) {
    errors.push_back({{at.begin.line > 0 ? static_cast<int>(at.begin.line) : 1,
                       at.begin.column > 0 ? static_cast<int>(at.begin.column) : 1},
                      std::move(message)});
  }

  // One key of a table: its reader is called with the node when present.
  struct Field {
    const char* key;
    bool required;
    std::function<void(const toml::node&)> read;
  };

  // Reads table t (named what, for messages) against fields.
  void read_table(const toml::table& t, const std::string& what, const std::vector<Field>& fields) {
    std::vector<std::string> names;
    for (const auto& f : fields) names.emplace_back(f.key);
    for (auto&& entry : t) {  // not a structured binding: clang 14 cannot capture one in the lambda
      const toml::key& key = entry.first;
      const toml::node& node = entry.second;
      const auto it = std::find_if(fields.begin(), fields.end(), [&](const Field& f) { return key.str() == f.key; });
      if (it == fields.end()) {
        error(key.source(), "unknown key '" + std::string(key.str()) + "' in " + what + did_you_mean(key.str(), names));
        continue;
      }
      it->read(node);
    }
    for (const auto& f : fields)
      if (f.required && !t.contains(f.key)) error(t.source(), what + " needs " + f.key + " = ...");
  }

  bool string(const toml::node& n, const char* key, std::string& out) {
    if (!n.is_string()) {
      error(n.source(), std::string(key) + " must be a string, not " + type_name(n));
      return false;
    }
    out = n.as_string()->get();
    return true;
  }

  template <typename T>
  bool integer(const toml::node& n, const char* key, std::int64_t lo, std::int64_t hi, T& out) {
    if (!n.is_integer()) {
      std::string hint;
      const std::string_view name(key);
      if (n.is_floating_point() && name.size() > 3 && name.substr(name.size() - 3) == "_us" &&
          std::isfinite(n.as_floating_point()->get()) && n.as_floating_point()->get() * 1000 >= static_cast<double>(lo) &&
          n.as_floating_point()->get() * 1000 <= static_cast<double>(hi))
        hint = "; pulses are whole microseconds: did you mean " +
               std::to_string(std::llround(n.as_floating_point()->get() * 1000)) + "?";
      else if (n.is_floating_point() || n.is_string())
        hint = "; write a whole number without quotes or a point";
      error(n.source(), std::string(key) + " must be an integer, not " + type_name(n) + hint);
      return false;
    }
    const std::int64_t v = n.as_integer()->get();
    if (v < lo || v > hi) {
      error(n.source(), std::string(key) + " = " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "]");
      return false;
    }
    out = static_cast<T>(v);
    return true;
  }

  bool boolean(const toml::node& n, const char* key, bool& out) {
    if (!n.is_boolean()) {
      error(n.source(), std::string(key) + " must be true or false, not " + type_name(n));
      return false;
    }
    out = n.as_boolean()->get();
    return true;
  }

  bool number(const toml::node& n, const char* key, double& out) {
    if (n.is_integer()) out = static_cast<double>(n.as_integer()->get());
    else if (n.is_floating_point()) out = n.as_floating_point()->get();
    else {
      error(n.source(), std::string(key) + " must be a number, not " + type_name(n));
      return false;
    }
    if (!std::isfinite(out)) {
      error(n.source(), std::string(key) + " must be a finite number");
      return false;
    }
    return true;
  }

  // A string naming one of choices[i].first.
  template <typename E>
  bool choice(const toml::node& n, const char* key, const std::vector<std::pair<std::string, E>>& choices, E& out) {
    std::string s;
    if (!string(n, key, s)) return false;
    for (const auto& [name, value] : choices)
      if (name == s) {
        out = value;
        return true;
      }
    std::vector<std::string> names;
    std::string list;
    for (const auto& c : choices) {
      names.push_back(c.first);
      list += (list.empty() ? "" : "|") + c.first;
    }
    error(n.source(), std::string(key) + " = \"" + s + "\" is not one of " + list + did_you_mean(s, names));
    return false;
  }
};

const std::vector<std::pair<std::string, Transport>> kTransports = {
    {"sim", Transport::sim}, {"file", Transport::file}, {"hid", Transport::hid}, {"led-gpio", Transport::led_gpio},
    {"semihosting", Transport::semihosting}, {"maestro", Transport::maestro}, {"pca9685", Transport::pca9685}};
const std::vector<std::pair<std::string, Failsafe>> kFailsafes = {
    {"hold", Failsafe::hold}, {"neutral", Failsafe::neutral}, {"limp", Failsafe::limp}};
const std::vector<std::pair<std::string, Curve>> kCurves = {
    {"linear", Curve::linear}, {"ease-in", Curve::ease_in}, {"ease-out", Curve::ease_out}, {"smoothstep", Curve::smoothstep}};
const std::vector<std::pair<std::string, LedModule>> kModules = {
    {"left_eye", LedModule::left_eye}, {"right_eye", LedModule::right_eye}, {"mouth_0", LedModule::mouth_0},
    {"mouth_1", LedModule::mouth_1},   {"mouth_2", LedModule::mouth_2},     {"mouth_3", LedModule::mouth_3}};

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

// bus: "spi" unless din/clk/load name GPIO lines (then "gpio"); each bus
// refuses the other's keys.
void check_led_wiring(Reader& r, const toml::table& t, LedConfig& led, const toml::node* bus_node,
                      const toml::node* spi_node, const std::vector<std::pair<std::string, const toml::node*>>& lines) {
  if (bus_node == nullptr) led.bus = lines.empty() ? LedBus::spi : LedBus::gpio;
  if (led.bus == LedBus::spi) {
    if (!lines.empty())
      r.error(lines.front().second->source(),
              "GPIO lines belong to bus = \"gpio\" (bit-banged), but this [led] has bus = \"spi\": remove din, clk "
              "and load to use " + led.spi_device + ", or write bus = \"gpio\"");
    return;
  }
  if (spi_node != nullptr)
    r.error(spi_node->source(), "device and speed_hz belong to bus = \"spi\", but this [led] has bus = \"gpio\"");
  for (const char* key : {"din", "clk", "load"})
    if (!t.contains(key)) r.error(t.source(), std::string("[led] needs ") + key + " = ... (bus = \"gpio\" bit-bangs three GPIO lines)");
}

const std::vector<std::pair<std::string, LedBus>> kLedBuses = {{"spi", LedBus::spi}, {"gpio", LedBus::gpio}};

// orientation = 0|90|180|270 (degrees clockwise).
bool read_rotation(Reader& r, const toml::node& v, std::uint16_t& out) {
  if (!v.is_integer() || (v.as_integer()->get() % 90) != 0 || v.as_integer()->get() < 0 || v.as_integer()->get() > 270) {
    std::string got = v.is_integer() ? std::to_string(v.as_integer()->get()) : std::string(type_name(v));
    r.error(v.source(), "orientation = " + got +
                            " is not one of 0|90|180|270 (degrees clockwise the module's picture is turned; FC-16 "
                            "modules usually want 90 or 270)");
    return false;
  }
  out = static_cast<std::uint16_t>(v.as_integer()->get());
  return true;
}

// One chain entry: "mouth_0", or { module = "mouth_0", orientation = 90, mirror = true }.
void read_chain_entry(Reader& r, const toml::node& e, LedConfig& led, LedOrientation base) {
  LedModule m{};
  const toml::node* name_node = &e;
  if (e.is_table()) {
    bool named = false;
    r.read_table(*e.as_table(), "a chain module", {
        {"module", true, [&](const toml::node& v) {
           name_node = &v;
           named = r.choice(v, "module", kModules, m);
         }},
        {"orientation", false, [&](const toml::node& v) { read_rotation(r, v, base.rotate_deg); }},
        {"mirror", false, [&](const toml::node& v) { r.boolean(v, "mirror", base.mirror); }},
    });
    if (!named) return;
  } else if (!r.choice(e, "a chain module", kModules, m)) {
    return;
  }
  if (std::find(led.chain.begin(), led.chain.end(), m) != led.chain.end()) {
    r.error(name_node->source(), "module '" + std::string(name_node->as_string()->get()) + "' appears twice in the chain");
    return;
  }
  led.chain.push_back(m);
  led.orientation.push_back(base);
}

void read_led(Reader& r, const toml::table& t, LedConfig& led) {
  std::vector<std::pair<std::string, const toml::node*>> lines;
  const auto line_field = [&](const char* key, std::string& out) {
    return Reader::Field{key, false, [&r, &out, &lines, key](const toml::node& v) {
                           if (!r.string(v, key, out)) return;
                           if (out.empty()) {
                             r.error(v.source(), std::string(key) + " is empty: name the GPIO line (e.g. \"GPIO10\")");
                             return;
                           }
                           for (const auto& [name, node] : lines)
                             if (name == out)
                               r.error(v.source(), "GPIO line '" + out + "' is used twice (also at line " +
                                                       std::to_string(node->source().begin.line) + ")");
                           lines.emplace_back(out, &v);
                         }};
  };
  const toml::node* chain_node = nullptr;
  const toml::node* bus_node = nullptr;
  const toml::node* spi_node = nullptr;  // the first spi-only key
  LedOrientation base;
  r.read_table(t, "[led]", {
      {"bus", false, [&](const toml::node& v) {
         if (r.choice(v, "bus", kLedBuses, led.bus)) bus_node = &v;
       }},
      {"device", false, [&](const toml::node& v) {
         if (r.string(v, "device", led.spi_device) && spi_node == nullptr) spi_node = &v;
       }},
      {"speed_hz", false, [&](const toml::node& v) {
         if (r.integer(v, "speed_hz", 10000, 10000000, led.spi_speed_hz) && spi_node == nullptr) spi_node = &v;
       }},
      {"chip", false, [&](const toml::node& v) { r.string(v, "chip", led.chip); }},
      line_field("din", led.din),
      line_field("clk", led.clk),
      line_field("load", led.load),
      {"intensity", false, [&](const toml::node& v) { r.integer(v, "intensity", 0, 15, led.intensity); }},
      {"orientation", false, [&](const toml::node& v) { read_rotation(r, v, base.rotate_deg); }},
      {"mirror", false, [&](const toml::node& v) { r.boolean(v, "mirror", base.mirror); }},
      {"chain", true, [&](const toml::node& v) { chain_node = &v; }},
  });
  // The chain last: the [led]-wide orientation and mirror are its entries' defaults.
  if (chain_node != nullptr) {
    if (!chain_node->is_array())
      r.error(chain_node->source(), std::string("chain must be an array of module names, not ") + type_name(*chain_node));
    else
      for (const auto& e : *chain_node->as_array()) read_chain_entry(r, e, led, base);
  }
  check_led_wiring(r, t, led, bus_node, spi_node, lines);
  if (chain_node != nullptr && chain_node->is_array() && led.chain.size() != kModules.size() &&
      chain_node->as_array()->size() == led.chain.size())
    r.error(chain_node->source(), "chain must list all six modules (left_eye, right_eye, mouth_0..mouth_3), has " +
                                      std::to_string(led.chain.size()));
}

void read_sim(Reader& r, const toml::table& t, SimConfig& sim) {
  r.read_table(t, "[sim]", {
      {"width", false, [&](const toml::node& v) { r.integer(v, "width", 16, 7680, sim.width); }},
      {"height", false, [&](const toml::node& v) { r.integer(v, "height", 16, 4320, sim.height); }},
      {"fps", false, [&](const toml::node& v) { r.integer(v, "fps", 1, 240, sim.fps); }},
  });
}

void read_hid(Reader& r, const toml::table& t, HidConfig& hid) {
  r.read_table(t, "[hid]", {
      {"vendor_id", true, [&](const toml::node& v) { r.integer(v, "vendor_id", 1, 0xFFFF, hid.vendor_id); }},
      {"product_id", true, [&](const toml::node& v) { r.integer(v, "product_id", 1, 0xFFFF, hid.product_id); }},
      {"serial", false, [&](const toml::node& v) { r.string(v, "serial", hid.serial); }},
  });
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

// A PCA9685's address pins give 0x40..0x7F; 0x78..0x7F are reserved I²C addresses.
constexpr std::int64_t kPcaFirstAddress = 0x40, kPcaLastAddress = 0x77;
// The oscillator: nominal 25 MHz, boards measure 25–27 MHz; outside
// 23–28 MHz the value is a typo (a missing zero) rather than a calibration.
constexpr std::int64_t kPcaOscMin = 23000000, kPcaOscMax = 28000000;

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

// The servo transports' sections: [[servo]] for all three, [maestro] and
// [pca9685] for their own, the channels within the controller's count, the
// PCA9685's PWM rate.
struct ServoNodes {
  const toml::node* transport;
  const toml::node* servo;
  const toml::node* maestro;
  const toml::node* pca9685;
  const toml::node* tick;
};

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

// A section that must be a table ([name]) or an array of tables ([[name]]).
const toml::table* as_table(Reader& r, const toml::node& v, const char* name) {
  if (v.is_table()) return v.as_table();
  r.error(v.source(), std::string(name) + " must be a table [" + name + "], not " + type_name(v));
  return nullptr;
}

// What to change for the syntax errors a hand-edited board file has most:
// a key written twice, quotes from a word processor, a UTF-16 or binary file.
std::string parse_error_hint(const std::string& text, const toml::parse_error& e) {
  const std::string_view what = e.description();
  if (what.find("cannot redefine existing table") != std::string_view::npos)
    return "; each [[servo]] is written with double brackets, and a [table] appears once";
  if (what.find("cannot redefine existing") != std::string_view::npos)
    return "; this key is set twice in its table: keep one";
  // The line of the error: a typographic quote there is the likely cause.
  std::size_t start = 0;
  for (std::size_t line = 1; line < e.source().begin.line && start != std::string::npos; ++line) {
    start = text.find('\n', start);
    if (start != std::string::npos) ++start;
  }
  if (start != std::string::npos) {
    const std::string_view line = std::string_view(text).substr(start, text.find('\n', start) - start);
    for (const char* q : {"\xE2\x80\x9C", "\xE2\x80\x9D", "\xE2\x80\x98", "\xE2\x80\x99", "\xE2\x80\x9E", "\xC2\xAB", "\xC2\xBB"})
      if (line.find(q) != std::string_view::npos)
        return std::string("; ") + q + " is a typographic quote: write strings in straight quotes, name = \"jaw\"";
  }
  if (text.find('\0') != std::string::npos) return "; this is not a text file (a board file is TOML text)";
  return "";
}

}  // namespace

const char* transport_name(Transport t) {
  for (const auto& [name, value] : kTransports)
    if (value == t) return name.c_str();
  return "?";
}

namespace {

// Fills config from text; every problem goes to r.errors.
void read_board_text(Reader& r, const std::string& path, const std::string& text, BoardConfig& config) {
  config.path = path;
  toml::table root;
  if (looks_like_utf16(text)) {
    r.error(toml::source_region{}, "this board file is UTF-16; save it as UTF-8 (TOML files are UTF-8)");
    return;
  }
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    r.error(e.source(), std::string(e.description()) + parse_error_hint(text, e));
    return;
  }
  const toml::node* servo_node = nullptr;
  const toml::node* led_node = nullptr;
  const toml::node* hid_node = nullptr;
  const toml::node* sim_node = nullptr;
  const toml::node* maestro_node = nullptr;
  const toml::node* pca9685_node = nullptr;
  const toml::node* tick_node = nullptr;
  const toml::node* transport_node = nullptr;
  std::vector<const toml::node*> channel_nodes;
  r.read_table(root, "the board file", {
      {"name", true, [&](const toml::node& v) { r.string(v, "name", config.name); }},
      {"description", false, [&](const toml::node& v) { r.string(v, "description", config.description); }},
      {"transport", true, [&](const toml::node& v) {
         if (r.choice(v, "transport", kTransports, config.transport)) transport_node = &v;
       }},
      // The presentation rate: a subsample of the engine's frames, so any
      // rate up to the engine's highest (a slow display may take 1 Hz).
      {"tick_hz", true, [&](const toml::node& v) {
         if (r.integer(v, "tick_hz", 1, kMaxTickHz, config.tick_hz)) tick_node = &v;
       }},
      {"sim", false, [&](const toml::node& v) {
         sim_node = &v;
         if (const auto* t = as_table(r, v, "sim")) read_sim(r, *t, config.sim);
       }},
      {"hid", false, [&](const toml::node& v) {
         hid_node = &v;
         if (const auto* t = as_table(r, v, "hid")) read_hid(r, *t, config.hid);
       }},
      {"maestro", false, [&](const toml::node& v) {
         maestro_node = &v;
         if (const auto* t = as_table(r, v, "maestro")) read_maestro(r, *t, config.maestro);
       }},
      {"pca9685", false, [&](const toml::node& v) {
         pca9685_node = &v;
         if (const auto* t = as_table(r, v, "pca9685")) read_pca9685(r, *t, config.pca9685);
       }},
      {"led", false, [&](const toml::node& v) {
         led_node = &v;
         if (const auto* t = as_table(r, v, "led")) read_led(r, *t, config.led);
       }},
      {"servo", false, [&](const toml::node& v) {
         servo_node = &v;
         if (!v.is_array_of_tables()) {
           r.error(v.source(), std::string("servo must be written as [[servo]] tables, not ") + type_name(v));
           return;
         }
         for (const auto& e : *v.as_array()) read_servo(r, *e.as_table(), config, channel_nodes);
         if (config.servos.size() > 255) r.error(v.source(), "more than 255 servos");
       }},
  });
  if (transport_node == nullptr) return;
  // What each transport needs, and what it must not have.
  const Transport tr = config.transport;
  const auto needs = [&](const toml::node* n, Transport want, const char* section) {
    if (tr == want && n == nullptr) r.error(transport_node->source(), std::string("transport = \"") + transport_name(tr) +
                                                                         "\" needs " + section);
    if (tr != want && n != nullptr)
      r.error(n->source(), std::string(section) + " belongs to transport = \"" + transport_name(want) +
                               "\", but this board has transport = \"" + transport_name(tr) + "\"");
  };
  needs(hid_node, Transport::hid, "[hid]");
  check_servo_transport(r, config, {transport_node, servo_node, maestro_node, pca9685_node, tick_node}, channel_nodes);
  needs(led_node, Transport::led_gpio, "[led]");
  if (tr != Transport::sim && sim_node != nullptr)
    r.error(sim_node->source(), std::string("[sim] belongs to transport = \"sim\", but this board has transport = \"") +
                                    transport_name(tr) + "\"");
}

}  // namespace

Result<BoardConfig, Diagnostics> parse_board(const std::string& path, const std::string& text) {
  Reader r;
  BoardConfig config;
  read_board_text(r, path, text, config);
  if (!r.errors.empty()) return std::move(r.errors);
  return config;
}

Result<BoardConfig, Diagnostics> read_board(const std::string& path) {
  std::string text, why;
  if (hal::read_file_whole(path, text, why) != hal::FileRead::ok)
    return Diagnostics{Diagnostic{{1, 1}, "cannot read the board file: " + why}};
  return parse_board(path, text);
}

}  // namespace mien::rig
