// libespeak-ng wrapper: one synthesis -> phoneme segments + audio.
// See espeak.hpp for the espeak-ng behaviour this relies on.
#include <espeak-ng/espeak_ng.h>
#include <espeak-ng/speak_lib.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "mien/text.hpp"
#include "mien/speech/espeak.hpp"
#include "mien/speech/espeak_events.hpp"
#include "mien/speech_rate.hpp"
#include "utf8.hpp"

namespace mien::speech {

namespace {

constexpr int kDefaultRate = espeakRATE_NORMAL;  // 175 wpm, espeak-ng's default
static_assert(kMinSpeechRateWpm == espeakRATE_MINIMUM && kMaxSpeechRateWpm == espeakRATE_MAXIMUM,
              "mien/speech_rate.hpp must state espeak-ng's rate range");

// The exact sample of an event: `sample` (count_samples + position in the
// current buffer) when it agrees with `audio_position` (the same in
// truncated ms), the ms otherwise.
std::size_t event_sample(const espeak_EVENT& e, int sample_rate) {
  const double ms_from_sample = static_cast<double>(e.sample) * 1000.0 / sample_rate;
  if (e.sample >= 0 && std::fabs(ms_from_sample - e.audio_position) < 1.0 + 1e-9) return static_cast<std::size_t>(e.sample);
  return static_cast<std::size_t>(std::max(0, e.audio_position)) * static_cast<std::size_t>(sample_rate) / 1000u;
}

// What one synthesis run collects; passed to espeak-ng as user_data.
struct Capture {
  std::vector<std::int16_t>* audio = nullptr;  // null: only count
  std::size_t sample_count = 0;
  std::vector<PhonemeEvent> phones;
  std::vector<Word> words;  // start_s holds the sample index until build_segments
  std::vector<std::size_t> first_phone;  // per word: index in `phones` of the first event after it
  int sample_rate = 22050;
};

extern "C" {
static int mien_speech_synth_callback(short* wav, int numsamples, espeak_EVENT* events) {
  if (events == nullptr) return 0;
  auto* cap = static_cast<Capture*>(events->user_data);  // also set on the terminator
  if (cap == nullptr) return 0;
  if (wav != nullptr && numsamples > 0) {
    const auto n = static_cast<std::size_t>(numsamples);
    if (cap->audio != nullptr) cap->audio->insert(cap->audio->end(), wav, wav + n);
    cap->sample_count += n;
  }
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type == espeakEVENT_WORD) {
      // A word event without text (espeak-ng sends one at the final stop
      // once some other voices have been used in the process) is no word.
      if (e->text_position <= 0 || e->length <= 0) continue;
      Word w;
      w.start_s = static_cast<double>(event_sample(*e, cap->sample_rate));
      w.text_begin = static_cast<std::size_t>(e->text_position - 1);  // 1-based, in characters
      w.text_length = static_cast<std::size_t>(std::max(0, e->length));
      cap->words.push_back(w);
      cap->first_phone.push_back(cap->phones.size());
      continue;
    }
    if (e->type != espeakEVENT_PHONEME) continue;
    PhonemeEvent p;
    p.sample = event_sample(*e, cap->sample_rate);
    // id.string: up to 8 bytes, NUL-terminated only if shorter.
    const std::size_t len = strnlen(e->id.string, sizeof(e->id.string));
    p.name = std::string(detail::trim_incomplete_utf8(std::string_view(e->id.string, len)));
    cap->phones.push_back(std::move(p));
  }
  return 0;  // continue
}
}

std::string lower(std::string_view s) { return ascii_lower(s); }

Diagnostic make_error(std::string m) { return Diagnostic::unplaced(std::move(m)); }

const char* const kVoiceHelp =
    " (run `espeak-ng --voices`, from the Debian package espeak-ng, to list the installed voices; names like "
    "en-us, en-gb, de, fr, es, fi, nl work)";

class Engine {
 public:
  std::mutex mu;

  // Everything below is called with `mu` held.

