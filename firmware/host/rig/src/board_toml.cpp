// The board-file reader: toml++ (Debian libtomlplusplus-dev) for the syntax,
// then one schema table per TOML table ({key, reader}) that both reads the
// keys and names the valid ones when a key is unknown (board_toml_reader.hpp;
// the servo and LED sections in board_toml_servo.cpp and board_toml_led.cpp).
#include "board_toml_reader.hpp"
#include "mien/hal/whole_file.hpp"
#include "mien/engine/limits.hpp"
#include "mien/text_encoding.hpp"

namespace mien::rig {
namespace {

using namespace board_file;

const std::vector<std::pair<std::string, Transport>> kTransports = {
    {"sim", Transport::sim}, {"file", Transport::file}, {"hid", Transport::hid}, {"led-gpio", Transport::led_gpio},
    {"semihosting", Transport::semihosting}, {"maestro", Transport::maestro}, {"pca9685", Transport::pca9685}};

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
