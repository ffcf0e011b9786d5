// Reading each utterance of a script from its source: espeak-ng for text=,
// the phones, a TextGrid or Rhubarb cues, and the recording of audio=.
#include <filesystem>

#include "mien/compose/detail/speech_parts.hpp"
#include "mien/speech/phones.hpp"
#include "mien/speech/rhubarb.hpp"
#include "mien/speech/wav.hpp"

namespace mien::compose::detail {

using script::Script;
using script::UtteranceSpec;

namespace {

// Silence that opens and closes hand-written phones and TextGrids when they
// do not: the mouth starts from and returns to rest.
constexpr double kEdgeSilence = 0.1;  // s

std::string script_relative(const std::string& script_path, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute()) return file;
  return (std::filesystem::path(script_path).parent_path() / p).string();
}

// columns: how far into the source attribute's value (0: its start).
Diagnostic at_source(const UtteranceSpec& u, int columns, std::string message) {
  return Diagnostic{{u.source_at.line, u.source_at.column + columns}, std::move(message)};
}

// A problem inside a TextGrid or a cue file is reported at its own line and
// column (FILE:LINE:COL: error:, naming the PHONEME that read it); one the
// file cannot show (unreadable, a tier= that is not there) at the PHONEME's
// attribute.
Diagnostic in_file(const Script& script, const UtteranceSpec& u, const std::string& path, const Diagnostic& e,
                   const char* what) {
  const std::string from = " (read by the PHONEME at " + script.path + ":" + std::to_string(u.at.line) + ":" +
                           std::to_string(u.at.column) + ")";
  if (e.in_request) return Diagnostic{u.tier_at, std::string(what) + " " + path + ": " + e.message};
  if (e.at.line == 0) return at_source(u, 0, std::string(what) + " " + e.message);
  return Diagnostic{{e.at.line, e.at.column == 0 ? 1 : e.at.column}, e.message + from, path};
}

void take_synthesis(speech::Synthesis&& s, PendingUtterance& p) {
  p.segments = std::move(s.segments);
  p.words = std::move(s.words);
  p.samples = std::move(s.samples);
  p.sample_rate = s.sample_rate;
}

// text= without mnemonics: one espeak-ng synthesis.
bool read_text(const UtteranceSpec& u, const SpeechOptions& options, PendingUtterance& p,
               std::vector<Diagnostic>& errors) {
  speech::SynthOptions so;
  so.keep_audio = options.audio;
  so.lead_in_s = options.lead_in_s;
  auto r = speech::synthesize(u.source, u.voice, u.rate, so);
  if (!r) {
    errors.push_back({u.at, r.error().message});
    return false;
  }
  take_synthesis(std::move(*r), p);
  return true;
}

bool read_phones(const UtteranceSpec& u, PendingUtterance& p, std::vector<Diagnostic>& errors) {
  auto r = speech::parse_phones(u.source);
  if (!r) {
    errors.push_back(at_source(u, r.error().at.column - 1, "phones: " + r.error().message));
    return false;
  }
  p.segments = std::move(*r);
  return true;
}

bool read_textgrid(const Script& script, const UtteranceSpec& u, PendingUtterance& p,
                   std::vector<Diagnostic>& errors) {
  const std::string path = script_relative(script.path, u.source);
  speech::TextGridOptions tg;
  tg.tier = u.tier;
  auto r = speech::read_textgrid(path, tg);
  if (!r) {
    errors.push_back(in_file(script, u, path, r.error(), "TextGrid"));
    return false;
  }
  p.segments = std::move(r->segments);
  p.textgrid_words = std::move(r->words);
  return true;
}

bool read_rhubarb(const Script& script, const UtteranceSpec& u, PendingUtterance& p,
                  std::vector<Diagnostic>& errors) {
  const std::string path = script_relative(script.path, u.source);
  auto r = speech::read_rhubarb(path);
  if (!r) {
    errors.push_back(in_file(script, u, path, r.error(), "Rhubarb cues"));
    return false;
  }
  p.segments = std::move(*r);
  return true;
}

// The recording named by audio= of a phones, TextGrid or Rhubarb utterance.
bool read_recording(const Script& script, const UtteranceSpec& u, const SpeechOptions& options,
                    PendingUtterance& p, std::vector<Diagnostic>& errors, std::vector<std::string>& warnings) {
  if (u.audio.empty()) {
    if (options.audio)
      warnings.push_back(script.path + ":" + std::to_string(u.at.line) +
                         ": warning: no audio= for this PHONEME; the WAV is silent there");
    return true;
  }
  auto w = speech::read_wav(script_relative(script.path, u.audio));
  if (!w) {
    errors.push_back({u.audio_at, "audio: " + w.error().message});
    return false;
  }
  p.samples = std::move(w->samples);
  p.sample_rate = w->sample_rate;
  return true;
}

// Phones, a TextGrid or Rhubarb cues with their recording, opened and closed
// with silence; the lead-in goes before `time`, so the phones keep the times
// the script gives them.
bool read_timed(const Script& script, const UtteranceSpec& u, const SpeechOptions& options, PendingUtterance& p,
                std::vector<Diagnostic>& errors, std::vector<std::string>& warnings) {
  const bool read = u.kind == UtteranceSpec::Kind::phones     ? read_phones(u, p, errors)
                    : u.kind == UtteranceSpec::Kind::textgrid ? read_textgrid(script, u, p, errors)
                                                              : read_rhubarb(script, u, p, errors);
  if (!read || !read_recording(script, u, options, p, errors, warnings)) return false;
  const double shift = speech::add_silence_bounds(p.segments, kEdgeSilence, kEdgeSilence);
  p.offset = u.time - shift;
  return true;
}

// With mnemonics: every text= of the script in one batch call (espeak-ng
// synthesises twice); request_of[i] is the pending utterance of request i.
void synthesize_batch(const std::vector<speech::SynthRequest>& requests, const std::vector<std::size_t>& request_of,
                      const SpeechOptions& options, std::vector<PendingUtterance>& pending,
                      std::vector<Diagnostic>& errors) {
  speech::SynthOptions so;
  so.keep_audio = options.audio;
  so.lead_in_s = options.lead_in_s;
  auto r = speech::synthesize_with_mnemonics(requests, so);
  if (!r) {
    errors.push_back({pending[request_of.front()].spec->at, r.error().message});
    return;
  }
  for (std::size_t i = 0; i < request_of.size(); ++i) take_synthesis(std::move((*r)[i]), pending[request_of[i]]);
}

}  // namespace

std::vector<PendingUtterance> read_utterances(const Script& script, const SpeechOptions& options,
                                              std::vector<Diagnostic>& errors, std::vector<std::string>& warnings) {
  std::vector<PendingUtterance> pending;
  std::vector<speech::SynthRequest> requests;
  std::vector<std::size_t> request_of;
  for (const UtteranceSpec& u : script.utterances) {
    PendingUtterance p;
    p.spec = &u;
    p.offset = u.time;
    if (u.kind == UtteranceSpec::Kind::text) {
      if (const auto st = speech::check_voice(u.voice); !st) {
        errors.push_back({u.voice_at, st.error().message});
        continue;
      }
      if (options.mnemonics) {
        requests.push_back({u.source, u.voice, u.rate});
        request_of.push_back(pending.size());
      } else if (!read_text(u, options, p, errors)) {
        continue;
      }
    } else if (!read_timed(script, u, options, p, errors, warnings)) {
      continue;
    }
    pending.push_back(std::move(p));
  }
  if (!requests.empty() && errors.empty()) synthesize_batch(requests, request_of, options, pending, errors);
  return pending;
}

}  // namespace mien::compose::detail
