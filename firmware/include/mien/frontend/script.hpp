// The hosted front-end: reads a script in the paper's flat markup (section 2)
// and turns it into an engine configuration and a plan of movements in ticks.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mien/engine/engine.hpp"

namespace mien::frontend {

struct Diagnostic {
  int line = 1;    // 1-based
  int column = 1;  // 1-based, in characters
  std::string message;
};

struct SourcedMovement {
  MovementSpec spec;
  int line = 1;
  int column = 1;
};

struct Script {
  std::string path;
  EngineConfig config = EngineConfig::at_rate(100);
  bool random_blinks = false;
  bool idle_motion = false;
  bool auto_signals = false;
  // Sorted by start tick (stable: file order among equal starts), all channels.
  std::vector<SourcedMovement> movements;
  Tick last_tick = 0;  // the last tick to output: the end of the last movement
  std::vector<std::string> warnings;
};

struct ParseResult {
  Script script;
  std::vector<Diagnostic> errors;  // empty on success
};

// Parses text (the file's bytes) named path. Never throws on bad input:
// every problem becomes a Diagnostic.
ParseResult parse_script(const std::string& path, std::string text);

// Reads and parses a file; an unreadable file is a Diagnostic at 1:1.
ParseResult load_script(const std::string& path);

// Runs the plan through the engine once without output, so capacity and
// ordering problems surface as diagnostics before any frame is written.
std::vector<Diagnostic> dry_run(const Script& script);

std::string format_diagnostic(const std::string& path, const Diagnostic& d);

}  // namespace mien::frontend