  Expected<void> ensure(bool ipa) {
    if (failed_) return make_error(init_error_);
    if (initialised_ && ipa == ipa_mode_) return {};
    const int options = espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT |
                        (ipa ? espeakINITIALIZE_PHONEME_IPA : 0);
    // Re-initialising (to switch between IPA and mnemonic events) is the only
    // way to change the event mode; espeak-ng then starts one more idle
    // thread, so the mode is switched only when needed.
    // espeak-ng prints its own complaints to stderr; mien reports them in
    // its FILE:LINE:COL form (init_error_), so they are kept off stderr.
    const int saved_stderr = ::dup(2);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (saved_stderr >= 0 && null_fd >= 0) ::dup2(null_fd, 2);
    const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, options);
    if (saved_stderr >= 0 && null_fd >= 0) ::dup2(saved_stderr, 2);
    if (null_fd >= 0) ::close(null_fd);
    if (saved_stderr >= 0) ::close(saved_stderr);
    if (rate <= 0) {
      failed_ = true;
      init_error_ = "espeak-ng failed to initialise";
      espeak_ng_InitializePath(nullptr);
      espeak_ng_ERROR_CONTEXT ctx = nullptr;
      const espeak_ng_STATUS st = espeak_ng_Initialize(&ctx);
      if (st != ENS_OK) {
        char* buf = nullptr;
        std::size_t len = 0;
        if (FILE* mem = open_memstream(&buf, &len)) {
          espeak_ng_PrintStatusCodeMessage(st, mem, ctx);
          std::fclose(mem);
        }
        std::string detail = buf != nullptr ? std::string(buf, len) : std::string();
        std::free(buf);
        while (!detail.empty() && (detail.back() == '\n' || detail.back() == '.')) detail.pop_back();
        if (detail.rfind("Error: ", 0) == 0) detail.erase(0, 7);
        if (!detail.empty()) init_error_ += ": " + detail;
      }
      espeak_ng_ClearErrorContext(&ctx);
      init_error_ +=
          " - its phoneme data is missing or unreadable; install the Debian package espeak-ng-data "
          "(apt-get install espeak-ng-data), or point ESPEAK_DATA_PATH at the directory holding espeak-ng-data";
      return make_error(init_error_);
    }
    espeak_SetSynthCallback(mien_speech_synth_callback);
    initialised_ = true;
    ipa_mode_ = ipa;
    sample_rate_ = rate;
    voice_.clear();  // re-initialising forgets the voice and the rate
    rate_ = -1;
    return {};
  }

  int sample_rate() const { return sample_rate_; }

  Expected<void> set_voice(std::string_view name) {
    if (name == voice_ && !voice_.empty()) return {};
    voice_.clear();
    const std::string n(name);
    if (n.empty()) return make_error(std::string("empty espeak-ng voice name") + kVoiceHelp);
    const std::string ln = lower(n);
    if (ln.rfind("mb-", 0) == 0 || ln.rfind("mb/", 0) == 0) {
      return make_error("espeak-ng voice '" + n + "' is an MBROLA voice; mien uses espeak-ng's own voices" +
                        kVoiceHelp);
    }
    bool ok = false;
    if (n.find_first_of("\n\r") == std::string::npos) ok = espeak_SetVoiceByName(n.c_str()) == EE_OK;
    if (!ok) {
      // A language name such as "en-gb" (espeak_SetVoiceByName only knows
      // voice file and display names): pick the installed voice that lists
      // it with the best priority.
      const espeak_VOICE** voices = espeak_ListVoices(nullptr);
      const espeak_VOICE* best = nullptr;
      int best_priority = 1000;
      for (int i = 0; voices != nullptr && voices[i] != nullptr; ++i) {
        const espeak_VOICE* v = voices[i];
        if (v->identifier == nullptr || std::strncmp(v->identifier, "mb/", 3) == 0) continue;
        for (const char* p = v->languages; p != nullptr && *p != 0; p += std::strlen(p + 1) + 2) {
          const int priority = static_cast<unsigned char>(*p);
          if (lower(p + 1) == ln && priority < best_priority) {
            best = v;
            best_priority = priority;
          }
        }
      }
      if (best != nullptr) ok = espeak_SetVoiceByName(best->identifier) == EE_OK;
    }
    if (!ok) return make_error("unknown espeak-ng voice '" + n + "'" + kVoiceHelp);
    voice_ = n;
    rate_ = -1;  // set the rate again after a voice change
    return {};
  }

  Expected<void> set_rate(int wpm) {
    const int r = wpm == 0 ? kDefaultRate : wpm;
    if (r < kMinSpeechRateWpm || r > kMaxSpeechRateWpm) {
      return make_error("speech rate " + std::to_string(wpm) + " words per minute is out of range (" +
                        std::to_string(kMinSpeechRateWpm) + ".." + std::to_string(kMaxSpeechRateWpm) +
                        "; 0 = espeak-ng's default, " + std::to_string(kDefaultRate) + ")");
    }
    if (r == rate_) return {};
    if (espeak_SetParameter(espeakRATE, r, 0) != EE_OK) {
      return make_error("espeak-ng rejected the speech rate " + std::to_string(r));
    }
    rate_ = r;
    return {};
  }

  Expected<void> run(std::string_view text, bool end_pause, Capture& cap) {
    cap.sample_rate = sample_rate_;
    const std::string t(text);  // NUL-terminated copy
    unsigned flags = espeakCHARS_UTF8 | espeakPHONEMES;
    if (end_pause) flags |= espeakENDPAUSE;
    const espeak_ERROR r = espeak_Synth(t.c_str(), t.size() + 1, 0, POS_CHARACTER, 0, flags, nullptr, &cap);
    if (r != EE_OK) return make_error("espeak-ng synthesis failed (error " + std::to_string(static_cast<int>(r)) + ")");
    return {};
  }

 private:
  bool initialised_ = false;
  bool failed_ = false;
  bool ipa_mode_ = true;
  int sample_rate_ = 0;
  std::string init_error_;
  std::string voice_;
  int rate_ = -1;
};

