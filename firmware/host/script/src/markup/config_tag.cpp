// <CONFIG tick_hz= seed= threshold= priority= dmin_onset[.PARAM]= dmin_offset[.PARAM]=
//         resolution= random_blinks= idle_motion= auto_signals= gaze_frame=/>: the engine's configuration.
#include <algorithm>
#include <charconv>
#include <cmath>

#include "mien/firmware/app_engine.hpp"
#include "tags.hpp"

namespace mien::script {
namespace {

// The tick rates a script may ask for are the engine's (kMinTickHz..
// kMaxTickHz, mien/engine/limits.hpp). Dmin+ is a φ+ duration
// (kMaxDurationTicks); Dmin− also needs the lookahead ring of the
// application's engine.
constexpr Tick kMaxDminOffsetTicks = max_dmin_offset_ticks(firmware::kAppLookaheadCapacity);

struct DminSetting {
  std::uint64_t mask;
  bool is_offset;
  Nanoseconds value;
  Position at;  // of the attribute, for errors
};

struct ConfigState {
  MarkupContext& context;
  int hz = 100;
  std::vector<DminSetting> dmin_settings;  // in file order: a later one wins
};

bool read_tick_hz(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  const auto v = r.number(a, "CONFIG attribute");
  if (!v) return false;
  if (*v < kMinTickHz || *v > kMaxTickHz || *v != std::floor(*v)) {
    r.error(a, "tick_hz must be a whole number of Hz in " + std::to_string(kMinTickHz) + ".." +
                   std::to_string(kMaxTickHz) + ", not '" + a.value() + "'");
    return false;
  }
  s.hz = static_cast<int>(*v);
  return true;
}

bool read_seed(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  const std::string_view v = trim(a.value());
  std::uint64_t seed = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), seed);
  if (v.empty() || ec != std::errc() || ptr != v.data() + v.size()) {
    r.error(a, "seed must be a whole number in 0..18446744073709551615, not '" + std::string(a.value()) + "'");
    return false;
  }
  s.context.script.config.seed = seed;
  return true;
}

bool read_dmin(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s, std::uint64_t mask, bool is_offset) {
  const auto v = r.seconds(a, "CONFIG attribute");
  if (!v) return false;
  if (*v < 0) {
    r.error(a, std::string(a.name()) + " must be >= 0 seconds");
    return false;
  }
  s.dmin_settings.push_back({mask, is_offset, *v, r.position_of(a)});
  return true;
}

bool read_dmin_onset(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  return read_dmin(r, a, s, kAllParamsMask, false);
}
bool read_dmin_offset(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  return read_dmin(r, a, s, kAllParamsMask, true);
}

bool read_threshold(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  const auto v = r.number(a, "CONFIG attribute");
  if (!v) return false;
  if (*v <= 0 || *v >= 1) {
    r.error(a, "threshold must be in (0, 1), e.g. 0.01");
    return false;
  }
  q14& threshold = s.context.script.config.threshold;
  threshold = static_cast<q14>(std::lround(*v * kOne));
  if (threshold == 0) threshold = 1;  // a positive threshold stays positive in Q14
  return true;
}

