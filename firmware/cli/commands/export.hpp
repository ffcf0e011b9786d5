// `mien export FILE --format F -o OUT`: the frames of `mien frames` in an
// animation tool's format (docs/export.md).
#pragma once
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

namespace mien::cli {

struct ExportCommand {
  CLI::App* app = nullptr;
  std::string file;
  std::string format;
  std::string output;
};

// Adds the subcommand to app; the returned object receives its arguments.
void add_export_command(CLI::App& app, ExportCommand& command);

// Runs it: 0, 1 (could not write), 2 (bad input; diagnostics on err, no file).
int run_export(const ExportCommand& command, std::ostream& err);

}  // namespace mien::cli
