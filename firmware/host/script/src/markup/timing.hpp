// time=, duration=, onset=, offset=: the attributes every movement tag
// shares, their checks and their defaults.
#pragma once
#include <optional>

#include "element_reader.hpp"

namespace mien::script {

struct MovementTiming {
  std::optional<Nanoseconds> time, duration, onset, offset;
};

// Reads seconds into slot: not negative; a duration also not 0.
bool read_timing_field(const ElementReader& r, const pugi::xml_attribute& a, std::optional<Nanoseconds>& slot);

// Table handlers for any State with a `MovementTiming timing` member.
template <class State>
bool read_time(const ElementReader& r, const pugi::xml_attribute& a, State& s) {
  return read_timing_field(r, a, s.timing.time);
}
template <class State>
bool read_duration(const ElementReader& r, const pugi::xml_attribute& a, State& s) {
  return read_timing_field(r, a, s.timing.duration);
}
template <class State>
bool read_onset(const ElementReader& r, const pugi::xml_attribute& a, State& s) {
  return read_timing_field(r, a, s.timing.onset);
}
template <class State>
bool read_offset(const ElementReader& r, const pugi::xml_attribute& a, State& s) {
  return read_timing_field(r, a, s.timing.offset);
}

// "TAG needs time=..." / "TAG needs duration=..." (one error at most);
// false if either is missing.
bool require_time_and_duration(const ElementReader& r, const MovementTiming& timing);

// Fills m's times from timing (time and duration present): onset and offset
// default to 0.3 s, or a third of a shorter movement, and never more than
// what the other one (when given) leaves of the duration. False, with the
// error at the tag, when onset + offset exceed the duration.
bool apply_timing(const ElementReader& r, const MovementTiming& timing, PlannedMovement& m);

}  // namespace mien::script