// priority="speech,emotion": channels high to low; those left out keep
// mien's default order below the ones named.
bool read_priority(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  std::vector<Channel> order;
  std::string_view rest = a.value();
  bool ok = true;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    const auto c = channel_by_name(item);
    if (!c) {
      r.error(a, "unknown channel '" + std::string(item) + "' in priority; channels are " + channel_list());
      ok = false;
    } else if (std::find(order.begin(), order.end(), *c) != order.end()) {
      r.error(a, "channel '" + std::string(item) + "' appears twice in priority; name each channel once");
      ok = false;
    } else {
      order.push_back(*c);
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (!ok) return false;
  for (const Channel c : kDefaultPriority)
    if (std::find(order.begin(), order.end(), c) == order.end()) order.push_back(c);
  std::copy(order.begin(), order.end(), s.context.script.config.priority.begin());
  return true;
}

// resolution="paper|graded": the conflict resolution (docs/engine.md).
bool read_resolution(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  const std::string_view v = trim(a.value());
  if (v == "paper") s.context.script.config.resolution = Resolution::paper;
  else if (v == "graded") s.context.script.config.resolution = Resolution::graded;
  else {
    r.error(a, "resolution must be 'paper' or 'graded', not '" + std::string(a.value()) + "'");
    return false;
  }
  return true;
}

// gaze_frame="world|head": where eye angles point from (docs/markup.md):
// the world, the engine's reflex turning the eyes back by the head, or the
// head (the paper's rule).
bool read_gaze_frame(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  const std::string_view v = trim(a.value());
  if (v == "world") s.context.script.gaze_in_world = true;
  else if (v == "head") s.context.script.gaze_in_world = false;
  else {
    r.error(a, "gaze_frame must be 'world' or 'head', not '" + std::string(a.value()) + "'");
    return false;
  }
  return true;
}

// The generators' switches (on by default; docs/generators.md).
bool read_generator_switch(const ElementReader& r, const pugi::xml_attribute& a, ConfigState&, bool& flag) {
  const auto v = r.on_off(a);
  if (!v) return false;
  flag = *v;
  return true;
}
bool read_random_blinks(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  return read_generator_switch(r, a, s, s.context.script.random_blinks);
}
bool read_idle_motion(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  return read_generator_switch(r, a, s, s.context.script.idle_motion);
}
bool read_auto_signals(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  return read_generator_switch(r, a, s, s.context.script.auto_signals);
}

constexpr AttributeHandler<ConfigState> kConfigAttributes[] = {
    {"tick_hz", read_tick_hz},           {"seed", read_seed},
    {"dmin_onset", read_dmin_onset},     {"dmin_offset", read_dmin_offset},
    {"threshold", read_threshold},       {"priority", read_priority},
    {"resolution", read_resolution},     {"gaze_frame", read_gaze_frame},
    {"random_blinks", read_random_blinks}, {"idle_motion", read_idle_motion},
    {"auto_signals", read_auto_signals},
};

// dmin_onset.PARAM= and dmin_offset.PARAM=: one parameter's (or both
// sides' with a base name) Dmin±.
std::optional<bool> read_per_param_dmin(const ElementReader& r, const pugi::xml_attribute& a, ConfigState& s) {
  const std::string_view name = a.name();
  for (const bool is_offset : {false, true}) {
    const std::string_view prefix = is_offset ? "dmin_offset." : "dmin_onset.";
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string_view param = name.substr(prefix.size());
    const auto mask = lookup_param(param);
    if (!mask) {
      std::vector<std::string> candidates;
      for (const auto& n : param_names()) candidates.push_back(n.name);
      r.error(a, "unknown parameter '" + std::string(param) + "' in '" + std::string(name) + "'" +
                     suggest(param, candidates));
      return false;
    }
    return read_dmin(r, a, s, *mask, is_offset);
  }
  return std::nullopt;
}

// The tick rate decides the default Dmin± in ticks; settings for all
// parameters apply first, per-parameter ones after, each range-checked in
// ticks at that rate.
void apply_dmin_settings(const ElementReader& r, ConfigState& s) {
  EngineConfig& cfg = s.context.script.config;
  const EngineConfig at_rate = EngineConfig::at_rate(static_cast<std::uint16_t>(s.hz));
  cfg.tick_hz = at_rate.tick_hz;
  cfg.dmin_onset = at_rate.dmin_onset;
  cfg.dmin_offset = at_rate.dmin_offset;
  std::stable_sort(s.dmin_settings.begin(), s.dmin_settings.end(), [](const DminSetting& a, const DminSetting& b) {
    return (a.mask == kAllParamsMask) > (b.mask == kAllParamsMask);
  });
  for (const DminSetting& d : s.dmin_settings) {
    const std::int64_t ticks = ns_to_ticks(d.value, s.hz);
    const Tick limit = d.is_offset ? kMaxDminOffsetTicks : kMaxDurationTicks;
    if (ticks > limit) {
      r.error_at(d.at, std::string(d.is_offset ? "dmin_offset" : "dmin_onset") + " of " +
                           format_number(ns_to_seconds(d.value)) + " s is " + std::to_string(ticks) + " ticks at " +
                           std::to_string(s.hz) + " Hz; at most " + std::to_string(limit) + " ticks (" +
                           format_number(limit / static_cast<double>(s.hz)) + " s) " +
                           (d.is_offset ? "fit the engine's lookahead" : "are allowed"));
      continue;
    }
    for (std::size_t p = 0; p < kParamCount; ++p)
      if ((d.mask >> p) & 1u) (d.is_offset ? cfg.dmin_offset : cfg.dmin_onset)[p] = static_cast<Tick>(ticks);
  }
}

}  // namespace

void read_config(const ElementReader& r, MarkupContext& context) {
  if (context.config_at) {
    r.error("a second <CONFIG>; the first is at line " + std::to_string(context.config_at->line) + ", merge them");
    return;
  }
  context.config_at = r.position();
  ConfigState state{context, 100, {}};
  read_attributes(r, kConfigAttributes, state, read_per_param_dmin,
                  [](const std::string& name, const std::vector<std::string>& known) {
                    return "unknown CONFIG attribute '" + name + "'" + suggest(name, known);
                  });
  apply_dmin_settings(r, state);
  context.tick_hz = state.hz;
}

}  // namespace mien::script
