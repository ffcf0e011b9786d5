// Runs the engine's generators (engine/include/mien/engine/generators.hpp)
// over a script: random blinks, idle gaze and head drift as the script's
// CONFIG asks (random_blinks, idle_motion; on by default), merged into its
// movements in order of start, seeded from its seed. Call after the speech
// is resolved (blinks come faster while speaking) and before rehearsal.
#pragma once
#include "mien/script/script.hpp"

namespace mien::compose {

void add_generated_movements(script::Script& script);

}  // namespace mien::compose
