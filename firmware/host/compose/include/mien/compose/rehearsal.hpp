// The plan rehearsed through the application's engine before any frame is
// written.
#pragma once
#include <vector>

#include "mien/diagnostic.hpp"
#include "mien/script/script.hpp"

namespace mien::compose {

// Rehearses the plan through the engine (EngineCore::rehearse_step: the
// admission bookkeeping only), so capacity and ordering problems surface as
// diagnostics before any frame is written.
std::vector<Diagnostic> dry_run(const script::Script& script);

}  // namespace mien::compose
