// The CLI's commands as functions (the benchmarks call them in-process).
// Each returns the process exit status: 0, 1 (could not write), 2 (bad
// input: diagnostics on err, nothing written to out).
#pragma once
#include <cstdio>
#include <ostream>
#include <string>

namespace mien::cli {

// `mien frames`: format "csv" or "hash".
int command_frames(const std::string& path, const std::string& format, std::FILE* out, std::ostream& err);
// `mien phonemes`: TSV start, end, phoneme, ipa, viseme.
int command_phonemes(const std::string& path, std::FILE* out, std::ostream& err);
// `mien trace`: per tick, each channel's own value of one parameter, its
// value after the resolver, whether and by whom it was blocked or limited
// (Ψ←, Ψ→), and the final value, as TSV. from/to: decimal seconds, "" for
// the whole run.
struct TraceOptions {
  std::string param;
  std::string from;
  std::string to;
};
int command_trace(const std::string& path, const TraceOptions& options, std::FILE* out, std::ostream& err);
// `mien speak`: the WAV at output, written whole or not at all.
int command_speak(const std::string& path, const std::string& output, std::ostream& err);

}  // namespace mien::cli
