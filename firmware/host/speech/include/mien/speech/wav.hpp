// mien speech front-end: WAV files.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mien/diagnostic.hpp"

namespace mien::speech {

struct Audio {
  std::vector<std::int16_t> samples;  // mono
  int sample_rate = 0;
  double duration_s() const noexcept {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
};

// The bytes of a 16-bit PCM mono RIFF/WAVE file. Errors: a sample rate <= 0,
// more than 4 GiB of samples.
Expected<std::vector<std::uint8_t>> encode_wav(std::span<const std::int16_t> samples, int sample_rate);

// encode_wav written whole or not at all (hal::write_file_whole: PATH.partial,
// renamed). Errors start "cannot write PATH".
Expected<void> write_wav(const std::string& path, std::span<const std::int16_t> samples, int sample_rate);

// Reads a RIFF/WAVE file: PCM 8/16/24/32-bit integer or 32/64-bit float
// (also WAVE_FORMAT_EXTENSIBLE), any channel count, mixed down to mono int16
// (channel average). Errors name the file and what is wrong with it.
Expected<Audio> read_wav(const std::string& path);

// The same on bytes already in memory (`name` is used in messages).
Expected<Audio> parse_wav(std::span<const std::uint8_t> bytes, const std::string& name);

}  // namespace mien::speech
