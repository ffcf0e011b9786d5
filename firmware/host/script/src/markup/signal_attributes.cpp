#include "signal_attributes.hpp"

namespace mien::script {

std::string signal_list(bool head_lexemes) {
  std::string list;
  for (const auto& n : signal_names(head_lexemes)) list += (list.empty() ? "" : "|") + n;
  return list;
}

std::optional<SignalType> read_signal_type(const ElementReader& r, const pugi::xml_attribute& a, bool head_lexemes) {
  const std::string_view name = trim(a.value());
  const auto type = signal_by_name(name);
  if (type && signal_allowed(*type, head_lexemes)) return type;
  r.error(a, "unknown " + r.tag() + " type '" + std::string(name) + "'; types are " + signal_list(head_lexemes) +
                 suggest(name, signal_names(head_lexemes)));
  return std::nullopt;
}

std::optional<double> read_intensity(const ElementReader& r, const pugi::xml_attribute& a) {
  return r.number_in(a, r.tag() + " attribute", 0.0, 1.0, "intensities are in [0, 1]");
}

std::string unknown_attribute_message(const std::string& tag, const std::string& name,
                                      const std::vector<std::string>& known) {
  return "unknown " + tag + " attribute '" + name + "'" + suggest(name, known);
}

bool read_angle(const ElementReader& r, const pugi::xml_attribute& a, Param param,
                std::array<double, kParamCount>& target) {
  const auto v = r.number_in(a, r.tag() + " attribute", -1.0, 1.0, "angles are in [-1, 1], a fraction of their range (not degrees)");
  if (!v) return false;
  target[index(param)] = *v;
  return true;
}

}  // namespace mien::script
