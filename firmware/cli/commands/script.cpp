// `mien frames`, `mien phonemes`, `mien speak`: a script (or cue) loaded
// and played, its frames, segments or speech written.
#include "commands/script.hpp"
#include "commands/internal_error.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "mien/compose/session.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/speech/wav.hpp"

namespace mien::cli {

using compose::play;
using compose::SpeechOptions;
using compose::SpeechResult;
using firmware::kExitFailure;
using firmware::kExitOk;
using script::Script;

namespace {

bool load(const std::string& path, const SpeechOptions& options, Script& script, SpeechResult& speech, int& exit_code,
          std::ostream& err) {
  compose::LoadedScript loaded;
  exit_code = compose::load_for_run(path, options, loaded, err);
  if (exit_code != kExitOk) return false;
  script = std::move(loaded.script);
  speech = std::move(loaded.speech);
  return true;
}

}  // namespace

int command_frames(const std::string& path, const std::string& format, std::FILE* out, std::ostream& err) {
  Script script;
  SpeechResult speech;
  int code = kExitOk;
  if (!load(path, {}, script, speech, code, err)) return code;

  mien::firmware::RunResult r;
  if (format == "hash") {
    mien::hal::HashFrameSink sink;
    r = play(script, sink);
    if (mien::ok(r.status)) std::fprintf(out, "%s\n", mien::hal::format_hash(sink.value()).c_str());
  } else {
    mien::hal::CsvFrameSink sink(out, script.config.tick_hz);
    if (!sink.write_header()) r.sink_failed = true;
    else r = play(script, sink);
  }
  if (!mien::ok(r.status)) {
    return report_internal_error(r.status, err);
  }
  if (r.sink_failed || std::fflush(out) != 0) {
    err << "mien: cannot write the frames to stdout\n";
    return kExitFailure;
  }
  return kExitOk;
}

int command_phonemes(const std::string& path, std::FILE* out, std::ostream& err) {
  Script script;
  SpeechResult speech;
  int code = kExitOk;
  SpeechOptions options;
  options.mnemonics = true;
  if (!load(path, options, script, speech, code, err)) return code;
  std::string text = "start\tend\tphoneme\tipa\tviseme\n";
  char times[64];
  for (const auto& u : speech.utterances) {
    for (const auto& s : u.segments) {
      std::snprintf(times, sizeof times, "%.6f\t%.6f\t", s.start_s, s.end_s);
      text += times;
      text += s.phoneme.empty() ? "_" : s.phoneme;
      text += '\t';
      text += s.ipa.empty() ? "_" : s.ipa;
      text += '\t';
      text += speech::viseme_label(s);
      text += '\n';
    }
  }
  if (std::fwrite(text.data(), 1, text.size(), out) != text.size() || std::fflush(out) != 0) {
    err << "mien: cannot write to stdout\n";
    return kExitFailure;
  }
  return kExitOk;
}

int command_speak(const std::string& path, const std::string& output, std::ostream& err) {
  Script script;
  SpeechResult speech;
  int code = kExitOk;
  SpeechOptions options;
  options.audio = true;
  if (!load(path, options, script, speech, code, err)) return code;
  // Written whole or not at all: never a half-written WAV.
  if (const auto st = speech::write_wav(output, speech.track.samples, speech.track.sample_rate); !st) {
    err << "mien: " << st.error().message << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace mien::cli
