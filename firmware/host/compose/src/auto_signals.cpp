#include "mien/compose/auto_signals.hpp"

#include <algorithm>
#include <array>
#include <string_view>
#include <vector>

#include "mien/engine/rng.hpp"
#include "mien/script/plan.hpp"
#include "mien/script/signals.hpp"

namespace mien::compose {

using script::Nanoseconds;
using script::Signal;
using script::SignalType;
using script::SourcedMovement;
using script::build_plan;
using script::merge_movements;

using script::PlannedMovement;
using script::append_signal;
using script::ns_to_ticks;

using script::Script;
namespace {

Nanoseconds ns(double seconds) { return static_cast<Nanoseconds>(seconds * 1e9 + (seconds >= 0 ? 0.5 : -0.5)); }

// Byte offset of code point `index` in UTF-8 text (espeak-ng counts characters).
std::size_t byte_of(std::string_view text, std::size_t index) {
  std::size_t i = 0;
  for (std::size_t cp = 0; i < text.size() && cp < index; ++cp) {
    ++i;
    while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0u) == 0x80u) ++i;
  }
  return i;
}

// The punctuation right after a word ("," "." "?" "!" ";" ":"), or 0.
char punctuation_after(std::string_view text, std::size_t end) {
  for (std::size_t i = end; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '"' || c == '\'' || c == ')') continue;
    return (c == ',' || c == '.' || c == '?' || c == '!' || c == ';' || c == ':') ? c : 0;
  }
  return '.';  // the end of the text closes a sentence
}

struct Planned {
  Signal signal;
  Channel channel;
};

// A spoken word: when it sounds, the punctuation that follows it (0:
// none), whether it carries the clause's emphasis, and when its stressed
// syllable sounds.
struct SpokenWord {
  double start_s, end_s;
  char punctuation;
  bool emphasised = false;
  double stressed_s = 0;
};

double speech_end_of(const ResolvedUtterance& u) {
  for (auto it = u.segments.rbegin(); it != u.segments.rend(); ++it)
    if (!it->is_pause()) return it->end_s;
  return u.segments.empty() ? 0.0 : u.segments.back().end_s;
}

// A word without known stress (a TextGrid's, or espeak-ng's where its
// transcription did not pair up) is emphasised when it lasts 1.2 times the
// utterance's median word or more: stressed words are the long ones. Its
// stressed syllable is taken a third of the way in.
void emphasis_from_durations(std::vector<SpokenWord>& words, const std::vector<bool>& known) {
  std::vector<double> d;
  for (const SpokenWord& w : words) d.push_back(w.end_s - w.start_s);
  if (d.empty()) return;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double median = d[d.size() / 2];
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (known[i]) continue;
    SpokenWord& w = words[i];
    w.emphasised = w.end_s - w.start_s >= 1.2 * median;
    w.stressed_s = w.start_s + (w.end_s - w.start_s) / 3;
  }
}

// espeak-ng's words: the punctuation after each in the text; a word ends
// with its last sound before the next word (a pause between them is not
// the word); emphasised when espeak-ng gives it a primary stress, its
// stressed syllable the stressed vowel's segment.
std::vector<SpokenWord> words_of_text(const ResolvedUtterance& u) {
  std::vector<SpokenWord> out;
  std::vector<bool> known;
  const std::string_view text = u.spec->source;
  const double speech_end = speech_end_of(u);
  for (std::size_t i = 0; i < u.words.size(); ++i) {
    const speech::Word& w = u.words[i];
    if (w.text_length == 0) continue;  // an empty word event (espeak-ng ends with one): no word
    const double next = i + 1 < u.words.size() ? u.words[i + 1].start_s : speech_end;
    double end = w.start_s;
    std::vector<const speech::Segment*> sounds;
    for (const speech::Segment& seg : u.segments)
      if (!seg.is_pause() && seg.start_s >= w.start_s - 1e-9 && seg.start_s < next - 1e-9) {
        end = std::max(end, seg.end_s);
        sounds.push_back(&seg);
      }
    SpokenWord sw{w.start_s, end, punctuation_after(text, byte_of(text, w.text_begin + w.text_length))};
    sw.emphasised = w.stress == 2;
    sw.stressed_s = w.start_s;
    if (w.stress > 0 && !sounds.empty()) {
      // The stressed vowel's segment when the sounds pair with the
      // transcription's phonemes, else the same fraction of the word.
      if (sounds.size() == w.phoneme_count) sw.stressed_s = sounds[w.stressed_phoneme]->start_s;
      else if (w.phoneme_count > 0)
        sw.stressed_s = w.start_s + (end - w.start_s) * static_cast<double>(w.stressed_phoneme) / static_cast<double>(w.phoneme_count);
    }
    out.push_back(sw);
    known.push_back(w.stress >= 0);
  }
  emphasis_from_durations(out, known);
  return out;
}

