// Loading a script or cue for a run, and playing a loaded plan.
#include "mien/compose/rehearsal.hpp"
#include "mien/compose/session.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/compose/auto_signals.hpp"
#include "mien/compose/cue_script.hpp"
#include "mien/compose/generate.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"
#include "mien/compose/speech_plan.hpp"
#include "mien/hal/file_sinks.hpp"
#include "mien/speech/wav.hpp"

namespace mien::compose {

using script::Script;

using script::load_script;

using firmware::kExitBadInput;
using firmware::kExitOk;
using script::ParseResult;

namespace {
bool verbose = false;  // set once by the CLI before any load
}  // namespace

void set_verbose(bool on) { verbose = on; }

void print_notes(const std::string& path, const Script& script, std::ostream& err) {
  for (const auto& n : script.notes) err << path << ": note: " << n << '\n';
}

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
  if (verbose) print_notes(path, parsed.script, err);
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

}  // namespace mien::compose
