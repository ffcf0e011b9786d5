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
#include "espeak_capture.hpp"
#include "utf8.hpp"

namespace mien::speech {

namespace {

using detail::Capture;
using detail::mark_words;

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
