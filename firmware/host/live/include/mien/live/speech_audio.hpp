// mien serve's own audio output (docs/live.md, "Audio"): a say's espeak-ng
// samples to the sound device, each clip's sample 0 heard when the output
// shows the tick the request's speech starts at, and an interrupt silent
// within one device buffer.
//
//  * AudioSchedule is the mixer, without a device: the device's callback
//    asks it for each buffer with the output tick at which that buffer's
//    first sample will be heard (fractional: the steady clock's position
//    between frames, plus the buffer queued ahead of it). A clip not started
//    yet begins at the sample of its tick (late: as far into it as the
//    clock is, so it stays in sync); once started it plays on without
//    re-syncing (no glitch for clock jitter). silence(first) cuts every clip
//    of request `first` and later: the next buffer ramps them to zero over
//    kCutRampSamples and drops them.
//  * SpeechAudio opens the device (SDL2 audio, callback mode, mono int16 at
//    espeak-ng's 22050 Hz, kBufferSamples a buffer) and feeds it from the
//    schedule. SDL_AUDIODRIVER chooses the driver: "dummy" plays nowhere,
//    "disk" writes the samples to SDL_DISKAUDIOFILE (tests and CI).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "mien/engine/fixed.hpp"

namespace mien::live {

// 128 samples at 22050 Hz = 5.8 ms: the device holds this buffer and the
// one it plays, so an interrupt is silent ≤ 5.8 ms + 5.8 ms + the ramp after
// the session takes it (≤ 14.5 ms; 256 samples measured 25 ms median, over
// the 20 ms); a smaller buffer costs more wake-ups of the audio
// thread (172 a second here) and risks underruns on a loaded machine.
constexpr std::uint16_t kBufferSamples = 128;
// A cut clip falls to zero over 64 samples (2.9 ms): no click.
constexpr std::size_t kCutRampSamples = 64;

struct AudioClip {
  std::uint32_t request = 0;  // the request's number (its tag)
  Tick tick = 0;              // the output tick sample 0 is heard at
  std::vector<std::int16_t> samples;
};

// What the schedule did, for `state` and the tests (sample counts since the
// device opened).
struct AudioStats {
  std::uint64_t samples = 0;  // delivered to the device
  std::uint32_t clips = 0;    // started
  std::uint32_t cut = 0;      // cut by an interrupt while playing
  std::uint32_t late = 0;     // started after their first sample's time (the part past skipped)
  // The newest clip started: its request, tick, the device sample its
  // sample 0 fell on (negative when it started late), and where it stopped
  // (-1 while it plays). A later clip of the same request (a say's later
  // clause) continues it: the first clip's start and sound, the last's stop.
  std::uint32_t last_request = 0;
  Tick last_tick = 0;
  std::int64_t last_start = 0;
  std::int64_t last_stop = -1;
  // When its first sound (first non-zero sample) and its end or cut's
  // silence are heard, steady-clock ns (0: not yet): the benchmarks'.
  std::int64_t last_sound_ns = 0;
  std::int64_t last_silent_ns = 0;
};

class AudioSchedule {
 public:
  AudioSchedule(int sample_rate, int tick_hz) : rate_(sample_rate), hz_(tick_hz) {}
  // Session side.
  void add(AudioClip clip);
  void silence(std::uint32_t first_request);
  // Device side: n samples into out, out[0] heard at output tick `at_tick`,
  // at heard_ns on the steady clock.
  void fill(std::int16_t* out, std::size_t n, double at_tick, std::int64_t heard_ns = 0);
  AudioStats stats() const;
  int sample_rate() const { return rate_; }

 private:
  struct Playing {
    AudioClip clip;
    std::int64_t position = -1;  // the next sample; -1: not started
    std::int64_t first_loud = 0;  // the first non-zero sample
    bool cut = false;
  };
  void mix(Playing& p, std::int16_t* out, std::size_t n, double at_tick, std::int64_t heard_ns);
  int rate_, hz_;
  mutable std::mutex mutex_;
  std::vector<Playing> clips_;
  AudioStats stats_;
};

class SpeechAudio {
 public:
  // tick_now(): the output tick shown now, fractional (steady clock).
  // nullptr, with why on `error`, when no device opens.
  static std::unique_ptr<SpeechAudio> open(int tick_hz, std::function<double()> tick_now, std::string& error);
  ~SpeechAudio();
  SpeechAudio(const SpeechAudio&) = delete;
  SpeechAudio& operator=(const SpeechAudio&) = delete;
  AudioSchedule& schedule() { return schedule_; }
  AudioStats stats() const { return schedule_.stats(); }
  int sample_rate() const { return schedule_.sample_rate(); }
  const std::string& driver() const { return driver_; }
  std::uint16_t buffer_samples() const { return buffer_; }

 private:
  SpeechAudio(int tick_hz, std::function<double()> tick_now);
  static void callback(void* self, std::uint8_t* stream, int bytes);
  AudioSchedule schedule_;
  std::function<double()> tick_now_;
  std::uint32_t device_ = 0;
  std::uint16_t buffer_ = kBufferSamples;
  int hz_;
  std::string driver_;
};

}  // namespace mien::live