// A TextGrid's word tier: aligners (MFA) drop the punctuation, so a label's
// own trailing mark counts where there is one, and otherwise a pause of
// 0.3 s or more after a word, or the last word, ends a sentence. Emphasis
// from the words' durations.
std::vector<SpokenWord> words_of_textgrid(const ResolvedUtterance& u) {
  std::vector<SpokenWord> out;
  const auto& words = u.textgrid_words;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& label = words[i].text;
    char p = label.empty() ? 0 : label.back();
    if (p != ',' && p != '.' && p != '?' && p != '!' && p != ';' && p != ':') {
      const bool last = i + 1 == words.size();
      p = last || words[i + 1].start_s - words[i].end_s >= 0.3 ? '.' : 0;
    }
    out.push_back({words[i].start_s, words[i].end_s, p});
  }
  emphasis_from_durations(out, std::vector<bool>(out.size(), false));
  return out;
}

// A uniform draw in [lo, hi] from the signals' own stream.
double draw(Pcg32& rng, double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng.next() >> 8) / 16777215.0; }
bool chance(Pcg32& rng, int percent) { return rng.below(100) < static_cast<std::uint32_t>(percent); }

// The signals of one utterance's words, in order. Emphasis (Cavé et al.;
// reference-data.md): brows rise from before an emphasised word, a nod
// peaks on or just after its stressed syllable. Brows rise on one in every
// 4–7 emphasised words (drawn each time), a nucleus (the clause's last
// emphasised word) taking them a word early; a nucleus nods 60 % of the
// time, another emphasised word 15 %. Amplitudes and timing vary by draw.
// Questions raise the brows at their end, exclamations raise them and nod;
// after a sentence a blink, 20–300 ms into the pause.
std::vector<Planned> signals_of(const std::vector<SpokenWord>& words, Pcg32& rng) {
  std::vector<Planned> out;
  std::size_t sentence_first = 0;  // index of the sentence's first word
  int until_brows = static_cast<int>(rng.below(4)) + 2;  // emphasised words until the next brow raise
  const auto add = [&](SignalType type, Channel c, double start, double duration, double intensity) {
    Planned s;
    s.signal.type = type;
    s.signal.start = ns(std::max(0.0, start));
    s.signal.duration = ns(duration);
    s.signal.intensity = intensity;
    s.channel = c;
    out.push_back(s);
  };
  for (std::size_t i = 0; i < words.size(); ++i) {
    const SpokenWord& w = words[i];
    const char p = w.punctuation;
    bool nucleus = w.emphasised;  // the last emphasised word before the clause ends
    for (std::size_t j = i + 1; nucleus && j < words.size() && words[j - 1].punctuation == 0; ++j)
      if (words[j].emphasised) nucleus = false;
    if (p == '?') {
      // The brows rise towards the question's end: over its last word and a little after.
      // Each draw in a statement of its own: the order of a call's arguments
      // is unspecified (GCC and clang differ), the stream's order must not be.
      const double from = std::max(words[sentence_first].start_s, w.start_s - draw(rng, 0.15, 0.35));
      const double amplitude = draw(rng, 0.45, 0.75);
      const double after = draw(rng, 0.25, 0.45);
      add(SignalType::brow_raise, Channel::conversational, from, w.end_s - from + after, amplitude);
    } else if (p == '!') {
      const double amplitude = draw(rng, 0.6, 0.9);
      const double lead = draw(rng, 0.1, 0.25);
      add(SignalType::brow_raise, Channel::conversational, w.start_s - lead, w.end_s - w.start_s + 0.4, amplitude);
    } else if (w.emphasised && --until_brows <= (nucleus ? 1 : 0)) {
      until_brows = static_cast<int>(rng.below(4)) + 4;  // the next after 4–7 emphasised words
      const double lead = draw(rng, 0.1, 0.3);
      const double amplitude = draw(rng, 0.3, 0.75);
      const double after = draw(rng, 0.1, 0.4);
      add(SignalType::brow_raise, Channel::conversational, w.start_s - lead, lead + w.end_s - w.start_s + after, amplitude);
    }
    if (p == '!' || (w.emphasised && chance(rng, nucleus ? 60 : 15))) {
      // A nod's lowest point is a third of the way in (signals.cpp's shape).
      const double duration = draw(rng, 0.45, 0.65);
      const double peak = (w.emphasised ? w.stressed_s : w.start_s) + draw(rng, 0.0, 0.12);
      add(SignalType::nod, Channel::head, peak - 0.325 * duration, duration, p == '!' ? draw(rng, 0.5, 0.8) : draw(rng, 0.2, 0.6));
    }
    if (p == '.' || p == '?' || p == '!')
      add(SignalType::blink, Channel::manipulator, w.end_s + draw(rng, 0.02, 0.3), 0.35, 1.0);
    if (p == '?' || p == '!' || p == '.') sentence_first = i + 1;
  }
  return out;
}

}  // namespace

