// <CONVSIGNAL time= duration= type= [intensity=]/>: a conversational signal
// (brow raise or frown, nod, shake, wink) on the conversational channel,
// its shape from signals.cpp.
#include "signal_attributes.hpp"
#include "tags.hpp"
#include "timing.hpp"

namespace mien::script {
namespace {

struct ConvSignalState {
  MovementTiming timing;
  std::optional<SignalType> type;
  double intensity = 1;
};

bool read_type(const ElementReader& r, const pugi::xml_attribute& a, ConvSignalState& s) {
  s.type = read_signal_type(r, a, /*head_lexemes=*/false);
  return s.type.has_value();
}

bool read_convsignal_intensity(const ElementReader& r, const pugi::xml_attribute& a, ConvSignalState& s) {
  const auto v = read_intensity(r, a);
  if (v) s.intensity = *v;
  return v.has_value();
}

constexpr AttributeHandler<ConvSignalState> kConvSignalAttributes[] = {
    {"time", read_time<ConvSignalState>},
    {"duration", read_duration<ConvSignalState>},
    {"type", read_type},
    {"intensity", read_convsignal_intensity},
};

}  // namespace

void read_convsignal(const ElementReader& r, MarkupContext& context) {
  ConvSignalState s;
  const bool ok = read_attributes(r, kConvSignalAttributes, s, nullptr,
                                  [](const std::string& name, const std::vector<std::string>& known) {
                                    return unknown_attribute_message("CONVSIGNAL", name, known);
                                  });
  if (!ok) return;
  if (!s.type) {
    r.error("CONVSIGNAL needs type=\"" + signal_list(/*head_lexemes=*/false) + "\"");
    return;
  }
  if (!require_time_and_duration(r, s.timing)) return;
  append_signal({*s.type, *s.timing.time, *s.timing.duration, s.intensity, 1}, Channel::conversational,
                r.position(), context.planned);
}

}  // namespace mien::script
