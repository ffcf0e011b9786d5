// Cues on the hosted side: a loaded script as a cue plan (`mien compile`),
// and a cue file loaded as a script, so every command that plays a script
// (frames, render, stream, ...) plays a cue the same way.
#pragma once
#include <ostream>
#include <string>

#include "mien/cue/encoder.hpp"
#include "mien/script/script.hpp"
#include "mien/compose/session.hpp"

namespace mien::compose {

// The file starts with the cue magic "MCUE" (a script never does: markup
// starts with text or a tag).
bool is_cue_file(const std::string& path);

// Opens path as a cue for the default engine and turns it into a script:
// configuration, movements, segments, generator flags. A bad cue: one
// `FILE:1:1: error: cue: ...` line on err, firmware::kExitBadInput.
int load_cue_for_run(const std::string& path, LoadedScript& out, std::ostream& err);

cue::CuePlan cue_plan_of(const script::Script& script);

}  // namespace mien::compose
