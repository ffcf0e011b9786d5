// <MOVEMENT channel= time= duration= [onset= offset=] PARAM=.../>: one
// atomic movement (paper §4) of any parameters on one channel.
#include <iterator>
#include <string>
#include <vector>

#include "tags.hpp"
#include "timing.hpp"

namespace mien::script {
namespace {

struct MovementState {
  MovementTiming timing;
  std::optional<Channel> channel;
  std::uint64_t set_mask = 0;  // parameters given so far
  PlannedMovement movement;
};

bool read_channel(const ElementReader& r, const pugi::xml_attribute& a, MovementState& s) {
  s.channel = channel_by_name(trim(a.value()));
  if (!s.channel) {
    std::vector<std::string> names(std::begin(kChannelNames), std::end(kChannelNames));
    r.error(a, "unknown channel '" + std::string(a.value()) + "'; use one of " + channel_list() +
                   suggest(trim(a.value()), names));
    return false;
  }
  return true;
}

constexpr AttributeHandler<MovementState> kMovementAttributes[] = {
    {"channel", read_channel},
    {"time", read_time<MovementState>},
    {"duration", read_duration<MovementState>},
    {"onset", read_onset<MovementState>},
    {"offset", read_offset<MovementState>},
};

// PARAM="LEVEL": a canonical name, or a base name for both sides.
std::optional<bool> read_parameter(const ElementReader& r, const pugi::xml_attribute& a, MovementState& s) {
  const std::string_view name = a.name();
  const auto mask = lookup_param(name);
  if (!mask) return std::nullopt;
  const auto v = r.number(a, "parameter");
  if (!v) return false;
  if ((s.set_mask & *mask) != 0) {
    r.error(a, "parameter '" + std::string(name) + "' is set twice in this MOVEMENT (a base name sets both sides)");
    return false;
  }
  s.set_mask |= *mask;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    if (((*mask >> p) & 1u) == 0) continue;
    const double lo = is_signed(p) ? -1.0 : 0.0;
    if (*v < lo || *v > 1.0) {
      r.error(a, std::string(name) + "=\"" + a.value() + "\" is out of range: " +
                     (is_signed(p) ? "angles are in [-1, 1], a fraction of their range (not degrees)"
                                   : "contractions are in [0, 1]"));
      return false;
    }
    s.movement.target[p] = *v;
  }
  return true;
}

}  // namespace

void read_movement(const ElementReader& r, MarkupContext& context) {
  MovementState s;
  const bool ok = read_attributes(r, kMovementAttributes, s, read_parameter,
                                  [](const std::string& name, std::vector<std::string> known) {
                                    for (const auto& n : param_names()) known.push_back(n.name);
                                    return "unknown MOVEMENT attribute or parameter '" + name + "'" +
                                           suggest(name, known);
                                  });
  if (!ok) return;
  if (!s.channel) {
    r.error("MOVEMENT needs channel=\"" + channel_list() + "\"");
    return;
  }
  if (!require_time_and_duration(r, s.timing)) return;
  s.movement.channel = *s.channel;
  if (apply_timing(r, s.timing, s.movement)) context.planned.push_back(s.movement);
}

}  // namespace mien::script
