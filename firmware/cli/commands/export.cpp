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
