#include "mien/compose/rehearsal.hpp"
#include "mien/compose/cue_script.hpp"

#include <fstream>
#include <memory>
#include <vector>

#include "mien/cue/decoder.hpp"
#include "mien/cue/format.hpp"
#include "mien/hal/whole_file.hpp"

namespace mien::compose {

using firmware::kExitBadInput;
using firmware::kExitOk;
using script::Script;
using script::SourcedMovement;
using script::UtteranceSpec;

namespace {

std::string offset_note(std::size_t offset) { return " (at byte " + std::to_string(offset) + ")"; }

bool same_pairs(const ConflictTable& a, const ConflictTable& b) {
  if (a.count != b.count) return false;
  for (std::size_t i = 0; i < a.count; ++i)
    if (a.pairs[i].a != b.pairs[i].a || a.pairs[i].b != b.pairs[i].b) return false;
  return true;
}

// The pairs live in the Cue, which goes away; an EngineConfig only points at
// its table. The default table is the usual case; another one is kept for
// the rest of the process (a CLI run loads one cue).
ConflictTable lasting_conflicts(const ConflictTable& table) {
  if (same_pairs(table, kDefaultConflicts)) return kDefaultConflicts;
  static std::vector<std::unique_ptr<std::vector<MusclePair>>> kept;
  kept.push_back(std::make_unique<std::vector<MusclePair>>(table.pairs, table.pairs + table.count));
  return ConflictTable{kept.back()->data(), kept.back()->size()};
}

}  // namespace

bool is_cue_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  if (!in.read(magic, sizeof magic)) return false;
  for (std::size_t i = 0; i < 4; ++i)
    if (static_cast<std::uint8_t>(magic[i]) != cue::kMagic[i]) return false;
  return true;
}

int load_cue_for_run(const std::string& path, LoadedScript& out, std::ostream& err) {
  std::string text, why;
  if (hal::read_file_whole(path, text, why) != hal::FileRead::ok) {
    err << format_diagnostic(path, {{1, 1}, "cannot read the cue: " + why}) << '\n';
    return kExitBadInput;
  }
  const std::vector<std::uint8_t> bytes(text.begin(), text.end());
  auto cue = std::make_unique<cue::Cue>();
  const cue::CueStatus status = cue->open(bytes.data(), bytes.size(), cue::Capacities{});
  if (!ok(status)) {
    err << format_diagnostic(path, {{1, 1},
                                    std::string("cue: ") + cue::cue_status_message(status) +
                                        offset_note(cue->error_offset()) + "; compile it again with `mien compile`"})
        << '\n';
    return kExitBadInput;
  }
  Script& script = out.script;
  script = Script{};
  script.path = path;
  script.config = cue->config();
  script.config.conflicts = lasting_conflicts(cue->config().conflicts);
  script.random_blinks = (cue->flags() & cue::kFlagRandomBlinks) != 0;
  script.idle_motion = (cue->flags() & cue::kFlagIdleMotion) != 0;
  script.auto_signals = (cue->flags() & cue::kFlagAutoSignals) != 0;
  script.last_tick = cue->last_tick();
  cue::CueSource source(*cue);
  for (const MovementSpec* m = source.peek_movement(); m != nullptr; source.take_movement(), m = source.peek_movement())
    script.movements.push_back(SourcedMovement{*m, {1, 1}});
  for (const LipSegment* s = source.peek_segment(); s != nullptr; source.take_segment(), s = source.peek_segment()) {
    script.segments.push_back(*s);
    if (s->utterance >= script.utterance_of_segment_id.size()) {
      script.utterance_of_segment_id.resize(s->utterance + std::size_t{1}, 0);
      script.utterance_of_segment_id[s->utterance] = script.utterances.size();
      script.utterances.push_back(UtteranceSpec{});
    }
  }
  // The engine's own checks (order, nesting, capacity) on the decoded plan.
  const std::vector<Diagnostic> errors = dry_run(script);
  if (!errors.empty()) {
    err << format_diagnostic(path, {{1, 1}, "cue: the engine refuses its plan: " + errors.front().message}) << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

cue::CuePlan cue_plan_of(const Script& script) {
  cue::CuePlan plan;
  plan.config = script.config;
  plan.flags = (script.random_blinks ? cue::kFlagRandomBlinks : 0u) | (script.idle_motion ? cue::kFlagIdleMotion : 0u) |
               (script.auto_signals ? cue::kFlagAutoSignals : 0u);
  plan.movements = script.movement_plan();
  plan.segments = script.segments;
  plan.last_tick = script.last_tick;
  return plan;
}

}  // namespace mien::compose
