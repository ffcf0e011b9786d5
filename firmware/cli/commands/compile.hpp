// `mien compile FILE -o OUT.cue`: a script (markup, speech resolved) as a
// compiled cue (docs/cue-format.md) for a board to play from flash.
#pragma once
#include <ostream>
#include <string>

namespace mien::cli {

// Exit status: 0; 1 could not write OUT; 2 bad input (diagnostics on err,
// no OUT written). OUT is written whole or not at all (OUT.partial, renamed).
int command_compile(const std::string& path, const std::string& output, std::ostream& err);

}  // namespace mien::cli
