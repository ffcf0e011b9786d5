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
// Every command's options are registered here: this is the only source that
// compiles CLI11, which costs about 8 s of CPU in each source including it at
// -O2 (docs/performance.md); the commands take plain option structs.
// Bad input: exit 2, one `FILE:LINE:COL: error: ...` line per problem on
// stderr, nothing on stdout and no output file.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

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
#include "mien/exporter/formats.hpp"
#include "mien/firmware/exit_codes.hpp"

extern "C" [[noreturn]] void mien_fatal(const char* what) {
  std::fprintf(stderr, "mien: fatal: %s\n", what);
  std::abort();
}

namespace {

using namespace mien::cli;

CLI::App* add_export(CLI::App& app, ExportCommand& c) {
  CLI::App* a = app.add_subcommand("export", "write the script's frames for an animation tool (docs/export.md)");
  a->add_option("FILE", c.file, "script in the paper's markup")->required();
  std::vector<std::string> names(mien::exporter::kFormatNames.begin(), mien::exporter::kFormatNames.end());
  std::string help;
  for (const auto& n : names) help += (help.empty() ? "" : ", ") + n;
  a->add_option("--format", c.format, help)->required()->check(CLI::IsMember(names));
  a->add_option("-o,--output", c.output, "the file to write (gltf: .gltf or .glb)")->required();
  return a;
}

struct SimApps {
  CLI::App *render = nullptr, *plot = nullptr, *play = nullptr;
  CLI::Option *render_size = nullptr, *play_size = nullptr;
};

void add_sim(CLI::App& app, RenderOptions& r, PlotOptions& p, PlayOptions& l, SimApps& s) {
  s.render = app.add_subcommand("render", "render the script's face to PNG frames, a contact sheet, audio and video");
  s.render->add_option("FILE", r.file, "script in the paper's markup")->required();
  s.render->add_option("-o,--output", r.dir, "directory to write into (created if missing)")->required();
  s.render_size = s.render->add_option("--size", r.size, "frame size WIDTHxHEIGHT (default 640x480)");
  s.render->add_option("--fps", r.fps, "frames per second (default: one frame per tick)")->check(CLI::Range(1u, 1000u));
  s.render->add_option("--contact-frames", r.contact_frames, "frames on the contact sheet (default 12)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{60}));
  s.render->add_option("--board", r.board, "preview a rig instead: rpi-led-face (LED modules), hid-servo-head (servo gauges)");
  s.render->add_flag("--stills", r.stills, "one labelled still per event at its apex, and DIR/sheet.png");

  s.plot = app.add_subcommand("plot", "plot parameter curves of a script over time (SVG or PNG)");
  s.plot->add_option("FILE", p.file, "script in the paper's markup")->required();
  s.plot->add_option("--params", p.params, "comma-separated parameter names, e.g. zygomatic_major_l,masseter")->required();
  s.plot->add_option("-o,--output", p.output, "the figure: NAME.svg or NAME.png")->required();
  s.plot->add_option("--size", p.size, "figure size WIDTHxHEIGHT (default 900x420)");
  s.plot->add_option("--trace", p.trace, "shade where the resolver blocked or limited this parameter (mien trace's view)");

  s.play = app.add_subcommand("play", "show the script's face live in a window, with its speech");
  s.play->add_option("FILE", l.file, "script in the paper's markup")->required();
  s.play_size = s.play->add_option("--size", l.size, "window size WIDTHxHEIGHT (default 640x480)");
  s.play->add_option("--quit-after", l.quit_after, "close the window after this many seconds")->check(CLI::PositiveNumber);
  s.play->add_flag("--exit-at-end", l.exit_at_end, "close the window when the script ends");
  s.play->add_flag("--report", l.report, "print the window size, frames presented and clock on exit");
}

// --capture, --realtime and --require-hardware, as stream and servo take them;
// device: what --require-hardware waits for.
void add_rig_output(CLI::App* a, RigOutput& o, const std::string& capture_help, const std::string& device) {
  a->add_option("--capture", o.capture, capture_help);
  a->add_flag("--realtime", o.realtime, "pace a capture in real time (default: simulated time)");
  a->add_flag("--require-hardware", o.require_hardware, "exit 1 if the " + device + " is absent instead of waiting");
}

struct HardwareApps {
  CLI::App *stream = nullptr, *devices = nullptr, *board_check = nullptr;
};

void add_hardware(CLI::App& app, HardwareCommands& c, HardwareApps& h) {
  h.stream = app.add_subcommand("stream", "play a script in real time through a board's output (HID servos, LED face)");
  h.stream->add_option("FILE", c.file, "script in the paper's markup")->required();
  h.stream->add_option("--board", c.output.board, "board name (boards/NAME/board.toml) or a board.toml path (default sim)");
  add_rig_output(h.stream, c.output, "write what would go to the hardware to this file instead (HID reports or GPIO changes)",
                 "device");
  h.devices = app.add_subcommand("devices", "list HID devices, GPIO chips with their named lines, Maestro serial ports, I2C buses and SPI devices");
  CLI::App* board = app.add_subcommand("board", "board files");
  h.board_check = board->add_subcommand("check", "validate a board.toml");
  h.board_check->add_option("FILE", c.file, "the board.toml")->required();
  board->require_subcommand(1);
}

struct ServoApps {
  CLI::App *servo = nullptr, *set = nullptr, *sweep = nullptr, *center = nullptr;
};

void add_servo_common(CLI::App* a, ServoCommand& c) {
  a->add_option("--board", c.output.board, "the servo board (a name under boards/rigs, or a board.toml)")->required();
  add_rig_output(a, c.output, "write what would go to the controller to this file instead", "controller");
}

void add_servo(CLI::App& app, ServoCommand& c, ServoApps& s) {
  s.servo = app.add_subcommand("servo", "move servos by hand to build and calibrate a rig (within its limits and speed)");
  s.servo->require_subcommand(1);
  s.set = s.servo->add_subcommand("set", "move one servo to a pulse and hold it there");
  add_servo_common(s.set, c);
  s.set->add_option("CHANNEL", c.channel, "channel number or servo name")->required();
  s.set->add_option("PULSE_US", c.pulse_us, "the pulse, whole microseconds within the servo's limits")->required();
  s.set->add_option("--hold", c.hold_s, "seconds to hold it after it arrived (default 1)")->check(CLI::Range(0.0, 600.0));
  s.sweep = s.servo->add_subcommand("sweep", "move one servo slowly from neutral to min, to max and back, to find its end stops");
  add_servo_common(s.sweep, c);
  s.sweep->add_option("CHANNEL", c.channel, "channel number or servo name")->required();
  s.sweep->add_option("--speed", c.speed_us_per_s, "us/s (default 200; never above the servo's own limit)")
      ->check(CLI::Range(1u, 100000u));
  s.center = s.servo->add_subcommand("center", "every servo to its neutral pulse");
  add_servo_common(s.center, c);
  s.center->add_option("--hold", c.hold_s, "seconds to hold (default 1)")->check(CLI::Range(0.0, 600.0));
}

#ifdef MIEN_HAVE_LIVE
CLI::App* add_serve(CLI::App& app, ServeCommand& c) {
  CLI::App* a = app.add_subcommand("serve", "a live face: requests (say, markup, look, interrupt, state) in, events out, as NDJSON");
  a->add_option("--board", c.board, "the board to play to: sim (its window, or --headless), or a rig as for stream (default sim)");
  a->add_option("--capture", c.capture, "a rig's output (HID reports, GPIO changes, serial or I2C bytes) to FILE instead of the hardware");
  a->add_flag("--require-hardware", c.require_hardware, "exit 1 if the rig's device is absent instead of waiting");
  a->add_flag("--no-audio", c.no_audio, "say plays no sound (default: espeak-ng's samples to the sound device)");
  a->add_flag("--stdio", c.stdio, "requests on stdin, events on stdout (the default)");
  a->add_option("--listen", c.listen, "ADDRESS:PORT for TCP (NDJSON) and WebSocket clients; 127.0.0.1 unless --token");
  a->add_option("--token", c.token, "FILE holding the secret each connection must send first (needed off loopback)");
  a->add_flag("--headless", c.headless, "no window: frames only to --frames and subscribers");
  a->add_option("--record", c.record, "write every request with its tick to FILE, for --replay");
  a->add_option("--replay", c.replay, "play a recorded session as fast as the engine goes (the same frames)");
  a->add_option("--frames", c.frames, "write every frame shown to FILE as `mien frames` CSV");
  a->add_option("--seed", c.seed, "the engine's random generators, as CONFIG seed");
  a->add_option("--tick-hz", c.tick_hz, "ticks per second, as CONFIG tick_hz")->check(CLI::Range(10, 1000));
  a->add_flag("--no-auto-signals", c.no_auto_signals, "no conversational signals from the words spoken");
  a->add_flag("--no-idle", c.no_idle, "no blinks, gaze or head drift of the face's own between and around requests");
  a->add_option("--realtime", c.realtime,
                "auto: the tick thread SCHED_FIFO and memory locked when the OS allows, else a note; on: exit 2 if "
                "refused; off (default auto; docs/live.md, \"Real time\")")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  return a;
}
#endif

// The value paired with the first of the apps that was given, or none.
template <typename E>
E chosen(std::initializer_list<std::pair<const CLI::App*, E>> apps, E none) {
  for (const auto& [a, which] : apps)
    if (*a) return which;
  return none;
}

// After parsing: which hardware and servo subcommand was given.
void note_choices(const HardwareApps& h, const ServoApps& s, HardwareCommands& hardware, ServoCommand& servo) {
  using HW = HardwareCommands::Which;
  hardware.which = chosen<HW>({{h.stream, HW::stream}, {h.devices, HW::devices}, {h.board_check, HW::board_check}}, HW::none);
  using SV = ServoCommand::Which;
  servo.which = chosen<SV>({{s.set, SV::set}, {s.sweep, SV::sweep}, {s.center, SV::center}}, SV::none);
}

// Parses the command line: -1 when a command is to run, else the exit status
// (help or the version printed: 0; a parse error: 2, said in one line).
int parse_command_line(CLI::App& app, int argc, char** argv) {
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
    return mien::firmware::kExitBadInput;
  }
  return -1;
}

}  // namespace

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
  ExportCommand export_command;
  CLI::App* export_app = add_export(app, export_command);

  mien::cli::TraceOptions trace_options;
  CLI::App* trace = app.add_subcommand("trace", "why a parameter did what it did: each channel's value, blocks and Ψ per tick");
  trace->add_option("FILE", file, "script in the paper's markup")->required();
  trace->add_option("--param", trace_options.param, "the parameter, as `mien frames` names its columns")->required();
  trace->add_option("--from", trace_options.from, "first time to show, seconds");
  trace->add_option("--to", trace_options.to, "last time to show, seconds");
  RenderOptions render;
  PlotOptions plot;
  PlayOptions play;
  SimApps sim;
  add_sim(app, render, plot, play, sim);

  HardwareCommands hardware;  // stream, devices, board check
  HardwareApps hardware_apps;
  add_hardware(app, hardware, hardware_apps);
  ServoCommand servo;
  ServoApps servo_apps;
  add_servo(app, servo, servo_apps);
  CLI::App* compile = app.add_subcommand("compile", "compile a script into a cue (docs/cue-format.md) for a board");
  compile->add_option("FILE", file, "script in the paper's markup")->required();
  compile->add_option("-o,--output", output, "the cue file to write")->required();

