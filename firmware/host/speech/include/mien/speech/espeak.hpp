// mien speech front-end: text -> phoneme segments + audio with libespeak-ng.
//
// espeak-ng is global-state C. This wrapper initialises it once per process
// (on first use, AUDIO_OUTPUT_SYNCHRONOUS, phoneme events on) and serialises
// every call through one mutex, but it is NOT meant for concurrent use: the
// library keeps a single current voice / rate / event mode, and espeak-ng's
// output for an utterance depends slightly on what it synthesised before in
// the same process (a few samples to ~50 ms at clause ends; see below). Call
// it from one thread.
//
// Facts about espeak-ng 1.51 this relies on (checked by tests/firmware/host/speech):
//   * One synthesis delivers the audio (int16 mono at the rate espeak_Initialize
//     returns, 22050 Hz) and, in the same callbacks, espeakEVENT_PHONEME events.
//     Each event's `sample` field is the exact sample index of the phoneme
//     start (`audio_position` is the same in ms, truncated); a phoneme lasts
//     until the next phoneme event; the last one ends at the end of the audio.
//   * The first phoneme event is the first sound (no leading pause event; it is
//     at sample 0 for a vowel-initial text, a few ms later otherwise). Clause
//     ends come as "_:" (~300 ms) followed by a zero-length "_"; with
//     espeakENDPAUSE the utterance ends in "_:" + "_" at the audio's end.
//     Word boundaries produce no phoneme event (only espeakEVENT_WORD).
//   * With espeakINITIALIZE_PHONEME_IPA the events carry IPA instead of the
//     mnemonic; pauses then have an empty name. The IPA and mnemonic runs of
//     one text give the same phoneme sequence 1:1 (verified on all 131
//     non-MBROLA voices), with timings that differ by up to ~50 ms because of
//     the history effect above; so mnemonics are only ever used as labels and
//     all timing comes from the IPA run.
//   * Some phoneme tables emit language-switch markers "(en)" as phoneme
//     events and a few non-pause phonemes with empty IPA (";", "@-").
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/diagnostic.hpp"
#include "mien/speech/segment.hpp"

namespace mien::speech {

struct SynthOptions {
  // The utterance opens with silence lasting at least this long: espeak-ng
  // starts a vowel-initial text at sample 0, so the audio is padded with
  // zeros in front until the first phoneme starts at >= lead_in_s.
  double lead_in_s = 0.05;
  // Ask espeak-ng for a sentence pause at the end (espeakENDPAUSE, as the
  // espeak-ng program does), so the mouth has time to return to rest.
  bool end_pause = true;
  // The closing silence lasts at least this long (zeros appended if needed).
  double min_tail_s = 0.05;
  // Keep the audio samples (the frames path only needs the segments).
  bool keep_audio = true;
};

// A word of the text: where it starts in the audio and which characters of
// the text it is. espeak-ng reports words (espeakEVENT_WORD) but joins some
// ("from the", "on the": one event, one transcribed word "f|r|V|m|D|@");
// such a pair is split by spelling, each leading word taking as many of the
// joined phonemes as it has spoken alone, so every word of the text has its
// own entry.
struct Word {
  double start_s = 0.0;        // its first sound, seconds from the start of the utterance (as segments)
  std::size_t text_begin = 0;  // in characters (code points) of the text, 0-based
  std::size_t text_length = 0; // in characters
  // Lexical stress from espeak-ng's own transcription of the text
  // (espeak_TextToPhonemes, the mnemonics `espeak-ng -x` prints with ' and ,
  // before the stressed vowel): 2 primary, 1 secondary only, 0 unstressed
  // (a function word), -1 unknown (the clause's words and transcription did
  // not pair up, e.g. digits read as several words).
  int stress = -1;
  // Where the strongest stressed vowel is: its index among the word's
  // phonemes, of phoneme_count (0 when stress <= 0).
  std::size_t stressed_phoneme = 0;
  std::size_t phoneme_count = 0;
};

struct Synthesis {
  std::vector<Segment> segments;  // contiguous, opens and closes with sil
  std::vector<Word> words;        // in order
  std::vector<std::int16_t> samples;  // mono; empty if !keep_audio
  int sample_rate = 0;                // as reported by espeak_Initialize (22050)
  std::size_t sample_count = 0;       // audio length, also when !keep_audio
  double duration_s() const noexcept {
    return sample_rate > 0 ? static_cast<double>(sample_count) / sample_rate : 0.0;
  }
};

// Synthesises `text` (UTF-8; [[...]] is espeak-ng phoneme input) with one
// espeak-ng run and returns segments (with IPA and visemes; `phoneme` is only
// set for pauses) and audio. Segment boundaries are exact sample positions:
// start_s = sample / sample_rate, and the last segment ends exactly at
// sample_count / sample_rate.
//   voice:    espeak-ng voice or language name: "en-us", "en-gb", "de", "fr",
//             "es", "fi", "nl", "gmw/en-GB-x-rp", "English (America)" ...
//   rate_wpm: words per minute, 80..450 (mien/speech_rate.hpp); 0 = espeak-ng's default (175).
// Errors: unknown voice, bad rate, empty text, espeak-ng failing to
// initialise (names the Debian package espeak-ng-data).
Expected<Synthesis> synthesize(std::string_view text, std::string_view voice = "en-us",
                             int rate_wpm = 0, const SynthOptions& options = {});

struct SynthRequest {
  std::string text;
  std::string voice = "en-us";
  int rate_wpm = 0;
};

// For `mien phonemes`: synthesises every request exactly as synthesize()
// would (in order, so timings equal those of a process that calls
// synthesize() on the same requests in the same order), then runs espeak-ng
// a second time per request in mnemonic mode to fill Segment::phoneme. The
// two runs are checked to align 1:1; a mismatch is an error.
Expected<std::vector<Synthesis>> synthesize_with_mnemonics(std::span<const SynthRequest> requests,
                                                         const SynthOptions& options = {});

struct VoiceInfo {
  std::string name;        // "English (America)"
  std::string identifier;  // "gmw/en-US"
  std::vector<std::string> languages;  // "en-us", "en"
};
// The installed (non-MBROLA) voices.
Expected<std::vector<VoiceInfo>> list_voices();

// Checks a voice name without synthesising (same rules and error as synthesize()).
Expected<void> check_voice(std::string_view voice);

}  // namespace mien::speech
