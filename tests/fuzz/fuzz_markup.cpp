// libFuzzer target for the paper's markup (firmware/src/frontend): any bytes
// become a script or diagnostics, never a crash; a script that loads plays.
// The path is load_for_run's (parse, speech, conversational signals,
// generated movements, rehearsal) with one change: utterances that need
// espeak-ng (text=) or read files (textgrid=, rhubarb=, audio=) are dropped
// after parsing (their attributes are still parsed and checked).
// Synthesising per input would be slow (~ms) and depends on the installed
// espeak-ng data; the file readers have their own targets. phones=
// utterances go through the speech plan as in `mien frames`.
// Findings beyond the sanitizers': a diagnostic without a line, column or
// message, and a script the rehearsal admitted that then fails to play.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mien/frontend/auto_signals.hpp"
#include "mien/frontend/generate.hpp"
#include "mien/frontend/script.hpp"
#include "mien/frontend/session.hpp"
#include "mien/frontend/speech_plan.hpp"
#include "mien/hal/frame_sink.hpp"

namespace {

using namespace mien::frontend;

class NullSink final : public mien::hal::FrameSink {
 public:
  bool write(const mien::Frame&) override { return true; }
};

// Longest script played per input: 30 s at 100 Hz (bounded work per input;
// longer scripts are parsed and rehearsed all the same).
constexpr mien::Tick kMaxPlayedTicks = 3000;

void check(const std::vector<Diagnostic>& errors) {
  for (const Diagnostic& d : errors)
    if (d.at.line < 1 || d.at.column < 1 || d.message.empty()) std::abort();
}

bool needs_espeak_or_files(const UtteranceSpec& u) {
  return u.kind != UtteranceSpec::Kind::phones || !u.audio.empty();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ParseResult parsed = parse_script("fuzz.xml", std::string(reinterpret_cast<const char*>(data), size));
  check(parsed.errors);
  if (!parsed.errors.empty()) return 0;
  Script& script = parsed.script;
  std::erase_if(script.utterances, needs_espeak_or_files);
  SpeechResult speech;
  std::vector<Diagnostic> errors = resolve_speech(script, {}, speech);
  check(errors);
  if (!errors.empty()) return 0;
  add_auto_signals(script, speech);
  add_generated_movements(script);
  errors = dry_run(script);
  check(errors);
  if (!errors.empty() || script.last_tick > kMaxPlayedTicks) return 0;
  NullSink sink;
  if (!mien::ok(play(script, sink).status)) std::abort();  // admitted by the rehearsal, so it must play
  return 0;
}
