// `mien export FILE --format F -o OUT`: the frames of `mien frames` in an
// animation tool's format (docs/export.md). Its options are registered in
// main.cpp, the only source that compiles CLI11 (docs/performance.md).
#pragma once
#include <ostream>
#include <string>

namespace mien::cli {

struct ExportCommand {
  std::string file;
  std::string format;
  std::string output;
};

// Runs it: 0, 1 (could not write), 2 (bad input; diagnostics on err, no file).
int run_export(const ExportCommand& command, std::ostream& err);

}  // namespace mien::cli
