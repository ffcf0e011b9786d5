#include "timing.hpp"

#include <algorithm>
#include <string>
#include <string_view>

namespace mien::script {

namespace {

// A whole number of 100 or more, written without a point: how milliseconds
// look when someone writes them where seconds go (duration="300").
bool looks_like_milliseconds(std::string_view text) {
  text = trim(text);
  if (text.size() < 3 || text.size() > 9) return false;
  return std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }) && text[0] != '0';
}

std::string as_seconds(std::string_view milliseconds) {
  return format_number(static_cast<double>(std::stoll(std::string(trim(milliseconds)))) / 1000.0);
}

// The longest time, duration, onset or offset read as seconds without a
// word when it looks like milliseconds: an hour (a long show, a long
// display). Beyond it the value is refused as milliseconds.
constexpr double kPlausibleSeconds = 3600;

// One rule for time=, duration=, onset= and offset=: a whole number of 100
// or more, written without a point, may be milliseconds. Up to an hour it
// is read as seconds with a warning naming the other reading; above, it is
// refused (write N.0 to mean seconds). False when refused.
bool check_milliseconds(const ElementReader& r, const pugi::xml_attribute& a) {
  const std::string_view name = a.name();
  if (!looks_like_milliseconds(a.value())) return true;
  const std::string value(trim(a.value()));
  const double seconds = static_cast<double>(std::stoll(value));
  const std::string other = std::string(name) + "=\"" + as_seconds(a.value()) + "\"";
  if (seconds <= kPlausibleSeconds) {
    r.warning(a, std::string(name) + "=\"" + value + "\" is " + value + " s (" + format_number(seconds / 60) +
                     " min); if you meant milliseconds, write " + other + " (write " + value + ".0 to say seconds)");
    return true;
  }
  r.error(a, std::string(name) + "=\"" + value + "\" is " + value + " s, over an hour: likely milliseconds; did you mean " +
                 other + "? (write " + value + ".0 if you mean seconds)");
  return false;
}

// " Or did you mean onset="0.3"?" when that attribute looks like milliseconds.
std::string milliseconds_hint(const ElementReader& r, const char* name) {
  const pugi::xml_attribute a = r.node().attribute(name);
  if (!a || !looks_like_milliseconds(a.value())) return "";
  return std::string(" Or did you mean ") + name + "=\"" + as_seconds(a.value()) + "\"?";
}

}  // namespace

bool read_timing_field(const ElementReader& r, const pugi::xml_attribute& a, std::optional<Nanoseconds>& slot) {
  const std::string_view name = a.name();
  slot = r.seconds(a, r.tag() + " attribute");
  if (!slot) return false;
  if (*slot < 0) {
    r.error(a, std::string(name) + " must not be negative (" + a.value() + " s)");
    return false;
  }
  if (name == "duration" && *slot == 0) {
    r.error(a, "duration must be greater than 0 s");
    return false;
  }
  if (!check_milliseconds(r, a)) {
    slot.reset();
    return false;
  }
  return true;
}

bool require_time_and_duration(const ElementReader& r, const MovementTiming& timing) {
  if (!timing.time) {
    r.error(r.tag() + " needs time=\"SECONDS\" (its start)");
    return false;
  }
  if (!timing.duration) {
    r.error(r.tag() + " needs duration=\"SECONDS\"");
    return false;
  }
  return true;
}

bool apply_timing(const ElementReader& r, const MovementTiming& timing, PlannedMovement& m) {
  const Nanoseconds duration = *timing.duration;
  const Nanoseconds fallback = std::min<Nanoseconds>(3 * kNsPerSecond / 10, duration / 3);
  m.time = *timing.time;
  m.duration = duration;
  m.onset = timing.onset ? *timing.onset
                         : std::min(fallback, timing.offset ? std::max<Nanoseconds>(0, duration - *timing.offset)
                                                            : fallback);
  m.offset = timing.offset ? *timing.offset : std::max<Nanoseconds>(0, std::min(fallback, duration - m.onset));
  if (const bool onset_alone = timing.onset && *timing.onset > duration;
      onset_alone || (timing.offset && *timing.offset > duration)) {
    r.error(std::string(onset_alone ? "onset" : "offset") + " (" +
            format_number(ns_to_seconds(onset_alone ? m.onset : m.offset)) +
            " s) is longer than the whole movement (duration " + format_number(ns_to_seconds(duration)) +
            " s): onset and offset are the rise and the release within the duration; shorten it or lengthen the "
            "duration (were duration and " + (onset_alone ? "onset" : "offset") + " swapped?" +
            milliseconds_hint(r, onset_alone ? "onset" : "offset") + ")");
    return false;
  }
  if (m.onset + m.offset > m.duration) {
    r.error("onset + offset (" + format_number(ns_to_seconds(m.onset)) + " + " +
            format_number(ns_to_seconds(m.offset)) + " s) is longer than the duration (" +
            format_number(ns_to_seconds(m.duration)) + " s); shorten them or lengthen the movement");
    return false;
  }
  m.at = r.position();
  return true;
}

}  // namespace mien::script