Engine& engine() {
  static Engine e;
  return e;
}

bool blank(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; });
}

Expected<void> check_options(const SynthOptions& o) {
  if (!(o.lead_in_s >= 0.0) || o.lead_in_s > 60.0) return make_error("lead_in_s must be in [0, 60] seconds");
  if (!(o.min_tail_s >= 0.0) || o.min_tail_s > 60.0) return make_error("min_tail_s must be in [0, 60] seconds");
  return {};
}

std::size_t lead_in_samples(const SynthOptions& o, int sample_rate) {
  return static_cast<std::size_t>(std::llround(o.lead_in_s * sample_rate));
}
std::size_t tail_samples(const SynthOptions& o, int sample_rate) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(o.min_tail_s * sample_rate)));
}

void mark_words(std::string_view text, Capture& cap);

// One synthesis in IPA mode (the engine must be in IPA mode, voice and rate set).
// With keep_audio, out.samples holds `reserve_front` zeros and then the audio
// (pad_audio trims the zeros to the lead-in actually needed), so the
// audio is never moved or re-allocated after synthesis.
Expected<void> synth_ipa(Engine& eng, std::string_view text, int rate_wpm, const SynthOptions& options, Synthesis& out,
                 std::vector<PhonemeEvent>& phones, std::size_t& reserve_front) {
  Capture cap;
  reserve_front = 0;
  if (options.keep_audio) {
    const int sr = eng.sample_rate();
    reserve_front = std::max<std::size_t>(1, lead_in_samples(options, sr));
    // Room for the whole utterance (espeak-ng speaks ~12 characters a second
    // at 175 wpm), so the buffer rarely grows; untouched capacity costs nothing.
    const double wpm = rate_wpm == 0 ? kDefaultRate : rate_wpm;
    const double est_s = 1.0 + 1.25 * static_cast<double>(text.size()) / 12.0 * (kDefaultRate / wpm);
    out.samples.reserve(reserve_front + static_cast<std::size_t>(est_s * sr) + tail_samples(options, sr));
    out.samples.assign(reserve_front, std::int16_t{0});
    cap.audio = &out.samples;
  }
  if (Expected<void> s = eng.run(text, options.end_pause, cap); !s) return s;
  mark_words(text, cap);
  out.sample_rate = eng.sample_rate();
  out.sample_count = cap.sample_count;
  phones = std::move(cap.phones);
  out.words = std::move(cap.words);
  return {};
}

// build_segments' padding on the audio: out.samples holds `reserve_front`
// zeros and then the audio; keep pad.lead of the zeros, append pad.tail.
void pad_audio(const SilencePadding& pad, std::size_t reserve_front, std::vector<std::int16_t>& samples) {
  if (reserve_front >= pad.lead) {
    samples.erase(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(reserve_front - pad.lead));
  } else {
    samples.insert(samples.begin(), pad.lead - reserve_front, std::int16_t{0});
  }
  samples.insert(samples.end(), pad.tail, std::int16_t{0});
}

// The segments of one synthesis, and with keep_audio its audio padded to match.
void finish(const std::vector<PhonemeEvent>& phones, const std::vector<std::string>& mnemonics,
            const SynthOptions& options, std::size_t reserve_front, Synthesis& out) {
  const SilencePadding pad = build_segments(phones, mnemonics, options, out);
  if (options.keep_audio) pad_audio(pad, reserve_front, out.samples);
}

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

// Every word of the text with its own start (a sample index here) and
// stress: the word events with their transcribed words, a joined pair
// split in two.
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

std::string strip_mnemonic(std::string_view m) {
  std::string o;
  for (char c : m) {
    if (c != '\'' && c != ',') o.push_back(c);
  }
  return o;
}

}  // namespace

