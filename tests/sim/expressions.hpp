// The seven states the expression tests and the expression sheet look at:
// rest and the six emotion displays at full intensity, each played through
// the front-end and the engine as `<EMOTIONDISPLAY time="0" duration="2"
// Happiness="1.0"/>` and taken at its apex (1 s, the middle of the plateau),
// so what is tested is what `mien render` shows.
#pragma once
#include <string>
#include <vector>

#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "mien/hal/sim_sink.hpp"
#include "mien/sim/deform.hpp"

namespace mien::sim::test {

struct Expression {
  const char* name;     // lower case: the label on the sheet
  const char* emotion;  // the EMOTIONDISPLAY attribute, nullptr for rest
};

inline constexpr Expression kExpressions[] = {
    {"rest", nullptr},        {"happiness", "Happiness"}, {"sadness", "Sadness"}, {"surprise", "Surprise"},
    {"fear", "Fear"},         {"anger", "Anger"},         {"disgust", "Disgust"},
};

// The parameters at the display's apex; false and a message on a problem.
inline bool expression_params(const Expression& e, Params& out, std::string& error) {
  constexpr int kTickHz = 100, kApexTick = 100;  // 1 s into the 2 s display
  std::string markup = "<CONFIG tick_hz=\"" + std::to_string(kTickHz) +
                       "\" random_blinks=\"off\" idle_motion=\"off\" auto_signals=\"off\"/>\n";
  // Rest: a display of nothing long enough to give the same number of frames.
  markup += e.emotion ? std::string("<EMOTIONDISPLAY time=\"0\" duration=\"2\" ") + e.emotion + "=\"1.0\"/>\n"
                      : std::string("<MOVEMENT channel=\"emotion\" time=\"0\" duration=\"2\" masseter=\"0\"/>\n");
  auto parsed = script::parse_script("expression.xml", markup);
  if (!parsed.errors.empty()) {
    error = parsed.errors[0].message;
    return false;
  }
  compose::SpeechResult speech;
  if (!compose::resolve_speech(parsed.script, {}, speech).empty()) {
    error = "speech";
    return false;
  }
  hal::MemoryFrameSink sink;
  if (compose::play(parsed.script, sink).status != Status::ok || sink.frames.size() <= kApexTick) {
    error = "play";
    return false;
  }
  out = hal::frame_values(sink.frames[kApexTick]);
  return true;
}

}  // namespace mien::sim::test