#ifdef MIEN_HAVE_LIVE
  ServeCommand serve;
  CLI::App* serve_app = add_serve(app, serve);
#endif

  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  mien::compose::set_verbose(verbose);
  render.size_given = sim.render_size->count() > 0;
  play.size_given = sim.play_size->count() > 0;
  note_choices(hardware_apps, servo_apps, hardware, servo);
  static char buffer[1 << 16];
  std::setvbuf(stdout, buffer, _IOFBF, sizeof buffer);
  if (*frames) return mien::cli::command_frames(file, format, stdout, std::cerr);
  if (*phonemes) return mien::cli::command_phonemes(file, stdout, std::cerr);
  if (*trace) return mien::cli::command_trace(file, trace_options, stdout, std::cerr);
  if (*speak) return mien::cli::command_speak(file, output, std::cerr);
  if (*export_app) return run_export(export_command, std::cerr);
  if (*sim.render) return run_render(render, std::cout, std::cerr);
  if (*sim.plot) return run_plot(plot, std::cerr);
  if (*sim.play) return run_play(play, std::cout, std::cerr);
  if (const int code = mien::cli::run_hardware_commands(hardware); code >= 0) return code;
  if (const int code = mien::cli::run_servo_command(servo); code >= 0) return code;
  if (*compile) return mien::cli::command_compile(file, output, std::cerr);
#ifdef MIEN_HAVE_LIVE
  if (*serve_app) return run_serve(serve, std::cerr);
#endif
  return kExitBadInput;
}
