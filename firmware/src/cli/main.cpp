// mien: the command-line front-end.
//   mien frames FILE [--format csv|hash]   frames of a script on stdout
// Bad input: exit 2, one `FILE:LINE:COL: error: ...` line per problem on
// stderr, nothing on stdout.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mien/firmware/tick_loop.hpp"
#include "mien/frontend/script.hpp"
#include "mien/hal/file_sinks.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

int report(const std::string& path, const std::vector<mien::frontend::Diagnostic>& errors) {
  for (const auto& d : errors) std::cerr << mien::frontend::format_diagnostic(path, d) << '\n';
  return kExitBadInput;
}

// Parses and validates a whole script (including a dry run through the
// engine), so nothing is written unless the run will succeed.
bool load(const std::string& path, mien::frontend::Script& script, int& exit_code) {
  mien::frontend::ParseResult parsed = mien::frontend::load_script(path);
  if (parsed.errors.empty()) parsed.errors = mien::frontend::dry_run(parsed.script);
  if (!parsed.errors.empty()) {
    exit_code = report(path, parsed.errors);
    return false;
  }
  for (const auto& w : parsed.script.warnings) std::cerr << w << '\n';
  script = std::move(parsed.script);
  return true;
}

int run_frames(const std::string& path, const std::string& format) {
  mien::frontend::Script script;
  int code = 0;
  if (!load(path, script, code)) return code;

  auto engine = std::make_unique<mien::Engine<>>();
  if (!mien::ok(engine->configure(script.config))) {
    std::cerr << "mien: internal error: configuration rejected after validation\n";
    return kExitFailure;
  }
  std::vector<mien::MovementSpec> plan;
  plan.reserve(script.movements.size());
  for (const auto& m : script.movements) plan.push_back(m.spec);

  static char buffer[1 << 16];
  std::setvbuf(stdout, buffer, _IOFBF, sizeof buffer);
  mien::firmware::RunResult r;
  if (format == "hash") {
    mien::hal::HashFrameSink sink;
    r = mien::firmware::run_plan(*engine, plan.data(), plan.size(), script.last_tick, &sink);
    if (mien::ok(r.status)) std::printf("%s\n", mien::hal::format_hash(sink.value()).c_str());
  } else {
    mien::hal::CsvFrameSink sink(stdout, script.config.tick_hz);
    if (!sink.write_header()) r.sink_failed = true;
    else r = mien::firmware::run_plan(*engine, plan.data(), plan.size(), script.last_tick, &sink);
  }
  if (!mien::ok(r.status)) {
    std::cerr << "mien: internal error: " << mien::status_name(r.status) << " after validation\n";
    return kExitFailure;
  }
  if (r.sink_failed || std::fflush(stdout) != 0) {
    std::cerr << "mien: cannot write the frames to stdout\n";
    return kExitFailure;
  }
  return 0;
}

}  // namespace

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "mien: fatal: %s\n", what);
  std::abort();
}

int main(int argc, char** argv) {
  CLI::App app{"mien: facial movements from marked-up text (Bui, Heylen & Nijholt)", "mien"};
  app.set_version_flag("--version", "mien 0.1.0");
  app.require_subcommand(1);

  std::string frames_file;
  std::string format = "csv";
  CLI::App* frames = app.add_subcommand("frames", "write the frames of a script to stdout");
  frames->add_option("FILE", frames_file, "script in the paper's markup")->required();
  frames->add_option("--format", format, "csv (one row per tick) or hash (one FNV-1a 64 over all frames)")
      ->check(CLI::IsMember({"csv", "hash"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "mien: error: " << e.what() << "\nRun 'mien --help' for usage.\n";
    return kExitBadInput;
  }
  if (*frames) return run_frames(frames_file, format);
  return kExitBadInput;
}
