// The hosted side of the one error idiom (docs/errors.md): the diagnostic
// every reader of user input reports (scripts, TextGrids, Rhubarb cues,
// phones="...", board files, WAVs, cues), printed as one
// `FILE:LINE:COL: error: ...` line, and Expected<T>: a value or a diagnostic,
// the engine's Result with Diagnostic as its error type.
//
// Hosted only (std::string): the engine and the bare-metal images use
// Result<T> over Status (mien/engine/result.hpp).
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "mien/engine/result.hpp"

namespace mien {

// A place in a text: 1-based line, and column in characters (code points: a
// UTF-8 sequence counts as one). line 0: the problem has no place in the
// text (an unreadable file, espeak-ng failing); column 0: the line is known,
// the column is not.
struct Position {
  int line = 1;
  int column = 1;
};
inline constexpr Position kNoPosition{0, 0};

struct Diagnostic {
  Position at;
  std::string message;  // says what is wrong and what to change; no position, no "error: "
  std::string file = {};  // the file `at` is in when it is not the one the caller reads (a TextGrid a script names)
  // The caller's request is wrong (a tier= that names no tier), not the
  // text: the caller points at its own request (at is kNoPosition).
  bool in_request = false;

  // A problem with no place in the text.
  static Diagnostic unplaced(std::string message) { return Diagnostic{kNoPosition, std::move(message)}; }
};

// Every problem a reader found, in the order found (a script, a board file).
using Diagnostics = std::vector<Diagnostic>;

// A value or the diagnostic that says why there is none.
template <class T>
using Expected = Result<T, Diagnostic>;

// A message that quotes what the file says, with every run of more than 200
// characters without a space cut to its start and its length: a 10 MB
// attribute gives a one-line message, not a 10 MB one (paths stay whole).
inline std::string shorten_long_words(const std::string& message) {
  constexpr std::size_t kLongest = 200, kKept = 60;
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    std::size_t end = message.find(' ', i);
    if (end == std::string::npos) end = message.size();
    if (end - i > kLongest) {
      out.append(message, i, kKept);
      out += "... (" + std::to_string(end - i) + " characters)";
    } else {
      out.append(message, i, end - i);
    }
    if (end < message.size()) out += ' ';
    i = end + 1;
  }
  return out;
}

// "FILE:LINE:COL: error: message"; FILE is d.file when set, else path.
inline std::string format_diagnostic(const std::string& path, const Diagnostic& d) {
  return (d.file.empty() ? path : d.file) + ":" + std::to_string(d.at.line) + ":" + std::to_string(d.at.column) +
         ": error: " + shorten_long_words(d.message);
}

// Reading the wrong side of an Expected is a programming error (mien/engine/result.hpp).
[[noreturn]] inline void on_bad_result_access(const Diagnostic& d, const char* what) {
  std::fprintf(stderr, "mien: internal error: %s (%s)\n", what, d.message.c_str());
  std::abort();
}
[[noreturn]] inline void on_bad_result_access(const Diagnostics& ds, const char* what) {
  std::fprintf(stderr, "mien: internal error: %s (%s)\n", what, ds.empty() ? "" : ds.front().message.c_str());
  std::abort();
}

}  // namespace mien
