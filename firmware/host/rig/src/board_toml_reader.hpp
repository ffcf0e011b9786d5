// The board-file reader's shared parts (board_toml*.cpp): toml++ for the
// syntax, a Reader whose schema tables ({key, reader}) both read the keys and
// name the valid ones when a key is unknown, and the readers of the
// per-transport sections (board_toml_servo.cpp: [[servo]], [maestro],
// [pca9685]; board_toml_led.cpp: [led]).
#pragma once
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mien/rig/board.hpp"
#include "mien/did_you_mean.hpp"

namespace mien::rig::board_file {

inline const char* type_name(const toml::node& n) {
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

// The servo transports (board_toml_servo.cpp).
void read_servo(Reader& r, const toml::table& t, BoardConfig& config, std::vector<const toml::node*>& channel_nodes);
void read_maestro(Reader& r, const toml::table& t, MaestroConfig& m);
void read_pca9685(Reader& r, const toml::table& t, Pca9685Config& p);
// The servo transports' sections: [[servo]] for all three, [maestro] and
// [pca9685] for their own, the channels within the controller's count, the
// PCA9685's PWM rate.
// The servo transports' sections (their nodes, nullptr when absent): [[servo]] for all three, [maestro] and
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
                           const std::vector<const toml::node*>& channel_nodes);

// The LED face (board_toml_led.cpp).
void read_led(Reader& r, const toml::table& t, LedConfig& led);

}  // namespace mien::rig::board_file