Expected<Synthesis> synthesize(std::string_view text, std::string_view voice, int rate_wpm,
                             const SynthOptions& options) {
  if (Expected<void> s = check_options(options); !s) return s.error();
  if (blank(text)) return make_error("empty text: nothing to synthesise");
  Engine& eng = engine();
  std::lock_guard<std::mutex> lock(eng.mu);
  if (Expected<void> s = eng.ensure(true); !s) return s.error();
  if (Expected<void> s = eng.set_voice(voice); !s) return s.error();
  if (Expected<void> s = eng.set_rate(rate_wpm); !s) return s.error();
  Synthesis out;
  std::vector<PhonemeEvent> phones;
  std::size_t front = 0;
  if (Expected<void> s = synth_ipa(eng, text, rate_wpm, options, out, phones, front); !s) return s.error();
  finish(phones, {}, options, front, out);
  return out;
}

Expected<std::vector<Synthesis>> synthesize_with_mnemonics(std::span<const SynthRequest> requests,
                                                         const SynthOptions& options) {
  if (Expected<void> s = check_options(options); !s) return s.error();
  for (const SynthRequest& r : requests) {
    if (blank(r.text)) return make_error("empty text: nothing to synthesise");
  }
  Engine& eng = engine();
  std::lock_guard<std::mutex> lock(eng.mu);
  std::vector<Synthesis> out(requests.size());
  std::vector<std::vector<PhonemeEvent>> ipa(requests.size());
  std::vector<std::size_t> front(requests.size(), 0);
  // All IPA runs first, exactly as synthesize() would do them.
  if (Expected<void> s = eng.ensure(true); !s) return s.error();
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (Expected<void> s = eng.set_voice(requests[k].voice); !s) return s.error();
    if (Expected<void> s = eng.set_rate(requests[k].rate_wpm); !s) return s.error();
    if (Expected<void> s = synth_ipa(eng, requests[k].text, requests[k].rate_wpm, options, out[k], ipa[k], front[k]); !s) {
      return s.error();
    }
  }
  // Then the mnemonic runs, for labels only.
  if (Expected<void> s = eng.ensure(false); !s) return s.error();
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (Expected<void> s = eng.set_voice(requests[k].voice); !s) return s.error();
    if (Expected<void> s = eng.set_rate(requests[k].rate_wpm); !s) return s.error();
    Capture cap;
    if (Expected<void> s = eng.run(requests[k].text, options.end_pause, cap); !s) return s.error();
    const std::vector<PhonemeEvent>& a = ipa[k];
    const std::vector<PhonemeEvent>& m = cap.phones;
    bool aligned = a.size() == m.size();
    for (std::size_t i = 0; aligned && i < a.size(); ++i) {
      const bool m_pause = !m[i].name.empty() && m[i].name.front() == '_';
      const bool m_marker = !m[i].name.empty() && m[i].name.front() == '(';
      const bool a_marker = !a[i].name.empty() && a[i].name.front() == '(';
      if ((m_pause && !a[i].name.empty()) || m_marker != a_marker) aligned = false;
    }
    if (!aligned) {
      return make_error("espeak-ng's mnemonic and IPA runs of \"" + requests[k].text +
                        "\" do not align (" + std::to_string(m.size()) + " vs " + std::to_string(a.size()) +
                        " phonemes)");
    }
    std::vector<std::string> names;
    names.reserve(m.size());
    for (const PhonemeEvent& p : m) names.push_back(strip_mnemonic(p.name));
    finish(a, names, options, front[k], out[k]);
  }
  return out;
}

Expected<std::vector<VoiceInfo>> list_voices() {
  Engine& eng = engine();
  std::lock_guard<std::mutex> lock(eng.mu);
  if (Expected<void> s = eng.ensure(true); !s) return s.error();
  std::vector<VoiceInfo> out;
  const espeak_VOICE** voices = espeak_ListVoices(nullptr);
  for (int i = 0; voices != nullptr && voices[i] != nullptr; ++i) {
    const espeak_VOICE* v = voices[i];
    if (v->identifier == nullptr || std::strncmp(v->identifier, "mb/", 3) == 0) continue;
    VoiceInfo info;
    info.name = v->name != nullptr ? v->name : "";
    info.identifier = v->identifier;
    for (const char* p = v->languages; p != nullptr && *p != 0; p += std::strlen(p + 1) + 2) {
      info.languages.emplace_back(p + 1);
    }
    out.push_back(std::move(info));
  }
  return out;
}

Expected<void> check_voice(std::string_view voice) {
  Engine& eng = engine();
  std::lock_guard<std::mutex> lock(eng.mu);
  if (Expected<void> s = eng.ensure(true); !s) return s;
  return eng.set_voice(voice);
}

}  // namespace mien::speech