void add_auto_signals(Script& script, const SpeechResult& speech, const TakenSpans& also_taken) {
  if (!script.auto_signals) return;
  const int hz = script.config.tick_hz;
  // Ticks taken on each channel: the script's own movements, then every
  // signal added; a signal that would overlap one is left out.
  TakenSpans taken = also_taken;
  for (const SourcedMovement& m : script.movements) taken[index(m.spec.channel)].push_back({m.spec.start, m.spec.end});
  std::vector<PlannedMovement> planned;
  Pcg32 rng(script.config.seed, 0x7369676e616c73ULL);  // "signals": a stream of its own
  for (const ResolvedUtterance& u : speech.utterances) {
    const bool text = u.spec->kind == script::UtteranceSpec::Kind::text;
    if (!text && u.spec->kind != script::UtteranceSpec::Kind::textgrid) continue;
    for (const Planned& s : signals_of(text ? words_of_text(u) : words_of_textgrid(u), rng)) {
      const Tick start = static_cast<Tick>(ns_to_ticks(s.signal.start, hz));
      const Tick end = static_cast<Tick>(ns_to_ticks(s.signal.start + s.signal.duration, hz));
      auto& spans = taken[index(s.channel)];
      if (end <= start || std::any_of(spans.begin(), spans.end(), [&](const auto& t) { return start < t.second && t.first < end; }))
        continue;
      spans.push_back({start, end});
      append_signal(s.signal, s.channel, u.spec->at, planned);
    }
  }
  if (planned.empty()) return;
  Script signals;  // build_plan appends to a script: convert apart, then merge in order of start
  signals.config = script.config;
  std::vector<Diagnostic> errors;
  build_plan(std::move(planned), hz, signals, errors);
  for (SourcedMovement& m : signals.movements) m.on_drift = m.spec.channel == Channel::head;  // nods only
  merge_movements(script, signals.movements);
  script.last_tick = std::max(script.last_tick, signals.last_tick);
}

}  // namespace mien::compose
