// SpeechAudio on SDL2's audio (speech_audio.hpp); speech_audio_none.cpp
// where the build has no SDL2 (the cross builds).
#include <SDL.h>

#include <chrono>

#include "mien/live/speech_audio.hpp"

namespace mien::live {

// 22050 Hz: espeak-ng's rate (mien/speech/espeak.hpp); SDL converts if the
// device runs at another.
SpeechAudio::SpeechAudio(int tick_hz, std::function<double()> tick_now)
    : schedule_(22050, tick_hz), tick_now_(std::move(tick_now)), hz_(tick_hz) {}

SpeechAudio::~SpeechAudio() {
  if (device_ != 0) SDL_CloseAudioDevice(device_);
  SDL_QuitSubSystem(SDL_INIT_AUDIO);
}

std::unique_ptr<SpeechAudio> SpeechAudio::open(int tick_hz, std::function<double()> tick_now, std::string& error) {
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) {
    error = std::string("no audio (") + SDL_GetError() + ")";
    return nullptr;
  }
  std::unique_ptr<SpeechAudio> a(new SpeechAudio(tick_hz, std::move(tick_now)));
  SDL_AudioSpec want{};
  want.freq = a->schedule_.sample_rate();
  want.format = AUDIO_S16SYS;
  want.channels = 1;
  want.samples = kBufferSamples;
  want.callback = &SpeechAudio::callback;
  want.userdata = a.get();
  SDL_AudioSpec have{};
  a->device_ = SDL_OpenAudioDevice(nullptr, 0, &want, &have, 0);
  if (a->device_ == 0) {
    error = std::string("no audio device (") + SDL_GetError() + ")";
    return nullptr;  // the destructor quits the subsystem
  }
  a->buffer_ = have.samples;
  const char* driver = SDL_GetCurrentAudioDriver();
  a->driver_ = driver != nullptr ? driver : "?";
  SDL_PauseAudioDevice(a->device_, 0);
  return a;
}

// SDL's audio thread: the buffer it asks for is heard after the one the
// device plays now, one buffer from now.
void SpeechAudio::callback(void* self, std::uint8_t* stream, int bytes) {
  auto* a = static_cast<SpeechAudio*>(self);
  const double ahead_s = static_cast<double>(a->buffer_) / a->schedule_.sample_rate();
  const double at = a->tick_now_() + ahead_s * a->hz_;
  const std::int64_t now_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  a->schedule_.fill(reinterpret_cast<std::int16_t*>(stream), static_cast<std::size_t>(bytes) / sizeof(std::int16_t), at,
                    now_ns + static_cast<std::int64_t>(ahead_s * 1e9));
}

}  // namespace mien::live
