// SpeechAudio in a build without SDL2 (the cross builds): no device opens.
#include "mien/live/speech_audio.hpp"

namespace mien::live {

SpeechAudio::SpeechAudio(int tick_hz, std::function<double()> tick_now)
    : schedule_(22050, tick_hz), tick_now_(std::move(tick_now)), hz_(tick_hz) {}
SpeechAudio::~SpeechAudio() = default;

std::unique_ptr<SpeechAudio> SpeechAudio::open(int, std::function<double()>, std::string& error) {
  error = "no audio (this build has no SDL2: install libsdl2-dev and rebuild)";
  return nullptr;
}

void SpeechAudio::callback(void*, std::uint8_t*, int) {}

}  // namespace mien::live
