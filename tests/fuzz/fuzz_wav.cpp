// libFuzzer target for the WAV reader (firmware/host/speech/src/wav.cpp: RIFF
// chunks, PCM 8/16/24/32-bit, float 32/64, WAVE_FORMAT_EXTENSIBLE, any channel
// count): any bytes give audio or an error that says what is wrong, never a
// crash. Inputs larger than 1 MiB are skipped (the reader holds whole files).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "mien/speech/wav.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) return 0;
  const auto r = mien::speech::parse_wav(std::span<const std::uint8_t>(data, size), "fuzz.wav");
  if (!r) {
    if (r.error().message.empty()) std::abort();
    return 0;
  }
  if (r->sample_rate <= 0) std::abort();
  return 0;
}
