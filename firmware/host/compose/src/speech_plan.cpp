// resolve_speech: the steps of detail/speech_parts.hpp in order, the
// script changed only once every utterance has been read and placed.
#include "mien/compose/speech_plan.hpp"

#include <algorithm>

#include "mien/compose/detail/speech_parts.hpp"

namespace mien::compose {

std::vector<Diagnostic> resolve_speech(script::Script& script, const SpeechOptions& options, SpeechResult& out) {
  std::vector<Diagnostic> errors;
  std::vector<detail::PendingUtterance> pending = detail::read_utterances(script, options, errors, out.warnings);
  if (!errors.empty()) return errors;
  const double hz = script.config.tick_hz;
  errors = detail::place_on_timeline(pending, hz);
  if (!errors.empty()) return errors;

  script.segments.clear();
  script.utterance_of_segment_id.clear();
  for (std::size_t u = 0; u < pending.size(); ++u) {
    const detail::PendingUtterance& p = pending[u];
    script.utterance_of_segment_id.push_back(static_cast<std::size_t>(p.spec - script.utterances.data()));
    ResolvedUtterance r = detail::to_script_time(p);
    detail::append_lip_segments(r.segments, static_cast<std::uint16_t>(u), hz, script.segments);
    out.utterances.push_back(std::move(r));
  }
  if (!script.segments.empty())
    script.last_tick = std::max(script.last_tick, detail::lips_at_rest_tick(script.segments.back().end,
                                                                            *script.config.visemes,
                                                                            script.config.tick_hz));
  if (options.audio) out.track = detail::assemble_track(pending, script.last_tick, hz);
  return errors;
}

}  // namespace mien::compose
