// The CLI's commands as functions (the benchmarks call them in-process).
// Each returns the process exit status: 0, 1 (could not write), 2 (bad
// input: diagnostics on err, nothing written to out).
#pragma once
#include <cstdio>
#include <ostream>
#include <string>

namespace mien::frontend {

// `mien frames`: format "csv" or "hash".
int command_frames(const std::string& path, const std::string& format, std::FILE* out, std::ostream& err);
// `mien phonemes`: TSV start, end, phoneme, ipa, viseme.
int command_phonemes(const std::string& path, std::FILE* out, std::ostream& err);
// `mien speak`: the WAV at output, written whole or not at all.
int command_speak(const std::string& path, const std::string& output, std::ostream& err);

}  // namespace mien::frontend
