// <HEAD time= duration= pitch= yaw= roll= [onset= offset=]/>: a head
// movement on the head channel (signed angles, −1..1 of their range), or
// <HEAD type="nod|shake|tilt" time= duration= [intensity=] [repeat=]/>: a head
// lexeme, its shape from signals.cpp, played repeat times within duration.
#include <cmath>

#include "signal_attributes.hpp"
#include "tags.hpp"
#include "timing.hpp"

namespace mien::script {
namespace {

constexpr int kMaxRepeat = 10;

struct HeadState {
  MovementTiming timing;
  PlannedMovement movement;
  bool has_angle = false;
  std::optional<SignalType> type;
  std::optional<double> intensity;
  std::optional<int> repeat;
};

bool read_head_angle(const ElementReader& r, const pugi::xml_attribute& a, HeadState& s, Param p) {
  s.has_angle = true;
  return read_angle(r, a, p, s.movement.target);
}
bool read_pitch(const ElementReader& r, const pugi::xml_attribute& a, HeadState& s) {
  return read_head_angle(r, a, s, Param::head_pitch);
}
bool read_yaw(const ElementReader& r, const pugi::xml_attribute& a, HeadState& s) {
  return read_head_angle(r, a, s, Param::head_yaw);
}
bool read_roll(const ElementReader& r, const pugi::xml_attribute& a, HeadState& s) {
  return read_head_angle(r, a, s, Param::head_roll);
}

bool read_type(const ElementReader& r, const pugi::xml_attribute& a, HeadState& s) {
  s.type = read_signal_type(r, a, /*head_lexemes=*/true);
  return s.type.has_value();
}

bool read_head_intensity(const ElementReader& r, const pugi::xml_attribute& a, HeadState& s) {
  s.intensity = read_intensity(r, a);
  return s.intensity.has_value();
}

bool read_repeat(const ElementReader& r, const pugi::xml_attribute& a, HeadState& s) {
  const auto v = r.number(a, "HEAD attribute");
  if (!v) return false;
  if (*v < 1 || *v > kMaxRepeat || *v != std::floor(*v)) {
    r.error(a, "repeat must be a whole number in 1.." + std::to_string(kMaxRepeat) + ", not '" + a.value() + "'");
    return false;
  }
  s.repeat = static_cast<int>(*v);
  return true;
}

constexpr AttributeHandler<HeadState> kHeadAttributes[] = {
    {"time", read_time<HeadState>},   {"duration", read_duration<HeadState>},
    {"pitch", read_pitch},            {"yaw", read_yaw},
    {"roll", read_roll},              {"onset", read_onset<HeadState>},
    {"offset", read_offset<HeadState>}, {"type", read_type},
    {"intensity", read_head_intensity}, {"repeat", read_repeat},
};

// Angles or a lexeme, not both; the attributes of one not on the other.
bool check_form(const ElementReader& r, const HeadState& s) {
  if (s.type && s.has_angle) {
    r.error("HEAD takes type= (a lexeme) or pitch=/yaw=/roll= (a movement), not both");
    return false;
  }
  if (s.type && (s.timing.onset || s.timing.offset)) {
    r.error("onset= and offset= go with pitch=/yaw=/roll=; a HEAD type= lexeme has its own shape");
    return false;
  }
  if (!s.type && (s.intensity || s.repeat)) {
    r.error("intensity= and repeat= go with HEAD type=\"" + signal_list(/*head_lexemes=*/true) + "\"");
    return false;
  }
  if (!s.type && !s.has_angle) {
    r.error("HEAD needs pitch=, yaw= and/or roll= (-1..1), or type=\"" + signal_list(/*head_lexemes=*/true) + "\"");
    return false;
  }
  return true;
}

}  // namespace

void read_head(const ElementReader& r, MarkupContext& context) {
  HeadState s;
  const bool ok = read_attributes(r, kHeadAttributes, s, nullptr,
                                  [](const std::string& name, const std::vector<std::string>& known) {
                                    return unknown_attribute_message("HEAD", name, known);
                                  });
  if (!ok || !check_form(r, s) || !require_time_and_duration(r, s.timing)) return;
  if (s.type) {
    append_signal({*s.type, *s.timing.time, *s.timing.duration, s.intensity.value_or(1.0), s.repeat.value_or(1)},
                  Channel::head, r.position(), context.planned);
    return;
  }
  s.movement.channel = Channel::head;
  if (apply_timing(r, s.timing, s.movement)) context.planned.push_back(s.movement);
}

}  // namespace mien::script
