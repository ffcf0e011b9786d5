// type= and intensity= of the signal tags (CONVSIGNAL, HEAD lexemes).
#pragma once
#include "element_reader.hpp"
#include "mien/script/signals.hpp"

namespace mien::script {

// type="NAME" among the signals the tag allows (signals.hpp); unknown
// names get the list and a suggestion.
std::optional<SignalType> read_signal_type(const ElementReader& r, const pugi::xml_attribute& a, bool head_lexemes);

// "nod|shake|tilt": the names the tag accepts, for messages.
std::string signal_list(bool head_lexemes);

// intensity="I", I in [0, 1].
std::optional<double> read_intensity(const ElementReader& r, const pugi::xml_attribute& a);

// "unknown TAG attribute 'NAME'" with a suggestion among the tag's names.
std::string unknown_attribute_message(const std::string& tag, const std::string& name,
                                      const std::vector<std::string>& known);

// Angles pitch=, yaw=, roll= in [-1, 1] into target[param].
bool read_angle(const ElementReader& r, const pugi::xml_attribute& a, Param param,
                std::array<double, kParamCount>& target);

}  // namespace mien::script
