#include "mien/frontend/commands.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/loop/plan_source.hpp"
#include "mien/firmware/loop/tick_loop.hpp"
#include "mien/frontend/auto_signals.hpp"
#include "mien/frontend/cue_script.hpp"
#include "mien/frontend/generate.hpp"
#include "mien/frontend/script.hpp"
#include "mien/frontend/session.hpp"
#include "mien/frontend/speech_plan.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/speech/wav.hpp"

namespace mien::frontend {
namespace {

bool load(const std::string& path, const SpeechOptions& options, Script& script, SpeechResult& speech, int& exit_code,
          std::ostream& err) {
  LoadedScript loaded;
  exit_code = load_for_run(path, options, loaded, err);
  if (exit_code != kExitOk) return false;
  script = std::move(loaded.script);
  speech = std::move(loaded.speech);
  return true;
}

}  // namespace

int load_for_run(const std::string& path, const SpeechOptions& options, LoadedScript& out, std::ostream& err) {
  if (is_cue_file(path)) return load_cue_for_run(path, out, err);  // compiled: no speech to resolve
  ParseResult parsed = load_script(path);
  if (parsed.errors.empty()) parsed.errors = resolve_speech(parsed.script, options, out.speech);
  if (parsed.errors.empty()) add_auto_signals(parsed.script, out.speech);
  if (parsed.errors.empty()) add_generated_movements(parsed.script);
  if (parsed.errors.empty()) parsed.errors = dry_run(parsed.script);
  if (!parsed.errors.empty()) {
    for (const auto& d : parsed.errors) err << format_diagnostic(path, d) << '\n';
    return kExitBadInput;
  }
  for (const auto& w : parsed.script.warnings) err << w << '\n';
  for (const auto& w : out.speech.warnings) err << w << '\n';
  out.script = std::move(parsed.script);
  return kExitOk;
}

firmware::RunResult play(const Script& script, hal::FrameSink& sink, EngineObserver* observer) {
  auto engine = std::make_unique<firmware::AppEngine>();  // ~52 KiB: not on the stack
  if (!mien::ok(engine->configure(script.config))) {
    firmware::RunResult r;
    r.status = Status::invalid_config;
    return r;
  }
  engine->set_observer(observer);
  const std::vector<mien::MovementSpec> plan = script.movement_plan();
  firmware::ArrayPlanSource source(plan.data(), plan.size(), script.segments.data(), script.segments.size());
  return firmware::run_to_end(*engine, source, script.last_tick, sink);
}

firmware::PacedResult play_paced(const Script& script, hal::FrameSink& sink, hal::Clock& clock) {
  auto engine = std::make_unique<firmware::AppEngine>();
  if (!mien::ok(engine->configure(script.config))) {
    firmware::PacedResult r;
    r.run.status = Status::invalid_config;
    return r;
  }
  const std::vector<mien::MovementSpec> plan = script.movement_plan();
  firmware::ArrayPlanSource source(plan.data(), plan.size(), script.segments.data(), script.segments.size());
  return firmware::run_paced(*engine, source, script.last_tick, sink, clock);
}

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
    err << "mien: internal error: " << mien::status_name(r.status) << " after validation\n";
    return kExitFailure;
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
  // Written next to the target and renamed: never a half-written WAV.
  const std::string partial = output + ".partial";
  if (const auto st = speech::write_wav(partial, speech.track.samples, speech.track.sample_rate); !st) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    err << "mien: cannot write " << output << ": " << st.error().message << '\n';
    return kExitFailure;
  }
  std::error_code ec;
  std::filesystem::rename(partial, output, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    err << "mien: cannot write " << output << ": " << ec.message() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}


}  // namespace mien::frontend
