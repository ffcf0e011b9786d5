// The board file's [led] section: the MAX7219 chain of the LED face, on
// spidev or three bit-banged GPIO lines.
#include "board_toml_reader.hpp"

namespace mien::rig::board_file {
namespace {

const std::vector<std::pair<std::string, LedModule>> kModules = {
    {"left_eye", LedModule::left_eye}, {"right_eye", LedModule::right_eye}, {"mouth_0", LedModule::mouth_0},
    {"mouth_1", LedModule::mouth_1},   {"mouth_2", LedModule::mouth_2},     {"mouth_3", LedModule::mouth_3}};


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

}  // namespace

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

}  // namespace mien::rig::board_file
