// Runs the engine's generators (engine/include/mien/engine/generators.hpp)
// over a script: random blinks, idle gaze and head drift as the script's
// CONFIG asks (random_blinks, idle_motion; on by default), merged into its
// movements in order of start, seeded from its seed. Call after the speech
// is resolved (blinks come faster while speaking) and before rehearsal.
#pragma once
#include <vector>

#include "mien/script/script.hpp"

namespace mien::compose {

void add_generated_movements(script::Script& script);

// Merges generated movements (sorted by start, at.line 0) into the script's
// in order of start. One that would break a channel's order against its
// neighbours (start in the same tick as one, or nest) is left out, never an
// error: the script is valid. The count goes into script.notes.
void merge_generated(script::Script& script, const std::vector<script::SourcedMovement>& generated);

}  // namespace mien::compose
