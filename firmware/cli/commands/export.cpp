#include "commands/export.hpp"
#include "commands/internal_error.hpp"

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include "commands/face_morph.hpp"
#include "mien/exporter/formats.hpp"
#include "mien/compose/session.hpp"
#include "mien/hal/memory_frame_sink.hpp"
#include "mien/hal/whole_file.hpp"

namespace mien::cli {
void add_export_command(CLI::App& app, ExportCommand& command) {
  command.app = app.add_subcommand("export", "write the script's frames for an animation tool (docs/export.md)");
  command.app->add_option("FILE", command.file, "script in the paper's markup")->required();
  std::vector<std::string> names(exporter::kFormatNames.begin(), exporter::kFormatNames.end());
  std::string help;
  for (const auto& n : names) help += (help.empty() ? "" : ", ") + n;
  command.app->add_option("--format", command.format, help)->required()->check(CLI::IsMember(names));
  command.app->add_option("-o,--output", command.output, "the file to write (gltf: .gltf or .glb)")->required();
}

int run_export(const ExportCommand& command, std::ostream& err) {
  const auto format = exporter::format_from_name(command.format, command.output);
  if (!format) {  // CLI11 checked the name already
    err << "mien: error: unknown export format '" << command.format << "'\n";
    return firmware::kExitBadInput;
  }
  compose::LoadedScript loaded;
  if (const int code = compose::load_for_run(command.file, {}, loaded, err); code != firmware::kExitOk) return code;
  hal::MemoryFrameSink sink;
  const firmware::RunResult r = compose::play(loaded.script, sink);
  if (!ok(r.status)) {
    return report_internal_error(r.status, err);
  }
  const int hz = loaded.script.config.tick_hz;
  const bool gltf = *format == exporter::Format::gltf || *format == exporter::Format::glb;
  // glTF carries the simulator's face (its targets from the muscle model).
  const std::string bytes = gltf ? exporter::gltf(sink.frames, hz, simulator_face_meshes(), *format == exporter::Format::glb)
                                 : exporter::write_format(*format, sink.frames, hz);
  std::string why;
  if (!hal::write_file_whole(command.output, bytes, why)) {
    err << "mien: cannot write " << command.output << ": " << why << '\n';
    return firmware::kExitFailure;
  }
  return firmware::kExitOk;
}

}  // namespace mien::cli
