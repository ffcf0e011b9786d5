// The front-end's plan before ticks: every movement a script's tags (and the
// signals built from them) ask for, times in exact nanoseconds. build_plan
// turns it into the engine's plan at the script's tick rate.
#pragma once
#include <array>
#include <vector>

#include "mien/engine/channel.hpp"
#include "mien/engine/params.hpp"
#include "mien/script/script.hpp"
#include "mien/script/seconds.hpp"

namespace mien::script {

struct PlannedMovement {
  Channel channel = Channel::emotion;
  Nanoseconds time = 0;      // start
  Nanoseconds duration = 0;  // > 0
  Nanoseconds onset = 0;     // onset + offset <= duration
  Nanoseconds offset = 0;
  std::array<double, kParamCount> target{};  // [0, 1] for muscles, [-1, 1] for angles
  Position at;                               // the tag it comes from, for errors
};

// Times to ticks at hz, each channel's order rules (paper §5.2: movements of
// one channel start one after another and end one after another), the plan
// sorted by start (file order among equal starts) into script.movements and
// script.last_tick. One diagnostic per movement that breaks a rule.
void build_plan(std::vector<PlannedMovement> planned, int hz, Script& script, std::vector<Diagnostic>& errors);

// Merges movements sorted by start (generated ones, signals) into
// script.movements, keeping it sorted; the script's own come first at equal
// starts.
void merge_movements(Script& script, const std::vector<SourcedMovement>& added);

}  // namespace mien::script
