#include "mien/compose/auto_signals.hpp"

#include <algorithm>
#include <array>
#include <string_view>
#include <vector>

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

// A spoken word: when it sounds and the punctuation that follows it (0: none).
struct SpokenWord {
  double start_s, end_s;
  char punctuation;
};

double speech_end_of(const ResolvedUtterance& u) {
  for (auto it = u.segments.rbegin(); it != u.segments.rend(); ++it)
    if (!it->is_pause()) return it->end_s;
  return u.segments.empty() ? 0.0 : u.segments.back().end_s;
}

// espeak-ng's words: the punctuation after each in the text; a word ends
// with its last sound before the next word (a pause between them is not
// the word).
std::vector<SpokenWord> words_of_text(const ResolvedUtterance& u) {
  std::vector<SpokenWord> out;
  const std::string_view text = u.spec->source;
  const double speech_end = speech_end_of(u);
  for (std::size_t i = 0; i < u.words.size(); ++i) {
    const speech::Word& w = u.words[i];
    const double next = i + 1 < u.words.size() ? u.words[i + 1].start_s : speech_end;
    double end = w.start_s;
    for (const speech::Segment& seg : u.segments)
      if (!seg.is_pause() && seg.start_s >= w.start_s - 1e-9 && seg.start_s < next - 1e-9) end = std::max(end, seg.end_s);
    out.push_back({w.start_s, end, punctuation_after(text, byte_of(text, w.text_begin + w.text_length))});
  }
  return out;
}

// A TextGrid's word tier: aligners (MFA) drop the punctuation, so a label's
// own trailing mark counts where there is one, and otherwise a pause of
// 0.3 s or more after a word, or the last word, ends a sentence.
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
  return out;
}

// The signals of one utterance's words, in order.
std::vector<Planned> signals_of(const std::vector<SpokenWord>& words) {
  std::vector<Planned> out;
  std::size_t sentence_first = 0;  // index of the sentence's first word
  for (std::size_t i = 0; i < words.size(); ++i) {
    const SpokenWord& w = words[i];
    const char p = w.punctuation;
    const auto add = [&](SignalType type, Channel c, double start, double duration, double intensity) {
      Planned s;
      s.signal.type = type;
      s.signal.start = ns(std::max(0.0, start));
      s.signal.duration = ns(duration);
      s.signal.intensity = intensity;
      s.channel = c;
      out.push_back(s);
    };
    if (p == '?') {
      // The brows rise towards the question's end: over its last word and a little after.
      const double from = std::max(words[sentence_first].start_s, w.start_s - 0.25);
      add(SignalType::brow_raise, Channel::conversational, from, w.end_s - from + 0.35, 0.6);
    } else if (p == '!') {
      add(SignalType::brow_raise, Channel::conversational, w.start_s - 0.15, w.end_s - w.start_s + 0.4, 0.8);
      add(SignalType::nod, Channel::head, w.start_s, 0.5, 0.7);
    } else if (p == ',' || p == ';' || p == ':') {
      add(SignalType::nod, Channel::head, w.end_s - 0.1, 0.4, 0.3);
    } else if (p == '.') {
      add(SignalType::nod, Channel::head, w.end_s - 0.15, 0.5, 0.4);
      add(SignalType::blink, Channel::manipulator, w.end_s + 0.05, 0.35, 1.0);
    }
    if (p == '?' || p == '!' || p == '.') sentence_first = i + 1;
  }
  return out;
}

}  // namespace

void add_auto_signals(Script& script, const SpeechResult& speech) {
  if (!script.auto_signals) return;
  const int hz = script.config.tick_hz;
  // Ticks taken on each channel: the script's own movements, then every
  // signal added; a signal that would overlap one is left out.
  std::array<std::vector<std::pair<Tick, Tick>>, kChannelCount> taken;
  for (const SourcedMovement& m : script.movements) taken[index(m.spec.channel)].push_back({m.spec.start, m.spec.end});
  std::vector<PlannedMovement> planned;
  for (const ResolvedUtterance& u : speech.utterances) {
    const bool text = u.spec->kind == script::UtteranceSpec::Kind::text;
    if (!text && u.spec->kind != script::UtteranceSpec::Kind::textgrid) continue;
    for (const Planned& s : signals_of(text ? words_of_text(u) : words_of_textgrid(u))) {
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
  merge_movements(script, signals.movements);
  script.last_tick = std::max(script.last_tick, signals.last_tick);
}

}  // namespace mien::compose
