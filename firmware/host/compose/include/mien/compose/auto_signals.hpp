// Conversational signals from the words spoken (auto_signals;
// reference-data.md "Conversational signals"): a question raises the brows
// towards its end; an exclamation raises them over its last word and nods
// on it; a comma gives a small nod, a sentence end a small nod and a blink
// in the pause after it. Brow raises start before the word, nods peak on or
// after it (Cavé et al.). Built from signals.hpp's shapes, so they look like
// the CONVSIGNAL and HEAD tags; scripted movements on a channel win: a
// signal that would overlap one is left out.
#pragma once
#include "mien/script/script.hpp"
#include "mien/compose/speech_plan.hpp"

namespace mien::compose {

// Appends the signals of every text= utterance (espeak-ng's word events)
// to script.movements when script.auto_signals is on.
void add_auto_signals(script::Script& script, const SpeechResult& speech);

}  // namespace mien::compose
