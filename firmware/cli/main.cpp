// mien: the command-line front-end.
//   mien frames FILE [--format csv|hash]   frames of a script on stdout
//   mien phonemes FILE                      the phoneme segments as TSV
//   mien speak FILE -o OUT.wav              the speech audio, aligned with the frames
//   mien export FILE --format F -o OUT      the frames for an animation tool (export_command.hpp)
//   mien trace FILE --param NAME [--from S --to S]   one parameter through the resolver, as TSV
//   mien render FILE -o DIR                 the face as PNG frames, contact sheet, audio, video
//   mien plot FILE --params a,b -o F.svg    parameter curves over time (SVG or PNG)
//   mien play FILE                          the face live in a window, with its speech
//   mien stream / devices / board check     hardware outputs (hardware_commands.hpp)
//   mien servo set|sweep|center --board B   servos by hand, to build and calibrate a rig (servo.hpp)
//   mien compile FILE -o OUT.cue            the script as a compiled cue for a board
//   mien serve --headless [--stdio]         a live face: NDJSON requests in, events out (docs/live.md)
// FILE may be a compiled cue wherever a script is read.
// Bad input: exit 2, one `FILE:LINE:COL: error: ...` line per problem on
// stderr, nothing on stdout and no output file.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands/export.hpp"
#include "commands/hardware.hpp"
#include "commands/compile.hpp"
#include "commands/script.hpp"
#include "commands/servo.hpp"
#ifdef MIEN_HAVE_LIVE
#include "commands/serve.hpp"
#endif
#include "commands/sim.hpp"
#include "mien/compose/session.hpp"
#include "mien/firmware/exit_codes.hpp"

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "mien: fatal: %s\n", what);
  std::abort();
}

int main(int argc, char** argv) {
  using mien::firmware::kExitBadInput;
  CLI::App app{"mien: facial movements from marked-up text (Bui, Heylen & Nijholt)", "mien"};
  app.set_version_flag("--version", "mien 0.1.0");
  app.require_subcommand(1);
  // --verbose anywhere on the line (before or after the command's own
  // options): the subcommands made below pass options they lack up to here.
  bool verbose = false;
  app.add_flag("--verbose", verbose, "also print notes, e.g. how many generated movements were dropped (FILE: note: ...)");
  app.fallthrough();

  std::string file;
  std::string format = "csv";
  std::string output;
  CLI::App* frames = app.add_subcommand("frames", "write the frames of a script to stdout");
  frames->add_option("FILE", file, "script in the paper's markup")->required();
  frames->add_option("--format", format, "csv (one row per tick) or hash (one FNV-1a 64 over all frames)")
      ->check(CLI::IsMember({"csv", "hash"}));
  CLI::App* phonemes = app.add_subcommand("phonemes", "write the script's phoneme segments as TSV");
  phonemes->add_option("FILE", file, "script in the paper's markup")->required();
  CLI::App* speak = app.add_subcommand("speak", "write the script's speech as a WAV aligned with the frames");
  speak->add_option("FILE", file, "script in the paper's markup")->required();
  speak->add_option("-o,--output", output, "the WAV file to write")->required();
  mien::cli::ExportCommand export_command;
  mien::cli::add_export_command(app, export_command);

  mien::cli::TraceOptions trace_options;
  CLI::App* trace = app.add_subcommand("trace", "why a parameter did what it did: each channel's value, blocks and Ψ per tick");
  trace->add_option("FILE", file, "script in the paper's markup")->required();
  trace->add_option("--param", trace_options.param, "the parameter, as `mien frames` names its columns")->required();
  trace->add_option("--from", trace_options.from, "first time to show, seconds");
  trace->add_option("--to", trace_options.to, "last time to show, seconds");
  mien::cli::RenderCommand render(app);
  mien::cli::PlotCommand plot(app);
  mien::cli::PlayCommand play(app);

  mien::cli::HardwareCommands hardware;  // stream, devices, board check
  mien::cli::register_hardware_commands(app, hardware);
  mien::cli::ServoCommand servo;
  mien::cli::add_servo_command(app, servo);
  CLI::App* compile = app.add_subcommand("compile", "compile a script into a cue (docs/cue-format.md) for a board");
  compile->add_option("FILE", file, "script in the paper's markup")->required();
  compile->add_option("-o,--output", output, "the cue file to write")->required();

#ifdef MIEN_HAVE_LIVE
  mien::cli::ServeCommand serve;
  mien::cli::add_serve_command(app, serve);
#endif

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
  mien::compose::set_verbose(verbose);
  static char buffer[1 << 16];
  std::setvbuf(stdout, buffer, _IOFBF, sizeof buffer);
  if (*frames) return mien::cli::command_frames(file, format, stdout, std::cerr);
  if (*phonemes) return mien::cli::command_phonemes(file, stdout, std::cerr);
  if (*trace) return mien::cli::command_trace(file, trace_options, stdout, std::cerr);
  if (*speak) return mien::cli::command_speak(file, output, std::cerr);
  if (*export_command.app) return mien::cli::run_export(export_command, std::cerr);
  if (render.chosen()) return render.run(std::cout, std::cerr);
  if (plot.chosen()) return plot.run(std::cerr);
  if (play.chosen()) return play.run(std::cout, std::cerr);
  if (const int code = mien::cli::run_hardware_commands(hardware); code >= 0) return code;
  if (const int code = mien::cli::run_servo_command(servo); code >= 0) return code;
  if (*compile) return mien::cli::command_compile(file, output, std::cerr);
#ifdef MIEN_HAVE_LIVE
  if (*serve.app) return mien::cli::run_serve(serve, std::cerr);
#endif
  return kExitBadInput;
}
