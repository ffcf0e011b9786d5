// Conversational signals from the words spoken (auto_signals;
// reference-data.md "Conversational signals"): a question raises the brows
// towards its end; an exclamation raises them over its last word and nods
// on it; a comma gives a small nod, a sentence end a small nod and a blink
// in the pause after it. Brow raises start before the word, nods peak on or
// after it (Cavé et al.). Built from signals.hpp's shapes, so they look like
// the CONVSIGNAL and HEAD tags; scripted movements on a channel win: a
// signal that would overlap one is left out.
#pragma once
#include <array>
#include <utility>
#include <vector>

#include "mien/script/script.hpp"
#include "mien/compose/speech_plan.hpp"

namespace mien::compose {

// Spans [start, end) in the script's ticks, per channel (index(Channel)).
using TakenSpans = std::array<std::vector<std::pair<Tick, Tick>>, kChannelCount>;

// Appends the signals of every text= utterance (espeak-ng's word events)
// to script.movements when script.auto_signals is on. `also_taken`: spans
// held by movements outside the script (a live session's queue, in the
// script's ticks), which a signal avoids as it avoids the script's own.
void add_auto_signals(script::Script& script, const SpeechResult& speech, const TakenSpans& also_taken = {});

}  // namespace mien::compose
