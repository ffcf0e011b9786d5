// The plan rehearsed through the application's engine before any frame is
// written: capacity problems become diagnostics at the tag responsible.
#include "mien/compose/rehearsal.hpp"

#include <memory>

#include "mien/firmware/app_engine.hpp"
#include "mien/firmware/plan_source.hpp"
#include "mien/firmware/tick_loop.hpp"
#include "mien/script/script.hpp"

namespace mien::compose {

using script::SourcedMovement;
using script::UtteranceSpec;

using script::Script;

std::vector<Diagnostic> dry_run(const Script& script) {
  std::vector<Diagnostic> errors;
  auto engine = std::make_unique<firmware::AppEngine>();
  if (!ok(engine->configure(script.config))) {
    // read_config checks every limit configure() has; reaching here is a bug.
    errors.push_back({{1, 1}, "internal error: the engine rejected the configuration"});
    return errors;
  }
  const std::vector<MovementSpec> plan = script.movement_plan();
  firmware::ArrayPlanSource source(plan.data(), plan.size(), script.segments.data(), script.segments.size());
  const firmware::RunResult r = firmware::rehearse(*engine, source, script.last_tick);
  if (ok(r.status)) return errors;
  if (r.failed_on_segment && r.failed_index < script.segments.size()) {
    const std::size_t id = script.segments[r.failed_index].utterance;
    const UtteranceSpec& u = script.utterances[script.utterance_of_segment_id.at(id)];
    std::string what = status_name(r.status);
    if (r.status == Status::capacity_exceeded)
      what = "too many phonemes at once: the engine holds " + std::to_string(firmware::kAppSegmentCapacity) +
             " segments (about two seconds of speech around the current tick); slow the speech down";
    errors.push_back({u.at, what});
  } else if (!r.failed_on_segment && r.failed_index < script.movements.size() && r.status != Status::ring_full) {
    const SourcedMovement& m = script.movements[r.failed_index];
    std::string what = status_name(r.status);
    if (r.status == Status::capacity_exceeded)
      what = "too many " + std::string(kChannelNames[index(m.spec.channel)]) + " movements at once: a channel holds " +
             std::to_string(engine->slots_per_channel()) +
             " (the one playing and those starting within the lookahead); spread them out or use another channel";
    // A generated movement has no line (generate.cpp keeps them valid; this
    // is a last resort): the diagnostic goes to the top of the file.
    if (m.at.line == 0) errors.push_back({{1, 1}, "a generated movement (docs/generators.md): " + what});
    else errors.push_back({m.at, what});
  } else {
    errors.push_back({{1, 1}, std::string("engine: ") + status_name(r.status)});
  }
  return errors;
}

}  // namespace mien::compose
