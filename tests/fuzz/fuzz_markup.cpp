// libFuzzer target for the paper's markup (firmware/host/script): any bytes
// become a script or diagnostics, never a crash; a script that loads plays.
// The path is load_for_run's (parse, speech, conversational signals,
// generated movements, rehearsal) with one change: utterances that need
// espeak-ng (text=) or read files (textgrid=, rhubarb=, audio=) are dropped
// after parsing (their attributes are still parsed and checked).
// Synthesising per input would be slow (~ms) and depends on the installed
// espeak-ng data; the file readers have their own targets. phones=
// utterances go through the speech plan as in `mien frames`.
// Findings beyond the sanitizers': a diagnostic without a line, column or
// message; a script the rehearsal admitted that then fails to play; and
// for a played script, `mien compile` then `mien frames FILE.cue`: the cue
// must load and give the same frames (hash) as the script.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "mien/cue/encoder.hpp"
#include "mien/compose/auto_signals.hpp"
#include "mien/compose/cue_script.hpp"
#include "mien/compose/generate.hpp"
#include "mien/compose/rehearsal.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/hal/frame_sink.hpp"

namespace {

using namespace mien::script;
using namespace mien::compose;
using mien::Diagnostic;

// Longest script played per input: 30 s at 100 Hz (bounded work per input;
// longer scripts are parsed and rehearsed all the same).
constexpr mien::Tick kMaxPlayedTicks = 3000;

void check(const std::vector<Diagnostic>& errors) {
  for (const Diagnostic& d : errors)
    if (d.at.line < 1 || d.at.column < 1 || d.message.empty()) std::abort();
}

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_markup: %s\n", what.c_str());
  std::abort();
}

// The script compiled as `mien compile` does, the cue loaded from a file as
// `mien frames FILE.cue` does: the same frames as the script's.
void check_cue_round_trip(const Script& script, std::uint64_t script_hash) {
  const mien::cue::CuePlan plan = cue_plan_of(script);
  // The host's engine holds more than a board's: a plan may not fit the
  // default engine the cue is measured on; `mien compile` reports that as
  // bad input (invalid_config: Dmin- beyond its lookahead; capacity_exceeded).
  // Anything else would be an internal error.
  const mien::Result<mien::cue::Needs> needs = mien::cue::measure_needs(plan);
  if (!needs) {
    const mien::Status needed = needs.error();
    if (needed == mien::Status::invalid_config || needed == mien::Status::capacity_exceeded) return;
    finding(std::string("measure_needs: ") + mien::status_name(needed));
  }
  const mien::Expected<std::vector<std::uint8_t>> encoded = mien::cue::encode_cue(plan, *needs);
  if (!encoded) return;  // outside the cue format's range: `mien compile` says so (exit 2)
  const std::vector<std::uint8_t>& bytes = *encoded;
  static const std::string path = "/tmp/fuzz_markup-" + std::to_string(::getpid()) + ".cue";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  LoadedScript cue;
  std::ostringstream err;
  const int loaded = load_for_run(path, {}, cue, err);
  std::remove(path.c_str());  // one scratch file per input, none left behind
  if (loaded != mien::firmware::kExitOk) finding("the compiled cue does not load: " + err.str());
  mien::hal::HashFrameSink sink;
  if (!mien::ok(play(cue.script, sink).status)) finding("the compiled cue does not play");
  if (sink.value() != script_hash) finding("the compiled cue gives other frames than the script");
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
  mien::hal::HashFrameSink sink;
  if (!mien::ok(play(script, sink).status)) finding("a script the rehearsal admitted does not play");
  check_cue_round_trip(script, sink.value());
  return 0;
}
