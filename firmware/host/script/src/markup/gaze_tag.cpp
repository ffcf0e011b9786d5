// <GAZE time= duration= yaw= pitch= [onset= offset=]/>: where the eyes look,
// on the gaze channel; eye_yaw and eye_pitch are signed, −1..1 of their range.
#include "signal_attributes.hpp"
#include "tags.hpp"
#include "timing.hpp"

namespace mien::script {
namespace {

struct GazeState {
  MovementTiming timing;
  PlannedMovement movement;
  bool has_angle = false;
};

bool read_yaw(const ElementReader& r, const pugi::xml_attribute& a, GazeState& s) {
  s.has_angle = true;
  return read_angle(r, a, Param::eye_yaw, s.movement.target);
}
bool read_pitch(const ElementReader& r, const pugi::xml_attribute& a, GazeState& s) {
  s.has_angle = true;
  return read_angle(r, a, Param::eye_pitch, s.movement.target);
}

constexpr AttributeHandler<GazeState> kGazeAttributes[] = {
    {"time", read_time<GazeState>},   {"duration", read_duration<GazeState>},
    {"yaw", read_yaw},                {"pitch", read_pitch},
    {"onset", read_onset<GazeState>}, {"offset", read_offset<GazeState>},
};

}  // namespace

void read_gaze(const ElementReader& r, MarkupContext& context) {
  GazeState s;
  const bool ok = read_attributes(r, kGazeAttributes, s, nullptr,
                                  [](const std::string& name, const std::vector<std::string>& known) {
                                    return unknown_attribute_message("GAZE", name, known);
                                  });
  if (!ok) return;
  if (!s.has_angle) {
    r.error("GAZE needs yaw=\"-1..1\" and/or pitch=\"-1..1\" (where the eyes look)");
    return;
  }
  if (!require_time_and_duration(r, s.timing)) return;
  s.movement.channel = Channel::gaze;
  if (apply_timing(r, s.timing, s.movement)) context.planned.push_back(s.movement);
}

}  // namespace mien::script
