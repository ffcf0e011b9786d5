// <BLINK time= [duration=]/>: a forced blink on the manipulator channel
// (both eyelids closed by orbicularis oculi palpebralis; the shape is
// signals.cpp's: a fast close, a slower opening).
#include "signal_attributes.hpp"
#include "tags.hpp"
#include "timing.hpp"

namespace mien::script {
namespace {

// reference-data.md "Blinks": closing ≈ 100 ms, reopening 150–250 ms.
constexpr Nanoseconds kDefaultBlink = 3 * kNsPerSecond / 10;
// Longer than this is an eye closure, not a blink: a MOVEMENT says that.
constexpr Nanoseconds kLongestBlink = kNsPerSecond;

struct BlinkState {
  MovementTiming timing;
};

constexpr AttributeHandler<BlinkState> kBlinkAttributes[] = {
    {"time", read_time<BlinkState>},
    {"duration", read_duration<BlinkState>},
};

}  // namespace

void read_blink(const ElementReader& r, MarkupContext& context) {
  BlinkState s;
  const bool ok = read_attributes(r, kBlinkAttributes, s, nullptr,
                                  [](const std::string& name, const std::vector<std::string>& known) {
                                    return unknown_attribute_message("BLINK", name, known);
                                  });
  if (!ok) return;
  if (!s.timing.time) {
    r.error("BLINK needs time=\"SECONDS\" (when the eyes start to close)");
    return;
  }
  const Nanoseconds duration = s.timing.duration.value_or(kDefaultBlink);
  if (duration > kLongestBlink) {
    r.error("a blink lasts at most 1 s (this one " + format_number(ns_to_seconds(duration)) +
            " s); close the eyes with a MOVEMENT of orbicularis_oculi_palpebralis instead");
    return;
  }
  append_signal({SignalType::blink, *s.timing.time, duration, 1.0, 1}, Channel::manipulator, r.position(),
                context.planned);
}

}  // namespace mien::script
