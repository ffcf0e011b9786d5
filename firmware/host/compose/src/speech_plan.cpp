#include "mien/compose/speech_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "mien/speech/espeak.hpp"
#include "mien/speech/phones.hpp"
#include "mien/speech/rhubarb.hpp"
#include "mien/speech/textgrid.hpp"
#include "mien/speech/wav.hpp"

namespace mien::compose {

using script::UtteranceSpec;

using script::Script;
namespace {

// The first tick at which the lips are back at rest after the last segment:
// its end plus the dominance radius of the script's viseme table at its tick
// rate (the carry-over of the last sounds fades there), so the frames show
// the mouth closing whatever the trailing silence.
Tick lips_at_rest_tick(const Script& script) {
  static LipSegment storage[1];
  LipChannel lips;
  if (!ok(lips.configure(*script.config.visemes, script.config.tick_hz, storage, 1)))
    return static_cast<Tick>((script.segments.back().end + 255) / 256);
  return static_cast<Tick>((static_cast<std::int64_t>(script.segments.back().end) + lips.radius() + 255) / 256);
}

// Silence that opens and closes hand-written phones and TextGrids when they
// do not: the mouth starts from and returns to rest.
constexpr double kEdgeSilence = 0.1;  // s

struct Pending {
  const UtteranceSpec* spec;
  std::vector<speech::Segment> segments;  // utterance-relative
  double offset = 0;                      // s: segment time + offset = script time
  std::vector<speech::Word> words;        // text utterances: utterance-relative
  std::vector<speech::TextGridWord> textgrid_words;  // textgrid utterances: file time
  std::vector<std::int16_t> samples;      // utterance audio, sample 0 at `audio_at`
  int sample_rate = 0;
  double audio_at = 0;
};

std::string script_relative(const std::string& script_path, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute()) return file;
  return (std::filesystem::path(script_path).parent_path() / p).string();
}

// Linear resampling of one utterance's audio to the track's rate.
std::vector<std::int16_t> resample(const std::vector<std::int16_t>& in, int from, int to) {
  if (from == to || in.empty()) return in;
  const auto n = static_cast<std::size_t>(std::llround(static_cast<double>(in.size()) * to / from));
  std::vector<std::int16_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * from / to;
    const auto j = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(j);
    const double a = in[std::min(j, in.size() - 1)];
    const double b = in[std::min(j + 1, in.size() - 1)];
    out[i] = static_cast<std::int16_t>(std::lround(a + (b - a) * f));
  }
  return out;
}

}  // namespace

