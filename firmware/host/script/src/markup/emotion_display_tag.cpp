// <EMOTIONDISPLAY time= duration= [onset= offset=] Happiness= Sadness= .../>:
// one emotion-channel movement whose targets come from the intensities of
// the six basic emotions (emotion.hpp); names case-insensitive.
#include "mien/script/emotion.hpp"
#include "tags.hpp"
#include "timing.hpp"

namespace mien::script {
namespace {

struct DisplayState {
  MovementTiming timing;
  std::array<bool, kEmotionCount> seen{};
  EmotionIntensities intensities{};
};

constexpr AttributeHandler<DisplayState> kDisplayAttributes[] = {
    {"time", read_time<DisplayState>},
    {"duration", read_duration<DisplayState>},
    {"onset", read_onset<DisplayState>},
    {"offset", read_offset<DisplayState>},
};

// EMOTION="INTENSITY", intensity in [0, 1].
std::optional<bool> read_emotion(const ElementReader& r, const pugi::xml_attribute& a, DisplayState& s) {
  const std::string_view name = a.name();
  const auto e = emotion_by_name(name);
  if (!e) return std::nullopt;
  const auto v = r.number(a, "emotion");
  if (!v) return false;
  const auto i = static_cast<std::size_t>(*e);
  if (s.seen[i]) {
    r.error(a, "emotion '" + std::string(name) + "' is given twice in this EMOTIONDISPLAY");
    return false;
  }
  if (*v < 0 || *v > 1) {
    r.error(a, std::string(name) + "=\"" + a.value() + "\" is out of range: intensities are in [0, 1]");
    return false;
  }
  s.seen[i] = true;
  s.intensities[i] = *v;
  return true;
}

}  // namespace

void read_emotion_display(const ElementReader& r, MarkupContext& context) {
  DisplayState s;
  const bool ok = read_attributes(r, kDisplayAttributes, s, read_emotion,
                                  [](const std::string& name, std::vector<std::string> known) {
                                    for (const char* emotion : kEmotionNames) known.push_back(emotion);
                                    return "unknown EMOTIONDISPLAY attribute or emotion '" + name +
                                           "'; emotions are Happiness, Sadness, Surprise, Fear, Anger, Disgust" +
                                           suggest(name, known);
                                  });
  if (!ok || !require_time_and_duration(r, s.timing)) return;
  PlannedMovement m;
  m.channel = Channel::emotion;
  m.target = emotion_targets(s.intensities);
  if (apply_timing(r, s.timing, m)) context.planned.push_back(m);
}

}  // namespace mien::script
