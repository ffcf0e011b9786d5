// Word alignment of an espeak-ng synthesis (espeak_capture.hpp): each word
// event paired with its transcribed phonemes (espeak_TextToPhonemes), its
// start moved to its first sound, its stress read, and words espeak-ng
// speaks as one ("from the") split in two.
#include <espeak-ng/speak_lib.h>

#include <cctype>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "espeak_capture.hpp"

namespace mien::speech::detail {

namespace {

// Byte offset of code point `index` in UTF-8 text (word events count characters).
std::size_t byte_of_char(std::string_view text, std::size_t index) {
  std::size_t i = 0;
  for (std::size_t cp = 0; i < text.size() && cp < index; ++cp) {
    ++i;
    while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0u) == 0x80u) ++i;
  }
  return i;
}

// The phonemes of one transcribed word ("p|r|'0|dZ|E|k|t"), pauses ("_:") included.
std::vector<std::string_view> pieces_of(std::string_view word) {
  std::vector<std::string_view> out;
  for (std::size_t begin = 0; begin <= word.size();) {
    std::size_t end = word.find('|', begin);
    if (end == std::string_view::npos) end = word.size();
    if (end > begin) out.push_back(word.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

bool is_pause_piece(std::string_view ph) { return !ph.empty() && ph.front() == '_'; }

// The stress of a word spoken as `phonemes` and where its stressed vowel is
// among its sounds (pauses are no sound: segments leave them out too).
void read_stress(std::span<const std::string_view> phonemes, Word& w) {
  w.stress = 0;
  w.stressed_phoneme = 0;
  w.phoneme_count = 0;
  for (std::string_view ph : phonemes) {
    if (is_pause_piece(ph)) continue;
    const int level = ph.find('\'') != std::string_view::npos ? 2 : (ph.find(',') != std::string_view::npos ? 1 : 0);
    if (level > w.stress) {
      w.stress = level;
      w.stressed_phoneme = w.phoneme_count;
    }
    ++w.phoneme_count;
  }
}

// Each word event's transcribed word ("" where unknown), clause by clause:
// espeak_TextToPhonemes translates one clause a call and stops one
// character into the next (at "E" of "porch. Every"), so a clause holds the
// words that end before where it stopped. A clause's words pair with its
// transcribed words in order when they are as many (espeak-ng joins words
// such as "from the" in both); otherwise they stay unknown.
std::vector<std::string> transcribe(std::string_view text, const std::vector<Word>& words) {
  std::vector<std::string> out(words.size());
  const std::string t(text);
  const void* at = t.c_str();
  std::size_t next_word = 0;
  while (at != nullptr) {
    const std::size_t begin = static_cast<std::size_t>(static_cast<const char*>(at) - t.c_str());
    const char* ph = espeak_TextToPhonemes(&at, espeakCHARS_UTF8, '|' << 8);  // phonemes split by '|'
    const std::size_t end = at == nullptr ? t.size() : static_cast<std::size_t>(static_cast<const char*>(at) - t.c_str());
    std::vector<std::string_view> spoken;
    for (std::string_view rest = ph == nullptr ? "" : ph; !rest.empty();) {
      const std::size_t sp = rest.find(' ');
      if (sp != 0) spoken.push_back(rest.substr(0, sp));
      if (sp == std::string_view::npos) break;
      rest.remove_prefix(sp + 1);
    }
    std::vector<std::size_t> clause;  // the clause's words (an empty word event, as at the end, is none)
    for (; next_word < words.size(); ++next_word) {
      const Word& w = words[next_word];
      if (at != nullptr && byte_of_char(text, w.text_begin + w.text_length) >= end) break;
      if (w.text_length > 0) clause.push_back(next_word);
    }
    if (clause.size() == spoken.size())
      for (std::size_t k = 0; k < spoken.size(); ++k) out[clause[k]] = std::string(spoken[k]);
    if (end <= begin) break;  // no progress: stop rather than loop
  }
  return out;
}

// A word of the text: code points [begin, end).
struct TextWord {
  std::size_t begin = 0, end = 0;
};

// The words of the text from code point `from` up to `to` or the first
// clause punctuation: runs of letters and digits (any non-ASCII character
// counts as a letter), an apostrophe or hyphen inside one continuing it.
std::vector<TextWord> text_words(std::string_view text, std::size_t from, std::size_t to) {
  std::vector<TextWord> out;
  bool inside = false;
  std::size_t cp = 0;
  for (std::size_t i = 0; i < text.size() && cp < to; ++cp) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    std::size_t n = 1;
    while (i + n < text.size() && (static_cast<unsigned char>(text[i + n]) & 0xC0u) == 0x80u) ++n;
    i += n;
    const bool letter = c >= 0x80u || std::isalnum(c) != 0;
    if (cp >= from && std::strchr(",.;:!?", c) != nullptr && c != 0) break;
    if (letter && !inside && cp >= from) out.push_back({cp, cp + 1});
    else if ((letter || (inside && (c == '\'' || c == '-'))) && !out.empty() && out.back().end == cp) out.back().end = cp + 1;
    inside = letter || (inside && (c == '\'' || c == '-'));
  }
  return out;
}

// How many sounds espeak-ng gives `word` spoken alone.
std::size_t sounds_alone(std::string_view text, TextWord word) {
  const std::size_t b = byte_of_char(text, word.begin);
  const std::string one(text.substr(b, byte_of_char(text, word.end) - b));
  const void* at = one.c_str();
  std::size_t n = 0;
  while (at != nullptr) {
    const char* ph = espeak_TextToPhonemes(&at, espeakCHARS_UTF8, '|' << 8);
    for (std::string_view rest = ph == nullptr ? "" : ph; !rest.empty();) {
      const std::size_t cut = rest.find_first_of("| ");
      const std::string_view piece = rest.substr(0, cut);
      n += !piece.empty() && !is_pause_piece(piece);
      if (cut == std::string_view::npos) break;
      rest.remove_prefix(cut + 1);
    }
  }
  return n;
}

// One word event `w` whose sounds also carry the text words `joined`
// (espeak-ng speaks "from the" as one word), spoken as `phonemes`, its
// phoneme events `events` (one per phoneme, in order): each word gets its
// own start and stress, each leading word as many phonemes as it has
// spoken alone, the last the rest. When the phonemes cannot go round, the
// event stays one word (the joined words get none).
void split_joined(std::string_view text, const Word& w, const std::vector<TextWord>& joined,
                  const std::vector<std::string_view>& phonemes, const std::vector<std::size_t>& events,
                  std::vector<Word>& out) {
  std::vector<std::size_t> first(joined.size() + 1, 0);  // each word's first phoneme
  std::size_t at = sounds_alone(text, {w.text_begin, w.text_begin + w.text_length});
  for (std::size_t k = 0; k < joined.size(); ++k) {
    first[k + 1] = at;
    if (k + 1 < joined.size()) at += sounds_alone(text, joined[k]);
  }
  bool fits = events.size() == phonemes.size();
  for (std::size_t k = 1; fits && k < first.size(); ++k) fits = first[k] > first[k - 1] && first[k] < phonemes.size();
  if (!fits) {
    Word whole = w;
    read_stress(phonemes, whole);
    out.push_back(whole);
    return;
  }
  for (std::size_t k = 0; k < first.size(); ++k) {
    const std::size_t to = k + 1 < first.size() ? first[k + 1] : phonemes.size();
    Word part = w;
    if (k > 0) {
      part.text_begin = joined[k - 1].begin;
      part.text_length = joined[k - 1].end - joined[k - 1].begin;
      part.start_s = static_cast<double>(events[first[k]]);
    }
    read_stress(std::span(phonemes).subspan(first[k], to - first[k]), part);
    out.push_back(part);
  }
}

}  // namespace

void mark_words(std::string_view text, Capture& cap) {
  const std::vector<std::string> spoken = transcribe(text, cap.words);
  std::vector<Word> out;
  out.reserve(cap.words.size() + cap.words.size() / 8);
  for (std::size_t i = 0; i < cap.words.size(); ++i) {
    const Word& w = cap.words[i];
    if (w.text_length == 0 || spoken[i].empty()) {
      out.push_back(w);
      continue;
    }
    std::size_t next_begin = static_cast<std::size_t>(-1);
    for (std::size_t j = i + 1; j < cap.words.size(); ++j)
      if (cap.words[j].text_length > 0 && cap.words[j].text_begin > w.text_begin) {
        next_begin = cap.words[j].text_begin;
        break;
      }
    const std::vector<TextWord> joined = text_words(text, w.text_begin + w.text_length, next_begin);
    const std::vector<std::string_view> phonemes = pieces_of(spoken[i]);
    std::vector<std::size_t> events;  // the samples of the word's phoneme events, markers left out
    const std::size_t end = i + 1 < cap.words.size() ? cap.first_phone[i + 1] : cap.phones.size();
    for (std::size_t e = cap.first_phone[i]; e < end && events.size() < phonemes.size(); ++e)
      if (cap.phones[e].name.empty() || cap.phones[e].name.front() != '(') events.push_back(cap.phones[e].sample);
    // A word starts with its first sound: the word event can come a little
    // before it (~12 ms) and, after "the" before a vowel, at the glide that
    // ends "the" (";" in "D|I2|;").
    Word first = w;
    if (!events.empty()) first.start_s = static_cast<double>(events.front());
    if (joined.empty()) {
      Word one = first;
      read_stress(phonemes, one);
      out.push_back(one);
    } else {
      split_joined(text, first, joined, phonemes, events, out);
    }
  }
  cap.words = std::move(out);
}

}  // namespace mien::speech::detail