std::vector<Diagnostic> resolve_speech(Script& script, const SpeechOptions& options, SpeechResult& out) {
  std::vector<Diagnostic> errors;
  std::vector<Pending> pending;
  // columns: how far into the attribute's value (0: its start).
  const auto at_source = [](const UtteranceSpec& u, int columns, std::string message) {
    return Diagnostic{{u.source_at.line, u.source_at.column + columns}, std::move(message)};
  };

  // A problem inside a TextGrid or a cue file is reported at its own line
  // and column (FILE:LINE:COL: error:, naming the PHONEME that read it); one
  // the file cannot show (unreadable, a tier= that is not there) at the
  // PHONEME's attribute.
  const auto in_file = [&](const UtteranceSpec& u, const std::string& path, const Diagnostic& e,
                           const char* what) {
    const std::string from = " (read by the PHONEME at " + script.path + ":" + std::to_string(u.at.line) + ":" +
                             std::to_string(u.at.column) + ")";
    if (e.in_request) return Diagnostic{u.tier_at, std::string(what) + " " + path + ": " + e.message};
    if (e.at.line == 0) return at_source(u, 0, std::string(what) + " " + e.message);
    return Diagnostic{{e.at.line, e.at.column == 0 ? 1 : e.at.column}, e.message + from, path};
  };

  // espeak-ng: check the voices, then synthesise every text (mnemonics need
  // a second pass: one batch call for all of them).
  std::vector<speech::SynthRequest> requests;
  std::vector<std::size_t> request_of;
  for (const UtteranceSpec& u : script.utterances) {
    Pending p{&u, {}, u.time, {}, {}, {}, 0, u.time};
    if (u.kind == UtteranceSpec::Kind::text) {
      if (const auto st = speech::check_voice(u.voice); !st) {
        errors.push_back({u.voice_at, st.error().message});
        continue;
      }
      if (options.mnemonics) {
        requests.push_back({u.source, u.voice, u.rate});
        request_of.push_back(pending.size());
      } else {
        speech::SynthOptions so;
        so.keep_audio = options.audio;
        auto r = speech::synthesize(u.source, u.voice, u.rate, so);
        if (!r) {
          errors.push_back({u.at, r.error().message});
          continue;
        }
        p.segments = std::move(r->segments);
        p.words = std::move(r->words);
        p.samples = std::move(r->samples);
        p.sample_rate = r->sample_rate;
      }
    } else {
      if (u.kind == UtteranceSpec::Kind::phones) {
        auto r = speech::parse_phones(u.source);
        if (!r) {
          errors.push_back(at_source(u, r.error().at.column - 1, "phones: " + r.error().message));
          continue;
        }
        p.segments = std::move(*r);
      } else if (u.kind == UtteranceSpec::Kind::textgrid) {
        const std::string path = script_relative(script.path, u.source);
        speech::TextGridOptions tg;
        tg.tier = u.tier;
        auto r = speech::read_textgrid(path, tg);
        if (!r) {
          errors.push_back(in_file(u, path, r.error(), "TextGrid"));
          continue;
        }
        p.segments = std::move(r->segments);
        p.textgrid_words = std::move(r->words);
      } else {
        const std::string path = script_relative(script.path, u.source);
        auto r = speech::read_rhubarb(path);
        if (!r) {
          errors.push_back(in_file(u, path, r.error(), "Rhubarb cues"));
          continue;
        }
        p.segments = std::move(*r);
      }
      if (!u.audio.empty()) {
        const std::string path = script_relative(script.path, u.audio);
        auto w = speech::read_wav(path);
        if (!w) {
          errors.push_back({u.audio_at, "audio: " + w.error().message});
          continue;
        }
        p.samples = std::move(w->samples);
        p.sample_rate = w->sample_rate;
      } else if (options.audio) {
        out.warnings.push_back(script.path + ":" + std::to_string(u.at.line) +
                               ": warning: no audio= for this PHONEME; the WAV is silent there");
      }
      // Open and close with silence; the lead-in goes before `time`, so the
      // phones keep the times the script gives them.
      const double shift = speech::add_silence_bounds(p.segments, kEdgeSilence, kEdgeSilence);
      p.offset = u.time - shift;
    }
    pending.push_back(std::move(p));
  }
  if (!requests.empty() && errors.empty()) {
    speech::SynthOptions so;
    so.keep_audio = options.audio;
    auto r = speech::synthesize_with_mnemonics(requests, so);
    if (!r) {
      const UtteranceSpec& u = *pending[request_of.front()].spec;
      errors.push_back({u.at, r.error().message});
    } else {
      for (std::size_t i = 0; i < request_of.size(); ++i) {
        Pending& p = pending[request_of[i]];
        p.segments = std::move((*r)[i].segments);
        p.words = std::move((*r)[i].words);
        p.samples = std::move((*r)[i].samples);
        p.sample_rate = (*r)[i].sample_rate;
      }
    }
  }
  if (!errors.empty()) return errors;

  // Time order; utterances may follow each other but not overlap.
  std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
    return a.offset + a.segments.front().start_s < b.offset + b.segments.front().start_s;
  });
  for (std::size_t i = 1; i < pending.size(); ++i) {
    const Pending& a = pending[i - 1];
    const Pending& b = pending[i];
    const double a_end = a.offset + a.segments.back().end_s;
    const double b_start = b.offset + b.segments.front().start_s;
    if (b_start < a_end - 1e-9)
      errors.push_back({b.spec->at,
                        "this utterance (from " + std::to_string(b_start) + " s) overlaps the one at line " +
                            std::to_string(a.spec->at.line) + ", which lasts until " + std::to_string(a_end) +
                            " s; start it later"});
  }
  if (pending.size() > 0xFFFF) errors.push_back({{1, 1}, "more than 65535 utterances"});
  if (!errors.empty()) return errors;

  const double hz = script.config.tick_hz;
  const auto q8 = [&](double s) { return static_cast<std::int32_t>(std::llround(std::max(0.0, s) * hz * 256)); };
  if (!pending.empty() && (pending.back().offset + pending.back().segments.back().end_s) * hz >= kMaxLipTick) {
    errors.push_back({pending.back().spec->at,
                      "speech must end within " + std::to_string(kMaxLipTick / static_cast<int>(hz)) +
                          " s at this tick rate (the lip channel's clock)"});
    return errors;
  }
  script.segments.clear();
  script.utterance_of_segment_id.clear();
  for (std::size_t u = 0; u < pending.size(); ++u) {
    const Pending& p = pending[u];
    script.utterance_of_segment_id.push_back(static_cast<std::size_t>(p.spec - script.utterances.data()));
    ResolvedUtterance r{p.spec, p.segments, p.words, p.textgrid_words};
    for (auto& w : r.words) w.start_s = std::max(0.0, w.start_s + p.offset);
    for (auto& w : r.textgrid_words) {
      w.start_s = std::max(0.0, w.start_s + p.offset);
      w.end_s = std::max(0.0, w.end_s + p.offset);
    }
    for (auto& s : r.segments) {
      s.start_s = std::max(0.0, s.start_s + p.offset);
      s.end_s = std::max(0.0, s.end_s + p.offset);
    }
    // A lead-in silence added before time 0 is cut there; what is left of
    // it may be nothing.
    std::erase_if(r.segments, [](const speech::Segment& s) { return s.end_s <= s.start_s; });
    for (const auto& s : r.segments) {
      const std::int32_t a = q8(s.start_s);
      const std::int32_t b = q8(s.end_s);
      if (b <= a) continue;  // shorter than 1/256 tick, or cut at time 0
      const auto half = [&](std::int32_t from, std::int32_t to, Viseme v) {
        LipSegment ls;
        ls.start = from;
        ls.end = to;
        ls.viseme = v;
        ls.reduced = s.reduced;
        ls.utterance = static_cast<std::uint16_t>(u);
        script.segments.push_back(ls);
      };
      if (s.second_half && b - a >= 2) {  // diphthongs: each half gets half the time
        const std::int32_t mid = a + (b - a) / 2;
        half(a, mid, s.viseme);
        half(mid, b, *s.second_half);
      } else {
        half(a, b, s.viseme);
      }
    }
    if (!script.segments.empty())
      script.last_tick = std::max(script.last_tick, lips_at_rest_tick(script));
    out.utterances.push_back(std::move(r));
  }

  if (options.audio) {
    int rate = 0;
    for (const Pending& p : pending)
      if (p.sample_rate > 0 && rate == 0) rate = p.sample_rate;
    out.track.sample_rate = rate > 0 ? rate : 22050;
    const auto length = static_cast<std::size_t>(std::ceil((script.last_tick + 1) / hz * out.track.sample_rate));
    out.track.samples.assign(length, 0);
    for (const Pending& p : pending) {
      if (p.samples.empty()) continue;
      const auto audio = resample(p.samples, p.sample_rate, out.track.sample_rate);
      // Synthesised audio and recordings both start at the utterance's time
      // (segment times count from their sample 0).
      const auto first = static_cast<std::size_t>(std::llround(p.spec->time * out.track.sample_rate));
      if (first + audio.size() > out.track.samples.size()) out.track.samples.resize(first + audio.size(), 0);
      std::copy(audio.begin(), audio.end(), out.track.samples.begin() + static_cast<std::ptrdiff_t>(first));
    }
  }
  return errors;
}

}  // namespace mien::compose
