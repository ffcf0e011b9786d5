// What every tag reader shares: one element with its positions, value
// parsers that report at the attribute, and the attribute table that both
// dispatches the attributes and names them in "did you mean" suggestions.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <pugixml.hpp>

#include "mien/script/names.hpp"
#include "../source_map.hpp"
#include "mien/script/plan.hpp"
#include "mien/script/script.hpp"
#include "mien/script/seconds.hpp"

namespace mien::script {

class ElementReader {
 public:
  ElementReader(const pugi::xml_node& node, const char* base, const SourceMap& map, std::vector<Diagnostic>& errors,
                std::vector<Diagnostic>* warnings = nullptr)
      : node_(node), base_(base), map_(map), errors_(errors), warnings_(warnings) {}

  const pugi::xml_node& node() const { return node_; }
  std::string tag() const { return node_.name(); }
  Position position() const { return map_.at(offset_of_element()); }  // its '<'
  Position position_of(const pugi::xml_attribute& a) const { return map_.at(offset_of(a)); }  // its name
  Position value_position(const pugi::xml_attribute& a) const {
    return map_.at(static_cast<std::size_t>(a.value() - base_));
  }

  void error_at(Position at, std::string message) const { errors_.push_back({at, std::move(message)}); }
  void error(std::string message) const { errors_.push_back({position(), std::move(message)}); }
  void error(const pugi::xml_attribute& a, std::string message) const {
    errors_.push_back({position_of(a), std::move(message)});
  }
  // Not a problem, but worth a look ("FILE:LINE:COL: warning: ...").
  void warning(const pugi::xml_attribute& a, std::string message) const {
    if (warnings_ != nullptr) warnings_->push_back({position_of(a), std::move(message)});
  }

  // A finite decimal number, nothing else around it; `what` names it in
  // the message ("PHONEME attribute").
  std::optional<double> number(const pugi::xml_attribute& a, const std::string& what) const;
  // Decimal seconds, read exactly (seconds.hpp).
  std::optional<Nanoseconds> seconds(const pugi::xml_attribute& a, const std::string& what) const;
  std::optional<bool> on_off(const pugi::xml_attribute& a) const;
  // A number in [lo, hi]; out of range: "NAME="V" is out of range: RANGE_TEXT".
  std::optional<double> number_in(const pugi::xml_attribute& a, const std::string& what, double lo, double hi,
                                  const std::string& range_text) const;

 private:
  std::size_t offset_of_element() const { return static_cast<std::size_t>(node_.name() - base_) - 1; }
  std::size_t offset_of(const pugi::xml_attribute& a) const { return static_cast<std::size_t>(a.name() - base_); }

  const pugi::xml_node& node_;
  const char* base_;
  const SourceMap& map_;
  std::vector<Diagnostic>& errors_;
  std::vector<Diagnostic>* warnings_;
};

// One attribute a tag knows and what reads it into the tag's state; read
// returns false when the value was bad (the error is reported already).
template <class State>
struct AttributeHandler {
  const char* name;
  bool (*read)(const ElementReader& r, const pugi::xml_attribute& a, State& state);
};

template <class State, std::size_t N>
std::vector<std::string> attribute_names(const AttributeHandler<State> (&table)[N]) {
  std::vector<std::string> names;
  for (const auto& h : table) names.emplace_back(h.name);
  return names;
}

// What a reader does with an attribute its table does not name: read it
// (true/false as a handler) or, when it knows no such thing either,
// nullopt, and the unknown-attribute error is reported.
template <class State>
using OtherAttribute = std::optional<bool> (*)(const ElementReader& r, const pugi::xml_attribute& a, State& state);

// Reads every attribute of the element through table; returns false if any
// was bad or unknown. unknown_message(name, suggestion_candidates) words the
// error for a name nobody knows.
template <class State, std::size_t N, class UnknownMessage>
bool read_attributes(const ElementReader& r, const AttributeHandler<State> (&table)[N], State& state,
                     std::type_identity_t<OtherAttribute<State>> other, UnknownMessage unknown_message) {
  bool ok = true;
  for (const pugi::xml_attribute a : r.node().attributes()) {
    const std::string_view name = a.name();
    const AttributeHandler<State>* handler = nullptr;
    for (const auto& h : table)
      if (name == h.name) handler = &h;
    if (handler != nullptr) {
      ok = handler->read(r, a, state) && ok;
      continue;
    }
    if (other != nullptr) {
      if (const std::optional<bool> read = other(r, a, state)) {
        ok = *read && ok;
        continue;
      }
    }
    r.error(a, unknown_message(std::string(name), attribute_names(table)));
    ok = false;
  }
  return ok;
}

// The state the readers share while a script is read: the script being
// filled, the movements planned so far, the CONFIG seen.
struct MarkupContext {
  const std::string& path;
  Script& script;
  std::vector<PlannedMovement> planned;
  std::optional<Position> config_at;  // the first CONFIG
  int tick_hz = 100;
};

}  // namespace mien::script
