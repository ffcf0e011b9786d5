// The planned movements (nanoseconds) to the engine's plan (ticks).
#include <algorithm>
#include <iterator>
#include <cmath>

#include "mien/script/plan.hpp"
#include "mien/script/names.hpp"

namespace mien::script {
namespace {

std::string seconds_text(Nanoseconds ns) { return format_number(ns_to_seconds(ns)); }
std::string seconds_text(Tick ticks, int hz) { return format_number(ticks / static_cast<double>(hz)); }

// One movement in ticks; a diagnostic when it does not fit the engine.
std::optional<MovementSpec> to_ticks(const PlannedMovement& m, int hz, std::vector<Diagnostic>& errors) {
  const Nanoseconds end_ns = m.time + m.duration;  // both <= kMaxNanoseconds: no overflow
  if (end_ns > kMaxNanoseconds || ns_to_ticks(end_ns, hz) >= kMaxMovementEndTick) {
    errors.push_back({m.at, "movement ends too late (" + seconds_text(end_ns) + " s): the limit is " +
                                seconds_text(kMaxMovementEndTick, hz) + " s at " + std::to_string(hz) + " ticks/s"});
    return std::nullopt;
  }
  MovementSpec spec;
  spec.channel = m.channel;
  spec.start = static_cast<Tick>(ns_to_ticks(m.time, hz));
  spec.end = static_cast<Tick>(ns_to_ticks(end_ns, hz));
  const std::int64_t onset = ns_to_ticks(m.onset, hz), offset = ns_to_ticks(m.offset, hz);
  if (onset > kMaxDurationTicks || offset > kMaxDurationTicks) {
    errors.push_back({m.at, "onset and offset may be at most " + seconds_text(kMaxDurationTicks, hz) + " s each"});
    return std::nullopt;
  }
  spec.onset = static_cast<Tick>(onset);
  spec.offset = static_cast<Tick>(offset);
  if (spec.end <= spec.start) {
    errors.push_back({m.at, "duration " + seconds_text(m.duration) + " s is shorter than one tick (1/" +
                                std::to_string(hz) + " s)"});
    return std::nullopt;
  }
  // Rounding to ticks must not make onset + offset overrun the movement.
  const Tick span = spec.end - spec.start;
  if (spec.onset > span) spec.onset = span;
  if (spec.onset + spec.offset > span) spec.offset = span - spec.onset;
  for (std::size_t p = 0; p < kParamCount; ++p) spec.target[p] = static_cast<q14_storage>(std::lround(m.target[p] * kOne));
  return spec;
}

// The movement before on the same channel, as the order rule needs it.
struct ChannelTail {
  const PlannedMovement* movement = nullptr;
  Tick start = 0, end = 0;
};

// Paper §5.2: a channel's movements start one after another and end one
// after another (overlap is fine, nesting is not).
std::optional<std::string> order_problem(const MovementSpec& spec, const ChannelTail& tail) {
  if (tail.movement == nullptr) return std::nullopt;
  const std::string where = "the " + std::string(kChannelNames[index(spec.channel)]) + " movement at line " +
                            std::to_string(tail.movement->at.line);
  if (spec.start == tail.start)
    return "starts in the same tick as " + where + "; movements in one channel must start one after another";
  if (spec.end <= tail.end)
    return "is nested inside " + where + " (it must end after it: paper §5.2); move it to another channel or end it later";
  return std::nullopt;
}

}  // namespace

void build_plan(std::vector<PlannedMovement> planned, int hz, Script& script, std::vector<Diagnostic>& errors) {
  std::stable_sort(planned.begin(), planned.end(),
                   [](const PlannedMovement& a, const PlannedMovement& b) { return a.time < b.time; });
  std::array<ChannelTail, kChannelCount> tails{};
  for (const PlannedMovement& m : planned) {
    const auto spec = to_ticks(m, hz, errors);
    if (!spec) continue;
    ChannelTail& tail = tails[index(m.channel)];
    if (const auto problem = order_problem(*spec, tail)) {
      errors.push_back({m.at, *problem});
      continue;
    }
    tail = {&m, spec->start, spec->end};
    script.last_tick = std::max(script.last_tick, spec->end);
    script.movements.push_back({*spec, m.at});
  }
}

void merge_movements(Script& script, const std::vector<SourcedMovement>& added) {
  std::vector<SourcedMovement> merged;
  merged.reserve(script.movements.size() + added.size());
  std::merge(script.movements.begin(), script.movements.end(), added.begin(), added.end(), std::back_inserter(merged),
             [](const SourcedMovement& a, const SourcedMovement& b) { return a.spec.start < b.spec.start; });
  script.movements = std::move(merged);
}

}  // namespace mien::script
